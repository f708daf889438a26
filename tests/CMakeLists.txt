# Tests: tests/unit/<module>/ (GoogleTest), tests/suite/ (scene regression against reference
# images), tests/gui/ (the viewer under Xvfb), tests/fuzz/ (libFuzzer targets, clang only).
include(GoogleTest)
set(test_dirs unit/ribparse unit/giles unit/slander fuzz)
if(BUFFY_BUILD_RENDERER)
  list(APPEND test_dirs unit/dice unit/viewer unit/shaders unit/oiio_plugin suite conformance lenient gui)
  list(APPEND test_dirs unit/imgshade embed)
  list(APPEND test_dirs farm)
  list(APPEND test_dirs dynamicload)
endif()
if(BUFFY_BUILD_BENCH AND BUFFY_BUILD_RENDERER)
  list(APPEND test_dirs bench)
endif()
foreach(dir ${test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# One precompiled header for every GoogleTest executable above (those linking GTest::gtest or
# GTest::gtest_main): gtest.h and the standard headers the test files include most are parsed
# once, not in each of the ~80 test files (about 2.3 s of a test file's 6-7 s at -O2).
add_executable(buffy_test_pch pch/pch_holder.cpp)
target_link_libraries(buffy_test_pch PRIVATE buffy_warnings GTest::gtest_main)
target_precompile_headers(buffy_test_pch PRIVATE
  <gtest/gtest.h> <algorithm> <cmath> <cstdint> <cstdio> <cstdlib> <cstring> <filesystem>
  <fstream> <functional> <map> <memory> <sstream> <string> <vector>)
function(buffy_tests_under dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    buffy_tests_under(${sub} more)
    list(APPEND targets ${more})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()
buffy_tests_under(${CMAKE_CURRENT_SOURCE_DIR} test_targets)
foreach(t ${test_targets})
  get_target_property(type ${t} TYPE)
  get_target_property(libs ${t} LINK_LIBRARIES)
  if(type STREQUAL "EXECUTABLE" AND NOT t STREQUAL "buffy_test_pch" AND
     ("GTest::gtest_main" IN_LIST libs OR "GTest::gtest" IN_LIST libs))
    target_precompile_headers(${t} REUSE_FROM buffy_test_pch)
  endif()
endforeach()
