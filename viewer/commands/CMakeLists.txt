# The `buffy` executable: one cmd_<name>.cpp per subcommand (registered through command.h).
set(BUFFY_COMMAND_SOURCES cmd_catrib.cpp cmd_disasm.cpp cmd_shade.cpp cmd_render.cpp cmd_compare.cpp
                          cmd_maketx.cpp cmd_imgshade.cpp cmd_dap.cpp
                          cmd_stitch.cpp cmd_farm.cpp)
if(BUFFY_BUILD_VIEWER)
  list(APPEND BUFFY_COMMAND_SOURCES cmd_view.cpp)
endif()
add_executable(buffy main.cpp ${BUFFY_COMMAND_SOURCES})
target_link_libraries(buffy PRIVATE buffy_warnings CLI11::CLI11 fmt::fmt
  ribparse giles slander dice buffy_session buffy_imgshade)
if(BUFFY_BUILD_VIEWER)
  target_link_libraries(buffy PRIVATE buffy_gui)
endif()
# Unity build: the command files share most of their headers (CLI11, fmt, the modules' APIs), so
# they compile as two translation units of six files (both cores busy) instead of twelve; each
# file's helpers are in their own namespace (command.h).
set_target_properties(buffy PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
