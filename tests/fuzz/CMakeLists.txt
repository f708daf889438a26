# libFuzzer targets, one folder per module (tests/fuzz/<module>/). Built only with clang
# (-DCMAKE_CXX_COMPILER=clang++); with gcc each target's seed corpus still runs through a
# plain driver so the corpus is exercised in every build.
foreach(dir ribparse giles slander)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
