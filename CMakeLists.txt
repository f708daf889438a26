# Buffy: a RenderMan shader development environment.
# One library target per module folder; executables (buffy, giles) land in build/bin/.
cmake_minimum_required(VERSION 3.20)
project(buffy VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(BUFFY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUFFY_WERROR "Treat warnings as errors in our own code" ON)
option(BUFFY_BUILD_VIEWER "Build the GUI (needs GLFW, ImGui, OpenGL)" ON)
option(BUFFY_BUILD_BENCH "Build the benchmarks" ON)
# OFF drops -g from RelWithDebInfo (the same -O2 code, about 30% less compile time): what
# `setup.sh --tests` (tests/run.sh) configures a fresh build/ with.
option(BUFFY_DEBUG_INFO "Debug information in RelWithDebInfo builds" ON)
if(NOT BUFFY_DEBUG_INFO)
  foreach(lang C CXX)
    string(REGEX REPLACE "(^| )-g( |$)" " " CMAKE_${lang}_FLAGS_RELWITHDEBINFO
                         "${CMAKE_${lang}_FLAGS_RELWITHDEBINFO}")
  endforeach()
endif()
# OFF builds only the language side (ribparse, giles, slander) and its tests: the sanitizer
# build that tests/run.sh makes for the parser, the compiler and the VM.
option(BUFFY_BUILD_RENDERER "Build the renderer, the viewer and the scenes" ON)

# Warnings for our own targets only (foreign headers are included as SYSTEM).
add_library(buffy_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports a false -Wrestrict inside std::string's operator+ at -O2
# (GCC bug 105329), so it cannot be an error.
target_compile_options(buffy_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> $<$<BOOL:${BUFFY_WERROR}>:-Werror>)
# lld links the executables several times faster than GNU ld (the test executables each link the
# big static libraries); used when the compiler accepts it (Debian: package lld, in setup.sh).
option(BUFFY_LLD "Link with lld when available" ON)
if(BUFFY_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld BUFFY_HAVE_LLD)
  if(BUFFY_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()
if(BUFFY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (see ../shared/deps.md; two Debian packaging faults are worked around) ----
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(fmt REQUIRED)
find_package(Imath REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
# OpenImageIO's CMake config lists /usr/include/opencv4 (not shipped): use pkg-config instead.
# Only the plugin oiio_plugin/ (libbuffy_oiio.so, opened on first use) links it.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# The everyday display formats, written directly (dice/src/output/image_file.cpp).
pkg_check_modules(TIFF REQUIRED IMPORTED_TARGET libtiff-4)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
# OpenSubdiv's CMake config references libosdGPU.a (not shipped): make our own imported target.
find_library(OSD_CPU_LIBRARY osdCPU REQUIRED)
find_path(OSD_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
add_library(buffy_opensubdiv INTERFACE)
target_link_libraries(buffy_opensubdiv INTERFACE ${OSD_CPU_LIBRARY})
target_include_directories(buffy_opensubdiv SYSTEM INTERFACE ${OSD_INCLUDE_DIR})
if(BUFFY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
if(BUFFY_BUILD_RENDERER AND BUFFY_BUILD_VIEWER)
  find_package(glfw3 REQUIRED)
  find_package(OpenGL REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
endif()

enable_testing()

add_subdirectory(common)
add_subdirectory(oiio_plugin)
add_subdirectory(ribparse)
add_subdirectory(giles)
add_subdirectory(slander)
if(BUFFY_BUILD_RENDERER)
  add_subdirectory(dice)
  add_subdirectory(imgshade)
  add_subdirectory(viewer)
  add_subdirectory(scenes)
endif()
add_subdirectory(tests)

# Unity builds of the libraries: each compiles as a few translation units of up to eight files
# (its headers, fmt, Imath, TBB and the standard library parsed once per unit, not once per
# file), which halves their compile time (504 -> 245 CPU-s for the renderer's libraries, -O2).
# OFF for an edit-compile loop where one changed file should rebuild alone. File-local names
# must therefore be unique across a library's files (a clash is a compile error, not a bug).
option(BUFFY_UNITY_BUILD "Compile each library as a few unity translation units" ON)
if(BUFFY_UNITY_BUILD)
  foreach(lib buffy_common buffy_oiio buffy_oiio_loader ribparse giles slander slander_tables
              dice dice_scene dice_output buffy_session buffy_gui)
    if(TARGET ${lib})
      set_target_properties(${lib} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    endif()
  endforeach()
endif()
