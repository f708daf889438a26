# Scene regression suite: one ctest per folder tests/suite/scenes/<name>/ holding scene.rib and
# ref/<image>... Each test renders the scene with `buffy render` into
# <build>/tests/suite/<name>/, then compares every reference image with the rendered image of the
# same name using `buffy compare` (thresholds from the folder's optional `thresholds` file),
# keeping a difference image for each failing one. See run_scene.cmake and docs/output.md.
if(NOT TARGET buffy)
  return()
endif()

file(GLOB _suite_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*)
list(SORT _suite_dirs)
foreach(dir ${_suite_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/scene.rib)
    get_filename_component(name ${dir} NAME)
    add_test(NAME suite.${name}
             COMMAND ${CMAKE_COMMAND}
                     -DBUFFY=$<TARGET_FILE:buffy>
                     -DSCENE_DIR=${dir}
                     -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/run_scene.cmake)
    set_tests_properties(suite.${name} PROPERTIES
                         LABELS suite
                         TIMEOUT 600
                         SKIP_REGULAR_EXPRESSION "SUITE-SKIP:")
  endif()
endforeach()

# `cmake --build <build> --target update_suite_refs` re-renders every scene and copies its
# images into its ref/ folder (then LOOK at them before committing).
add_custom_target(update_suite_refs
  COMMAND ${CMAKE_COMMAND} -DBUFFY=$<TARGET_FILE:buffy>
          -DSUITE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/scenes
          -DOUT_ROOT=${CMAKE_CURRENT_BINARY_DIR}
          -DUPDATE=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_scene.cmake
  DEPENDS buffy
  COMMENT "Rendering the scene suite's reference images"
  VERBATIM)
