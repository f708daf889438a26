# The conformance pack (../shared/conformance: scenes with Aqsis 1.8 and Pixie 2.2 references) as
# tests: conformance.render.<folder>.<scene> renders a scene (a fixture), and one
# conformance.<folder>.<image> test per image compares it with the references under the pack's
# rule; expectations.txt says which reference counts where they disagree and which images wait
# for a feature of an open issue (skipped with that reason). See pack_test.py.
if(NOT TARGET buffy)
  return()
endif()
set(BUFFY_CONFORMANCE_PACK "${CMAKE_SOURCE_DIR}/../shared/conformance" CACHE PATH
    "The conformance pack (scenes and reference images)")
find_package(Python3 COMPONENTS Interpreter)
find_program(OIIOTOOL oiiotool)
if(NOT EXISTS ${BUFFY_CONFORMANCE_PACK}/tools/make_refs.py OR NOT Python3_FOUND OR NOT OIIOTOOL)
  add_test(NAME conformance.unavailable
           COMMAND ${CMAKE_COMMAND} -E echo
                   "CONFORMANCE-SKIP: no conformance pack at ${BUFFY_CONFORMANCE_PACK} (or no python3/oiiotool)")
  set_tests_properties(conformance.unavailable PROPERTIES SKIP_REGULAR_EXPRESSION "CONFORMANCE-SKIP:")
  return()
endif()

set(_pack ${BUFFY_CONFORMANCE_PACK})
set(_driver ${CMAKE_CURRENT_SOURCE_DIR}/pack_test.py)
set(_expect ${CMAKE_CURRENT_SOURCE_DIR}/expectations.txt)
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(GLOB _ribs RELATIVE ${_pack} CONFIGURE_DEPENDS ${_pack}/*/*.rib)
list(SORT _ribs)
foreach(rib ${_ribs})
  string(REGEX REPLACE "\\.rib$" "" stem ${rib})
  string(REPLACE "/" "." tname ${stem})
  add_test(NAME conformance.render.${tname}
           COMMAND ${Python3_EXECUTABLE} ${_driver} render --pack ${_pack} --work ${_work}
                   --bin $<TARGET_FILE_DIR:buffy> ${rib})
  set_tests_properties(conformance.render.${tname} PROPERTIES
                       FIXTURES_SETUP conf_${tname} LABELS conformance TIMEOUT 600)
  # One test per image the scene's Display lines write (zfile/shadow maps are intermediate).
  file(STRINGS ${_pack}/${rib} _displays REGEX "^[ \t]*Display[ \t]+\"")
  foreach(d ${_displays})
    if(d MATCHES "^[ \t]*Display[ \t]+\"\\+?([^\"]+)\\.[a-z]+\"[ \t]+\"([^\"]+)\"")
      set(img ${CMAKE_MATCH_1})
      if(CMAKE_MATCH_2 STREQUAL "zfile" OR CMAKE_MATCH_2 STREQUAL "shadow")
        continue()
      endif()
      get_filename_component(folder ${rib} DIRECTORY)
      add_test(NAME conformance.${folder}.${img}
               COMMAND ${Python3_EXECUTABLE} ${_driver} compare --pack ${_pack} --work ${_work}
                       --expect ${_expect} ${rib} ${img})
      set_tests_properties(conformance.${folder}.${img} PROPERTIES
                           FIXTURES_REQUIRED conf_${tname} LABELS conformance
                           SKIP_REGULAR_EXPRESSION "CONFORMANCE-SKIP:")
    endif()
  endforeach()
endforeach()
