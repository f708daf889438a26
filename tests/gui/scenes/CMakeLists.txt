# GUI tests of `buffy view` on real scenes: the renderer renders, the picked object is re-diced and
# its shader runs under slander's debugger. Scripts write state.json and screenshots into
# <build>/tests/gui/out/<test>/; the shaders here are found next to the RIB.
if(NOT TARGET buffy)
  return()
endif()
set(S ${CMAKE_CURRENT_SOURCE_DIR})
set(RIB ${S}/two_balls.rib)
# scene_test(name [screenshots...])
function(scene_test name)
  gui_test(NAME scene_${name}
    COMMAND $<TARGET_FILE:buffy> view ${RIB} --script ${S}/${name}.script
    EXPECT ${S}/${name}.expect SHOTS ${ARGN})
endfunction()
scene_test(loop_breakpoint loop.png)
scene_test(varying_if if.png)
scene_test(varying_while while.png)
scene_test(step_into into.png)
scene_test(step_out out.png)
scene_test(edit_recompile broken.png fixed.png)
scene_test(edit_broken)
scene_test(conditional_break)
gui_test(NAME scene_pick_background
  COMMAND $<TARGET_FILE:buffy> view ${RIB} --script ${S}/pick_background.script
  FAIL "pick_background.script:2:1: error: 'pick 2 2' failed: pick: no object at pixel")
gui_test(NAME shader_preview
  COMMAND $<TARGET_FILE:buffy> view ${S}/gui_calls.sl --script ${S}/shader_preview.script
  EXPECT ${S}/shader_preview.expect SHOTS preview.png)
scene_test(debugger_tools past.png tools.png)
gui_test(NAME nan_hunt
  COMMAND $<TARGET_FILE:buffy> view ${CMAKE_SOURCE_DIR}/tests/unit/viewer/data/dbg_nan.sl --script ${S}/nan_hunt.script
  EXPECT ${S}/nan_hunt.expect SHOTS nan.png)
gui_test(NAME aliasing
  COMMAND $<TARGET_FILE:buffy> view ${S}/stripes.rib --script ${S}/aliasing.script
  EXPECT ${S}/aliasing.expect SHOTS alias.png range.png)
# `buffy view --image`: an image shader over an input, imgshade's tiles as the grids.
set(IMG ${CMAKE_SOURCE_DIR}/scenes/shaders/image)
gui_test(NAME image_grade
  COMMAND $<TARGET_FILE:buffy> view --image ${IMG}/grade.sl -i ${IMG}/ref/clouds.png --param exposure 1
          --script ${S}/image_grade.script
  EXPECT ${S}/image_grade.expect SHOTS break.png strip.png)
# Stepping into a light from illuminance (the session tests' scene: displacement, lights, atmosphere).
gui_test(NAME scene_step_into_light
  COMMAND $<TARGET_FILE:buffy> view ${PROJECT_SOURCE_DIR}/tests/unit/viewer/data/dbg_stages.rib --script ${S}/step_into_light.script
  EXPECT ${S}/step_into_light.expect SHOTS light.png)
# The engine's warnings (render thread and debug run) reach the window's log panel.
gui_test(NAME engine_log
  COMMAND $<TARGET_FILE:buffy> view ${CMAKE_SOURCE_DIR}/tests/unit/viewer/data/dbg_index.sl --script ${S}/engine_log.script
  EXPECT ${S}/engine_log.expect SHOTS log.png)
