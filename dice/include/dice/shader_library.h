// ShaderLibrary: finds and loads shaders by name for one render.
//
//   name --search--> NAME.slc (loaded by slander) or NAME.sl (compiled in-process by giles)
//   search order: Option "searchpath" "shader" (with "&" = the previous path and "@" = the
//   standard library), the RIB file's folder, the current folder, then the standard library
//   (the folders given by the caller, typically <exe dir>/../shaders, and $BUFFY_SHADER_PATH).
// Programs are cached by name; a name that fails is reported once and remembered as missing.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "ribparse/diagnostics.h"

namespace slander {
class Program;
}

namespace dice {

class ShaderLibrary {
 public:
  // `standard_dirs`: the standard shader library folders (searched last, and for "@").
  ShaderLibrary(ribparse::DiagnosticSink& sink, std::vector<std::string> standard_dirs = {});

  // The folders searched, in order, for a scene with this search path and RIB file.
  std::vector<std::string> search_dirs(const std::vector<std::string>& searchpath,
                                       const std::string& rib_path) const;
  // Finds and loads `name` (cached). Null (after one error at `loc`) when it cannot be found or
  // does not load or compile; `fallback` ("the default surface is used") ends that message.
  std::shared_ptr<const slander::Program> load(const std::string& name,
                                               const std::vector<std::string>& dirs,
                                               const ribparse::SourceLoc& loc,
                                               std::string_view fallback = {});
  // The path a name resolves to ("" if none), without loading it.
  std::string find(const std::string& name, const std::vector<std::string>& dirs) const;

  // The standard library folders: <exe dir>/../shaders (when exe_path is given) and the entries
  // of $BUFFY_SHADER_PATH (colon-separated).
  static std::vector<std::string> default_standard_dirs(const std::string& exe_path);

 private:
  ribparse::DiagnosticSink& sink_;
  std::vector<std::string> standard_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const slander::Program>> cache_;
};

}  // namespace dice
