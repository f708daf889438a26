# scenes: the standard shader library (scenes/shaders/*.sl, RISpec 3.2.1 Appendix A) and the example
# shaders (scenes/shaders/examples/*.sl) are compiled at build time by the `giles` executable into
# <build>/shaders/NAME.slc, where the renderer finds its standard library (<exe dir>/../shaders).
# The RIB scenes themselves are plain data read from the source tree.
# The compiler executable is the target giles_cli (output name `giles`).
if(NOT TARGET giles_cli)
  return()
endif()

set(BUFFY_STANDARD_SHADERS
  null constant matte metal shinymetal plastic paintedplastic
  ambientlight distantlight pointlight spotlight shadowspot shadowdistant shadowpoint
  depthcue fog bumpy background)

set(BUFFY_EXAMPLE_SHADERS
  fbm_turbulence marble wood brick stripes toon orennayar ripples
  polkadots checker mirror occlusionmatte speedcolor arealight)

set(BUFFY_SHADER_OUTPUT_DIR ${CMAKE_BINARY_DIR}/shaders)
file(MAKE_DIRECTORY ${BUFFY_SHADER_OUTPUT_DIR})

set(buffy_slc_outputs)
# buffy_compile_shader(NAME SOURCE): one build rule SOURCE -> <build>/shaders/NAME.slc
function(buffy_compile_shader name source)
  set(out ${BUFFY_SHADER_OUTPUT_DIR}/${name}.slc)
  add_custom_command(
    OUTPUT ${out}
    COMMAND $<TARGET_FILE:giles_cli> -o ${out} ${source}
    DEPENDS giles_cli ${source}
    WORKING_DIRECTORY ${BUFFY_SHADER_OUTPUT_DIR}
    COMMENT "giles ${name}.sl"
    VERBATIM)
  set(buffy_slc_outputs ${buffy_slc_outputs} ${out} PARENT_SCOPE)
endfunction()

foreach(name IN LISTS BUFFY_STANDARD_SHADERS)
  buffy_compile_shader(${name} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${name}.sl)
endforeach()
foreach(name IN LISTS BUFFY_EXAMPLE_SHADERS)
  buffy_compile_shader(${name} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/examples/${name}.sl)
endforeach()

add_custom_target(standard_shaders ALL DEPENDS ${buffy_slc_outputs})
