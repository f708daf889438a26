# buffy_session: the headless debug session (no GUI code). See viewer/CMakeLists.txt.
add_library(buffy_session STATIC
  debug_session.cpp
  engine_scene.cpp
  grid_stats.cpp
  history.cpp
  dap_server.cpp
  inspector_image.cpp
  script.cpp
  aliasing.cpp
  aliasing_session.cpp
  range_check.cpp
  range_watch.cpp
  grid_debugger.cpp
  engine_image.cpp
  edited_shader.cpp
  render_worker.cpp
  session_messages.cpp)
target_include_directories(buffy_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(buffy_session PUBLIC buffy_warnings fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE dice slander ribparse giles buffy_imgshade)
# FFTW (libfftw3-dev) for the aliasing analysis' power spectra: its header here, the library
# opened on first use (aliasing.cpp, buffy/lazy_library.h), so only that analysis loads it.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
target_include_directories(buffy_session SYSTEM PRIVATE ${FFTW3_INCLUDE_DIRS})
target_link_libraries(buffy_session PRIVATE buffy_common)
