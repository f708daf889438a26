# GUI tests: the real viewer window under Xvfb, driven by scripts; each checks the state JSON the
# script wrote and that its screenshots are not blank.
#  - synthetic/: the window over a synthetic engine (tests the GUI layer on its own);
#  - scenes/:    `buffy view` on real scenes through the renderer and VM (when they are built).
find_program(XVFB_RUN xvfb-run)
if(NOT XVFB_RUN OR NOT TARGET buffy_gui)
  message(STATUS "tests/gui: xvfb-run or the viewer is missing, GUI tests skipped")
  return()
endif()

add_executable(gui_check gui_check.cpp)
target_link_libraries(gui_check PRIVATE buffy_warnings PkgConfig::OIIO fmt::fmt nlohmann_json::nlohmann_json)

add_executable(viewer_gui_selftest selftest_main.cpp synthetic_engine.cpp)
target_link_libraries(viewer_gui_selftest PRIVATE buffy_gui buffy_warnings fmt::fmt)

set(GUI_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# gui_test(NAME name COMMAND exe args... [EXPECT file] [SHOTS png...] [FAIL regex])
function(gui_test)
  cmake_parse_arguments(T "" "NAME;EXPECT;FAIL" "COMMAND;SHOTS" ${ARGN})
  # Lists travel to the script joined with '|' (a ';' would split the -D argument).
  string(REPLACE ";" "|" command "${T_COMMAND}")
  string(REPLACE ";" "|" shots "${T_SHOTS}")
  set(defs "-DCOMMAND=${command}" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/out/${T_NAME}
           -DCHECK=$<TARGET_FILE:gui_check>)
  if(T_EXPECT)
    list(APPEND defs -DEXPECT=${T_EXPECT})
  endif()
  if(T_SHOTS)
    list(APPEND defs "-DSHOTS=${shots}")
  endif()
  if(T_FAIL)
    list(APPEND defs -DEXPECT_FAIL=ON "-DEXPECT_MESSAGE=${T_FAIL}")
  endif()
  add_test(NAME gui.${T_NAME} COMMAND ${CMAKE_COMMAND} ${defs} -P ${GUI_DIR}/run_gui_test.cmake)
  set_tests_properties(gui.${T_NAME} PROPERTIES TIMEOUT 300 LABELS gui RESOURCE_LOCK xvfb)
endfunction()

gui_test(NAME synthetic_pick_step
  COMMAND $<TARGET_FILE:viewer_gui_selftest> ${GUI_DIR}/synthetic/pick_step.script
  EXPECT ${GUI_DIR}/synthetic/pick_step.expect SHOTS left.png)
gui_test(NAME synthetic_unknown_command
  COMMAND $<TARGET_FILE:viewer_gui_selftest> ${GUI_DIR}/synthetic/bad_command.script
  FAIL "bad_command.script:3:1: error: unknown command 'frobnicate'")
gui_test(NAME synthetic_failed_step
  COMMAND $<TARGET_FILE:viewer_gui_selftest> ${GUI_DIR}/synthetic/failed_step.script
  FAIL "failed_step.script:2:1: error: 'step' failed: no object selected")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/CMakeLists.txt)
  add_subdirectory(scenes)
endif()
