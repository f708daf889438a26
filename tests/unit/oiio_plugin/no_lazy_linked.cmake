# Fails when an executable maps, at start-up, a library that Buffy opens on first use
# (buffy/lazy_library.h): Embree, FFTW, GLFW, OpenGL, X11, libstb, libtiff, libpng. -DEXES="a;b"
foreach(exe ${EXES})
  execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_TRACE_LOADED_OBJECTS=1 ${exe}
                  OUTPUT_VARIABLE libs RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cannot list the libraries of ${exe}")
  endif()
  foreach(lib libembree libfftw3 libglfw libOpenGL libGL[.] libX11 libstb libtiff libpng)
    if(libs MATCHES "${lib}")
      string(REGEX MATCH "[^\t\n ]*${lib}[^\t\n ]*" found "${libs}")
      message(FATAL_ERROR "${exe} links ${found} at start-up (it is opened on first use)")
    endif()
  endforeach()
  string(REGEX MATCHALL "\n" lines "${libs}")
  list(LENGTH lines n)
  message(STATUS "${exe}: ${n} shared libraries, none of those opened on first use")
endforeach()
