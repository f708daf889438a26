# dice unit tests. dice_scene_tests need only the scene side; dice_render_tests render whole
# frames (slander, the hider) and are added when the full `dice` library exists.
add_executable(dice_scene_tests
  camera_test.cpp
  camera_lens_test.cpp
  motion_builder_test.cpp
  quadric_test.cpp
  patch_test.cpp
  polygon_test.cpp
  split_test.cpp
  scene_builder_test.cpp
  nupatch_test.cpp
  subdiv_test.cpp
  points_curves_test.cpp
  lenient_scene_test.cpp
  procedural_test.cpp
  blobby_test.cpp
)
target_include_directories(dice_scene_tests PRIVATE ${PROJECT_SOURCE_DIR}/dice/src)
target_link_libraries(dice_scene_tests PRIVATE dice_scene buffy_warnings GTest::gtest_main)
gtest_discover_tests(dice_scene_tests DISCOVERY_TIMEOUT 60)

if(TARGET dice)
  add_executable(dice_render_tests render_test.cpp camera_effects_test.cpp frame_test.cpp dtime_test.cpp
    limits_test.cpp tile_test.cpp deep_split_test.cpp stitch_test.cpp eye_split_test.cpp
    blobby_motion_test.cpp)
  target_include_directories(dice_render_tests PRIVATE ${PROJECT_SOURCE_DIR}/dice/src)
  # tile_test reads the tile files back through OpenImageIO (an independent reader).
  target_link_libraries(dice_render_tests PRIVATE dice buffy_warnings GTest::gtest_main PkgConfig::OIIO)
  target_compile_definitions(dice_render_tests PRIVATE
    BUFFY_SHADER_DIR="${CMAKE_BINARY_DIR}/shaders")
  if(TARGET standard_shaders)
    add_dependencies(dice_render_tests standard_shaders)
  endif()
  gtest_discover_tests(dice_render_tests DISCOVERY_TIMEOUT 60)

  # Maps made from RIB and depth-map displays (each test in its own scratch folder).
  add_executable(dice_maps_tests maps_test.cpp)
  target_link_libraries(dice_maps_tests PRIVATE dice buffy_warnings GTest::gtest_main PkgConfig::OIIO)
  target_compile_definitions(dice_maps_tests PRIVATE BUFFY_SHADER_DIR="${CMAKE_BINARY_DIR}/shaders")
  if(TARGET standard_shaders)
    add_dependencies(dice_maps_tests standard_shaders)
  endif()
  gtest_discover_tests(dice_maps_tests DISCOVERY_TIMEOUT 60)

  # Ray tracing (Embree) through whole frames, against analytic answers.
  add_executable(dice_rays_tests rays_test.cpp gather_test.cpp ray_motion_test.cpp ray_cones_test.cpp area_lights_test.cpp)
  target_link_libraries(dice_rays_tests PRIVATE dice buffy_warnings GTest::gtest_main)
  target_compile_definitions(dice_rays_tests PRIVATE BUFFY_SHADER_DIR="${CMAKE_BINARY_DIR}/shaders"
                             BUFFY_CHECK_TIF="${PROJECT_SOURCE_DIR}/tests/suite/scenes/maps_texture/check.tif")
  if(TARGET standard_shaders)
    add_dependencies(dice_rays_tests standard_shaders)
  endif()
  gtest_discover_tests(dice_rays_tests DISCOVERY_TIMEOUT 60)
endif()

# `buffy maketx`: the same make_map() as the RIB requests (tested in maps_test.cpp); here the
# command line: a texture is made, a bad filter name fails with a message.
if(TARGET buffy)
  set(_check_tif ${PROJECT_SOURCE_DIR}/tests/suite/scenes/maps_texture/check.tif)
  add_test(NAME DiceCli.MaketxMakesATexture
           COMMAND buffy maketx ${_check_tif} -o ${CMAKE_CURRENT_BINARY_DIR}/check.tx --wrap periodic
                   --filter gaussian)
  add_test(NAME DiceCli.MaketxRejectsAnUnknownFilter
           COMMAND buffy maketx ${_check_tif} -o ${CMAKE_CURRENT_BINARY_DIR}/bad.tx --filter nosuch)
  set_tests_properties(DiceCli.MaketxRejectsAnUnknownFilter PROPERTIES
                       PASS_REGULAR_EXPRESSION "error: .*bad.tx: unknown filter \"nosuch\"")
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/output/CMakeLists.txt)
  add_subdirectory(output)
endif()
