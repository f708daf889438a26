# Unit tests of the viewer's logic (no window): statistics, inspector images, scripts, session.
add_executable(viewer_unit_tests
  grid_stats_test.cpp
  inspector_image_test.cpp
  script_test.cpp
  debug_session_test.cpp
  aliasing_unit_test.cpp)
target_link_libraries(viewer_unit_tests PRIVATE buffy_session dice buffy_warnings GTest::gtest_main)
gtest_discover_tests(viewer_unit_tests)

# The session over the real engine (dice + slander + giles) on small shaders in data/.
if(TARGET dice)
  add_executable(viewer_scene_tests scene_session_test.cpp dap_test.cpp aliasing_test.cpp image_session_test.cpp
                 stage_session_test.cpp lookup_session_test.cpp)
  target_link_libraries(viewer_scene_tests PRIVATE buffy_session buffy_imgshade dice buffy_warnings GTest::gtest_main
                        PkgConfig::OIIO)
  target_compile_definitions(viewer_scene_tests PRIVATE VIEWER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                             BUFFY_IMAGE_SHADERS="${PROJECT_SOURCE_DIR}/scenes/shaders/image"
                             VIEWER_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}" BUFFY_EXE="$<TARGET_FILE:buffy>")
  add_dependencies(viewer_scene_tests buffy)
  gtest_discover_tests(viewer_scene_tests DISCOVERY_TIMEOUT 60)
endif()

# `buffy dap` itself, driven by a scripted client over stdin/stdout on a real scene.
if(TARGET buffy)
  add_test(NAME ViewerDap.CliScriptedExchange
    COMMAND ${CMAKE_COMMAND} -DBUFFY=$<TARGET_FILE:buffy> -DSESSION=${CMAKE_CURRENT_SOURCE_DIR}/dap_session.jsonl
            -DGUI_DIR=${CMAKE_SOURCE_DIR}/tests/gui/scenes -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
            "-DEXPECT=\"event\":\"initialized\"|\"command\":\"launch\",\"request_seq\":2,\"seq\":[0-9]+,\"success\":true|\"reason\":\"breakpoint\"|\"line\":5,\"name\":\"bands\"|\"name\":\"f\"|\"name\":\"n\"|\"command\":\"evaluate\",\"request_seq\":8,\"seq\":[0-9]+,\"success\":true|\"command\":\"disconnect\""
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_dap_cli.cmake)
endif()
if(TARGET buffy)
  # buffy shade --filmstrip: acc at the 4 hits of the loop body (0, 1, 3, 6 times s).
  add_test(NAME ViewerFilmstrip.ShadeCli
    COMMAND buffy shade ${CMAKE_CURRENT_SOURCE_DIR}/data/dbg_loop.sl --res 32 --filmstrip acc@7
            -o ${CMAKE_CURRENT_BINARY_DIR}/filmstrip_acc.png)
  set_tests_properties(ViewerFilmstrip.ShadeCli PROPERTIES PASS_REGULAR_EXPRESSION "acc at line 7: 4 frames, range \\[0, 6\\]")
endif()
