# slander benchmark (prints figures; not a test): VM vs plain C++ loops, points shaded per second.
if(TARGET giles)
  add_executable(bench_slander bench_vm.cpp)
  target_include_directories(bench_slander PRIVATE ${CMAKE_SOURCE_DIR}/slander/src)
  target_link_libraries(bench_slander PRIVATE slander giles buffy_warnings Imath::Imath)
  # The native loops get the same vectoriser settings as the VM's kernels (slander/CMakeLists.txt).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(bench_slander PRIVATE $<$<NOT:$<CONFIG:Debug>>:-ftree-vectorize -fvect-cost-model=dynamic -fno-math-errno>)
  endif()
endif()
