# Fuzzing the .slc loader (and the VM on whatever loads). With clang: a libFuzzer target
# (fuzz_slander CORPUS_DIR). With any compiler: a plain driver over the seed corpus plus
# deterministic mutations, registered as a test.
add_library(slander_fuzz_entry OBJECT fuzz_loader.cpp)
target_link_libraries(slander_fuzz_entry PRIVATE slander buffy_warnings)

add_executable(slander_fuzz_driver fuzz_driver.cpp)
target_link_libraries(slander_fuzz_driver PRIVATE slander_fuzz_entry slander buffy_warnings)
add_test(NAME Slander.FuzzCorpusAndMutations
         COMMAND slander_fuzz_driver ${CMAKE_CURRENT_SOURCE_DIR}/corpus 3000)

if(CMAKE_CXX_COMPILER_ID MATCHES Clang)
  add_executable(fuzz_slander fuzz_loader.cpp)
  target_compile_options(fuzz_slander PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_slander PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_slander PRIVATE slander buffy_warnings)
endif()
