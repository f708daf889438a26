// A shared library opened with dlopen on first use, so that a process which never needs it does
// not pay for loading it at start-up (every DT_NEEDED library costs each `buffy` process its
// mapping and relocation before main; docs/output.md "Start-up").
//
// Used for what only some commands need: Embree (dice/src/raytrace/embree_lazy.cpp), GLFW and
// OpenGL (viewer/gui/glfw_lazy.cpp), FFTW (viewer/session/aliasing.cpp). The library is the real
// one, found by its soname as the dynamic loader would find a DT_NEEDED entry.
#pragma once

#include <initializer_list>
#include <mutex>
#include <string>
#include <vector>

namespace buffy {

class LazyLibrary {
 public:
  // `sonames`: tried in order (the first that opens is used). `what` names the library in
  // messages ("cannot load Embree (libembree3.so.3): ...").
  LazyLibrary(std::string what, std::initializer_list<const char*> sonames);
  LazyLibrary(const LazyLibrary&) = delete;
  LazyLibrary& operator=(const LazyLibrary&) = delete;

  // Opens the library (once per process; thread-safe). False with *error set when it cannot be
  // opened.
  bool load(std::string* error = nullptr);
  // The address of `name` in the library (opening it first); nullptr when the library or the
  // symbol is missing (the reason in *error).
  void* symbol(const char* name, std::string* error = nullptr);

 private:
  std::string what_;
  std::vector<std::string> sonames_;
  std::once_flag once_;
  void* handle_ = nullptr;
  std::string error_;
};

}  // namespace buffy

// Defines the C function `name` (declared by the library's header, which must be included: the
// compiler checks the signature) as a forwarder to the library's own, looked up on the first
// call through `library` (an expression yielding a buffy::LazyLibrary&). When the library or the
// function is missing, the forwarder returns 0 (null, or nothing) without calling it.
//   BUFFY_LAZY_FORWARD(embree(), RTCScene, rtcNewScene, (RTCDevice device), (device))
#define BUFFY_LAZY_FORWARD(library, ret, name, params, args)                              \
  ret name params {                                                                      \
    static const auto fn = reinterpret_cast<decltype(&::name)>((library).symbol(#name)); \
    if (!fn) return static_cast<ret>(0);                                                 \
    return fn args;                                                                      \
  }
