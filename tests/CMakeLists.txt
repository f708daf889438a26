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
# once, not in each of the ~80 test files (0.6-2.6 s, 1.5 s on average, of a file's 4-14 CPU-s
# at -O2). Off by default when a compiler launcher (ccache) is set: ccache cannot cache a
# compilation that uses a precompiled header (without sloppiness settings), so there the header
# would cost, not save.
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(_pch_default OFF)
else()
  set(_pch_default ON)
endif()
option(BUFFY_TEST_PCH "Precompile gtest.h and common standard headers for the test executables"
       ${_pch_default})
if(BUFFY_TEST_PCH)
  add_executable(buffy_test_pch pch/pch_holder.cpp)
  target_link_libraries(buffy_test_pch PRIVATE buffy_warnings GTest::gtest_main)
  target_precompile_headers(buffy_test_pch PRIVATE
    <gtest/gtest.h> <algorithm> <cmath> <cstdint> <cstdio> <cstdlib> <cstring> <filesystem>
    <fstream> <functional> <map> <memory> <sstream> <string> <vector>)
  # With the standard headers precompiled, GCC 12 no longer treats std::string's inlined code as
  # system-header code and reports its known false -Warray-bounds, -Wstringop-overflow and
  # -Wstringop-overread inside operator+ and char_traits' memcpy (the family of the -Wrestrict
  # that is off everywhere): off in test code only, on for the libraries.
  # -Winvalid-pch makes a header GCC cannot use (flags that differ) an error instead of a silent
  # full parse.
  set(_pch_flags
    "$<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds;-Wno-stringop-overflow;-Wno-stringop-overread>"
    -Winvalid-pch)
  target_compile_options(buffy_test_pch PRIVATE ${_pch_flags})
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
      target_compile_options(${t} PRIVATE ${_pch_flags})
    endif()
  endforeach()
endif()
