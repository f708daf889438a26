# Lenient RIB end to end (`buffy render`): one ctest per folder tests/lenient/<name>/ holding
#   scene.rib     a scene in a lenient form, or with a request that fails
#   expected.log  exactly what `buffy render` must print (the per-frame summary lines left
#                 out, the folder written as <dir>)
#   ref/*.png     optional: conformance-pack references (Aqsis/Pixie) the image must match to
#                 at least 30 dB PSNR against one of them (or the number in ref_psnr)
#   clean.rib     optional: the same scene written correctly; each image must match its render
#   strict_exit   optional: the exit status of `buffy render --strict` (default 1)
# The render must exit 0 and write its images. See run_lenient.cmake.
if(NOT TARGET buffy)
  return()
endif()

file(GLOB _lenient_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _lenient_dirs)
foreach(dir ${_lenient_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/scene.rib)
    get_filename_component(name ${dir} NAME)
    add_test(NAME lenient.${name}
             COMMAND ${CMAKE_COMMAND}
                     -DBUFFY=$<TARGET_FILE:buffy>
                     -DGILES=$<TARGET_FILE:giles>
                     -DCASE_DIR=${dir}
                     -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/run_lenient.cmake)
    set_tests_properties(lenient.${name} PROPERTIES LABELS lenient TIMEOUT 300)
  endif()
endforeach()
