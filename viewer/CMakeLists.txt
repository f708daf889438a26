# buffy: the application. Each subcommand is one cmd_<name>.cpp that registers itself.
#
# buffy_viewer_core: the debug session, statistics, inspector images, the script parser (no GUI,
#                    unit-tested without a window).
# buffy_viewer:      the GLFW + Dear ImGui application on top of it (`buffy view`).
add_library(buffy_viewer_core STATIC
  debug_session.cpp
  grid_stats.cpp
  inspector_image.cpp
  script.cpp)
target_include_directories(buffy_viewer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(buffy_viewer_core PUBLIC buffy_warnings fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::OIIO)

# The engine that drives the real renderer and VM for the session.
target_sources(buffy_viewer_core PRIVATE engine_scene.cpp)
target_link_libraries(buffy_viewer_core PRIVATE dice slander ribparse giles)

if(BUFFY_BUILD_VIEWER)
  add_library(buffy_viewer STATIC
    gui/app.cpp
    gui/app_state.cpp
    gui/theme.cpp
    gui/texture.cpp
    gui/image_panel.cpp
    gui/source_panel.cpp
    gui/inspector_panel.cpp
    gui/object_panel.cpp
    gui/script_runner.cpp)
  target_include_directories(buffy_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/gui)
  # The GLFW and OpenGL3 backends ship inside libimgui.a; their headers live apart.
  target_include_directories(buffy_viewer SYSTEM PRIVATE /usr/include/imgui/backends)
  target_link_libraries(buffy_viewer PUBLIC buffy_viewer_core
    PRIVATE buffy_warnings PkgConfig::IMGUI glfw OpenGL::GL PkgConfig::OIIO fmt::fmt)
endif()

set(BUFFY_COMMAND_SOURCES cmd_catrib.cpp cmd_disasm.cpp cmd_shade.cpp cmd_render.cpp cmd_compare.cpp
                          cmd_maketx.cpp)
if(BUFFY_BUILD_VIEWER)
  list(APPEND BUFFY_COMMAND_SOURCES cmd_view.cpp)
endif()
add_executable(buffy main.cpp ${BUFFY_COMMAND_SOURCES})
target_link_libraries(buffy PRIVATE buffy_warnings CLI11::CLI11 fmt::fmt
  ribparse giles slander dice buffy_viewer_core)
if(BUFFY_BUILD_VIEWER)
  target_link_libraries(buffy PRIVATE buffy_viewer)
endif()
