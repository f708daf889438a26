# Compile-speed benchmark of giles (prints figures; never a test).
add_executable(bench_giles bench_compile.cpp)
target_link_libraries(bench_giles PRIVATE giles buffy_warnings benchmark::benchmark)
target_compile_definitions(bench_giles PRIVATE BUFFY_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../..")
