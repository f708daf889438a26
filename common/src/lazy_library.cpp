// buffy::LazyLibrary (include/buffy/lazy_library.h).
#include "buffy/lazy_library.h"

#include <dlfcn.h>

namespace buffy {

LazyLibrary::LazyLibrary(std::string what, std::initializer_list<const char*> sonames)
    : what_(std::move(what)), sonames_(sonames.begin(), sonames.end()) {}

bool LazyLibrary::load(std::string* error) {
  std::call_once(once_, [this] {
    std::string tried;
    for (const std::string& name : sonames_) {
      // Never unloaded: its functions may be called until exit (atexit handlers, threads).
      handle_ = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle_) return;
      const char* e = dlerror();
      tried += (tried.empty() ? "" : "; ") + std::string(e ? e : name + ": dlopen failed");
    }
    error_ = "cannot load " + what_ + ": " + tried;
  });
  if (!handle_ && error) *error = error_;
  return handle_ != nullptr;
}

void* LazyLibrary::symbol(const char* name, std::string* error) {
  if (!load(error)) return nullptr;
  void* p = dlsym(handle_, name);
  if (!p && error) *error = what_ + " has no function " + name;
  return p;
}

}  // namespace buffy
