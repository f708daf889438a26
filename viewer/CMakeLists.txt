# buffy: the application, in three rooms (docs/viewer.md):
#   session/   buffy_session: the headless debug session and the engine that drives the real
#              renderer and VM for it, statistics, inspector images, the script parser. No GUI;
#              unit-tested without a window; the base of the debug adapter.
#   gui/       buffy_gui: the GLFW + Dear ImGui window (`buffy view`) on top of the session.
#   commands/  the `buffy` executable: main.cpp and one cmd_<name>.cpp per subcommand, each
#              registering itself through command.h.
add_subdirectory(session)
if(BUFFY_BUILD_VIEWER)
  add_subdirectory(gui)
endif()
add_subdirectory(commands)
