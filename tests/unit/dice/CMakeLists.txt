# dice unit tests. dice_scene_tests need only the scene side; dice_render_tests render whole
# frames (slander, the hider) and are added when the full `dice` library exists.
add_executable(dice_scene_tests
  camera_test.cpp
  quadric_test.cpp
  patch_test.cpp
  polygon_test.cpp
  split_test.cpp
  scene_builder_test.cpp
  nupatch_test.cpp
  subdiv_test.cpp
  points_curves_test.cpp
  procedural_test.cpp
)
target_include_directories(dice_scene_tests PRIVATE ${PROJECT_SOURCE_DIR}/dice/src)
target_link_libraries(dice_scene_tests PRIVATE dice_scene buffy_warnings GTest::gtest_main)
gtest_discover_tests(dice_scene_tests DISCOVERY_TIMEOUT 60)

if(TARGET dice)
  add_executable(dice_render_tests render_test.cpp)
  target_include_directories(dice_render_tests PRIVATE ${PROJECT_SOURCE_DIR}/dice/src)
  target_link_libraries(dice_render_tests PRIVATE dice buffy_warnings GTest::gtest_main)
  target_compile_definitions(dice_render_tests PRIVATE
    BUFFY_SHADER_DIR="${CMAKE_BINARY_DIR}/shaders")
  if(TARGET standard_shaders)
    add_dependencies(dice_render_tests standard_shaders)
  endif()
  gtest_discover_tests(dice_render_tests DISCOVERY_TIMEOUT 60)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/output/CMakeLists.txt)
  add_subdirectory(output)
endif()
