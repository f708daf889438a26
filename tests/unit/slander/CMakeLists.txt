# slander unit tests: loader, VM control flow and masks, built-ins against scalar references,
# derivatives, lighting, the debugger. The SL math library's tests live in lib/ (teammate).
add_executable(slander_tests
  test_util.cpp
  loader_test.cpp
  vm_test.cpp
  builtins_test.cpp
  lighting_test.cpp
  debug_test.cpp
)
target_link_libraries(slander_tests PRIVATE slander buffy_warnings GTest::gtest_main Imath::Imath PkgConfig::OIIO)
target_include_directories(slander_tests PRIVATE ${CMAKE_SOURCE_DIR}/slander/src)
target_compile_definitions(slander_tests PRIVATE SLANDER_DOCS_DIR="${CMAKE_SOURCE_DIR}/docs")
if(TARGET giles)
  target_sources(slander_tests PRIVATE compiled_test.cpp)
  target_link_libraries(slander_tests PRIVATE giles)
  target_compile_definitions(slander_tests PRIVATE SLANDER_SCENES_DIR="${CMAKE_SOURCE_DIR}/scenes")
endif()
gtest_discover_tests(slander_tests DISCOVERY_TIMEOUT 60)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lib/CMakeLists.txt)
  add_subdirectory(lib)
endif()
