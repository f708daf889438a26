# ribparse unit tests: tokenizer, every request, class counts, binary, gzip, archives, errors
# (golden files in golden/), the writer's normal form, and `buffy catrib` itself (built here
# from viewer/commands/main.cpp + cmd_catrib.cpp against ribparse alone).
add_executable(ribparse_tests
  lexer_test.cpp
  params_test.cpp
  counts_test.cpp
  binary_test.cpp
  archive_test.cpp
  errors_test.cpp
  writer_test.cpp
  test_util.cpp
)
target_include_directories(ribparse_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../../ribparse/src)
target_link_libraries(ribparse_tests PRIVATE ribparse buffy_warnings GTest::gtest_main ZLIB::ZLIB)
gtest_discover_tests(ribparse_tests DISCOVERY_TIMEOUT 60)

# The catrib tests run the `buffy` executable where the build has it (the same main.cpp +
# cmd_catrib.cpp); elsewhere (the sanitizer build, no renderer) a catrib binary that depends on
# nothing but ribparse, so they run whatever state the other modules are in. Either way its
# CLI11-heavy sources are compiled once per build.
if(TARGET buffy)
  set(_catrib buffy)
else()
  set(_catrib ribparse_catrib)
  add_executable(ribparse_catrib ${CMAKE_CURRENT_SOURCE_DIR}/../../../viewer/commands/main.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/../../../viewer/commands/cmd_catrib.cpp)
  target_include_directories(ribparse_catrib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../../viewer/commands)
  target_link_libraries(ribparse_catrib PRIVATE ribparse buffy_warnings CLI11::CLI11)
endif()
target_compile_definitions(ribparse_tests PRIVATE
  RIBPARSE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  RIBPARSE_CATRIB="$<TARGET_FILE:${_catrib}>")
add_dependencies(ribparse_tests ${_catrib})
