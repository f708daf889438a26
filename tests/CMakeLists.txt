# Tests: tests/unit/<module>/ (GoogleTest), tests/suite/ (scene regression against reference
# images), tests/gui/ (the viewer under Xvfb), tests/fuzz/ (libFuzzer targets, clang only).
include(GoogleTest)
foreach(dir unit/ribparse unit/giles unit/slander unit/dice unit/viewer unit/shaders suite gui fuzz bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
