# buffy_common: what every module shares — the diagnostics type, its sinks and text format
# (include/buffy/diagnostics.h), the whole-file reader (include/buffy/read_file.h), and shared
# libraries opened on first use (include/buffy/lazy_library.h).
add_library(buffy_common STATIC src/diagnostics.cpp src/read_file.cpp src/lazy_library.cpp)
target_include_directories(buffy_common PUBLIC include)
target_link_libraries(buffy_common PRIVATE buffy_warnings PUBLIC ${CMAKE_DL_LIBS})
