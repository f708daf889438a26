# Parser throughput benchmark: prints MB/s for a large generated RIB (not a test).
add_executable(ribparse_bench rib_bench.cpp)
target_link_libraries(ribparse_bench PRIVATE ribparse buffy_warnings)
