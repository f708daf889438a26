# Unit tests of the shaders that ship in scenes/: the standard library, the examples and the
# classic-style corpus all compile with the giles library (in-process), and the standard shaders'
# parameters match RISpec 3.2.1 Appendix A.
if(NOT TARGET giles)
  return()
endif()
add_executable(shaders_test shaders_test.cpp)
target_link_libraries(shaders_test PRIVATE giles GTest::gtest_main buffy_warnings)
target_compile_definitions(shaders_test PRIVATE BUFFY_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
gtest_discover_tests(shaders_test DISCOVERY_TIMEOUT 30)
