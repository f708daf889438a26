# giles unit tests: golden .slc/.err files, built-in signatures, preprocessor, classic shaders.
add_executable(giles_tests
  golden_test.cpp
  preprocessor_test.cpp
  builtins_test.cpp
  checker_test.cpp
  classic_test.cpp
  api_test.cpp)
target_link_libraries(giles_tests PRIVATE giles buffy_warnings fmt::fmt GTest::gtest_main)
target_include_directories(giles_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../../slander/include)
target_compile_definitions(giles_tests PRIVATE
  GILES_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  BUFFY_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../.."
  GILES_EXE="$<TARGET_FILE:giles_cli>")
add_dependencies(giles_tests giles_cli)
gtest_discover_tests(giles_tests DISCOVERY_TIMEOUT 60)

# End-to-end with the VM's loader, when slander is part of the build (a separate executable so
# that a broken VM build does not hide the compiler's own tests).
if(TARGET slander)
  add_executable(giles_slander_tests slander_load_test.cpp storage_values_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/../slander/test_util.cpp)
  target_link_libraries(giles_slander_tests PRIVATE giles slander buffy_warnings GTest::gtest_main)
  target_compile_definitions(giles_slander_tests PRIVATE
    SLANDER_DOCS_DIR="${CMAKE_SOURCE_DIR}/docs"
    GILES_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    BUFFY_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../..")
  gtest_discover_tests(giles_slander_tests DISCOVERY_TIMEOUT 60)
endif()
