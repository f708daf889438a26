# Fuzzing the RIB parser. With clang: a libFuzzer target (fuzz_ribparse CORPUS_DIR). With any
# compiler: a plain driver that runs the same entry point over the seed corpus plus a few
# thousand deterministic mutations, registered as a test.
add_library(ribparse_fuzz_entry OBJECT fuzz_parser.cpp)
target_link_libraries(ribparse_fuzz_entry PRIVATE ribparse buffy_warnings)

add_executable(ribparse_fuzz_driver fuzz_driver.cpp)
target_link_libraries(ribparse_fuzz_driver PRIVATE ribparse_fuzz_entry ribparse buffy_warnings)
add_test(NAME RibParse.FuzzCorpusAndMutations
         COMMAND ribparse_fuzz_driver ${CMAKE_CURRENT_SOURCE_DIR}/corpus 3000)
# ~11 s under ASan: started early in a fresh build (no ctest timings yet).
set_tests_properties(RibParse.FuzzCorpusAndMutations PROPERTIES COST 11)

if(CMAKE_CXX_COMPILER_ID MATCHES Clang)
  # The parser's own sources are compiled into the target so that libFuzzer sees their coverage.
  get_target_property(RIB_SOURCES ribparse SOURCES)
  get_target_property(RIB_DIR ribparse SOURCE_DIR)
  list(TRANSFORM RIB_SOURCES PREPEND ${RIB_DIR}/)
  # buffy_common (diagnostics, read_file) is compiled in too, so its code is instrumented.
  get_target_property(common_dir buffy_common SOURCE_DIR)
  get_target_property(common_srcs buffy_common SOURCES)
  list(TRANSFORM common_srcs PREPEND ${common_dir}/)
  list(APPEND RIB_SOURCES ${common_srcs})
  add_executable(fuzz_ribparse fuzz_parser.cpp ${RIB_SOURCES})
  target_include_directories(fuzz_ribparse PRIVATE ${RIB_DIR}/include ${RIB_DIR}/src ${common_dir}/include)
  target_compile_options(fuzz_ribparse PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_ribparse PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_ribparse PRIVATE buffy_warnings ZLIB::ZLIB)
endif()
