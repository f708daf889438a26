# Fuzzing the SL compiler. With clang: a libFuzzer target (fuzz_giles CORPUS_DIR), with the
# compiler's own sources (and slander's, whose loader reads its output) instrumented. With any compiler: a plain driver that runs the same
# entry point over the seed corpus plus deterministic mutations, registered as a test.
add_executable(giles_fuzz_driver fuzz_driver.cpp fuzz_compiler.cpp)
target_link_libraries(giles_fuzz_driver PRIVATE giles buffy_warnings)
# Four shards (each input goes to exactly one), so that ctest -j runs them side by side: the
# whole run is ~48 s under ASan. COST: started first in a fresh build (no ctest timings yet).
foreach(shard RANGE 3)
  add_test(NAME GilesFuzz.CorpusAndMutations.${shard}of4
           COMMAND giles_fuzz_driver ${CMAKE_CURRENT_SOURCE_DIR}/corpus 10000 ${shard} 4)
  set_tests_properties(GilesFuzz.CorpusAndMutations.${shard}of4 PROPERTIES TIMEOUT 300 COST 12)
endforeach()

if(CMAKE_CXX_COMPILER_ID MATCHES Clang)
  get_target_property(giles_dir giles SOURCE_DIR)
  get_target_property(giles_srcs giles SOURCES)
  list(TRANSFORM giles_srcs PREPEND ${giles_dir}/)
  # buffy_common (diagnostics, read_file) is compiled in too, so its code is instrumented.
  get_target_property(common_dir buffy_common SOURCE_DIR)
  get_target_property(common_srcs buffy_common SOURCES)
  list(TRANSFORM common_srcs PREPEND ${common_dir}/)
  list(APPEND giles_srcs ${common_srcs})
  # slander too: giles reads .slc (conditions, shader info) through slander's loader, so the
  # loader is fuzzed on the compiler's output.
  get_target_property(slander_dir slander SOURCE_DIR)
  get_target_property(slander_srcs slander SOURCES)
  list(TRANSFORM slander_srcs PREPEND ${slander_dir}/)
  list(APPEND giles_srcs ${slander_srcs})
  add_executable(fuzz_giles fuzz_compiler.cpp ${giles_srcs})
  target_include_directories(fuzz_giles PRIVATE ${giles_dir}/include ${giles_dir}/src ${slander_dir}/include
                             ${slander_dir}/src ${common_dir}/include)
  target_compile_options(fuzz_giles PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_giles PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_giles PRIVATE buffy_warnings Imath::Imath fmt::fmt buffy_oiio_loader Threads::Threads)
endif()
