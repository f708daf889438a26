# Farm rendering (docs/farm.md): tiles and stitching from the command line, and a real one-node
# Slurm cluster on localhost (skipped when Slurm is not installed: tests/setup-slurm.sh).
if(NOT TARGET buffy)
  return()
endif()
set(_scene ${PROJECT_SOURCE_DIR}/tests/suite/scenes/hider_filters)
add_test(NAME farm.tiles_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tile_cli_test.sh $<TARGET_FILE:buffy> ${_scene}
                 ${CMAKE_CURRENT_BINARY_DIR}/tiles_cli)
set_tests_properties(farm.tiles_cli PROPERTIES LABELS farm TIMEOUT 300 PASS_REGULAR_EXPRESSION "PASS")
add_test(NAME farm.slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:buffy> ${_scene}
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm)
# ~30 s, much of it waiting on Slurm's scheduling: COST starts it first (a fresh build has no
# ctest timings yet) and other tests run beside it (its jobs have a 180 s limit).
set_tests_properties(farm.slurm PROPERTIES LABELS farm TIMEOUT 600 COST 30
                     SKIP_REGULAR_EXPRESSION "FARM-SKIP:")
