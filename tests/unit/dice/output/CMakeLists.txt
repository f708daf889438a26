# Unit tests of dice/output: sampling, compositing, filters, framebuffer, displays, compare.
# Linked against the standalone dice_output library (dice/src/output/sources.cmake).
# Two executables: every ctest entry is a process, and only the file tests need OpenImageIO
# (they read the written files back with it), whose start-up costs ~0.45 s per process.
include(${CMAKE_CURRENT_LIST_DIR}/../../../../dice/src/output/sources.cmake)
add_executable(dice_output_tests
  sample_buffer_test.cpp
  blur_sample_test.cpp
  composite_test.cpp
  filter_test.cpp
  bilinear_quad_test.cpp
)
target_link_libraries(dice_output_tests PRIVATE dice_output GTest::gtest_main buffy_warnings)
gtest_discover_tests(dice_output_tests DISCOVERY_TIMEOUT 60)

add_executable(dice_output_file_tests
  display_test.cpp
  compare_test.cpp
)
target_link_libraries(dice_output_file_tests PRIVATE dice_output GTest::gtest_main buffy_warnings PkgConfig::OIIO)
gtest_discover_tests(dice_output_file_tests DISCOVERY_TIMEOUT 60)
