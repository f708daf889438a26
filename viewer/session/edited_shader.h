// A shader source edited in the debugger, as both engines run it: compiled by giles (its errors
// become CompileErrors for the editor), loaded by slander, and instanced with the parameter
// values and shader space of the instance it replaces.
#pragma once

#include <slander/program.h>
#include <slander/shading_engine.h>

#include <memory>
#include <string>
#include <vector>

#include "viewer/debug_session.h"

namespace buffy::viewer {

// Null after an error: compile errors in `errors`, a load failure in `error`.
std::shared_ptr<const slander::Program> compile_edited(const std::string& source, const std::string& name,
                                                       const std::vector<std::string>& include_paths,
                                                       std::vector<CompileError>& errors, std::string& error);

std::unique_ptr<slander::ShaderInstance> edited_instance(std::shared_ptr<const slander::Program> edited,
                                                         const slander::ShaderInstance& base);

}  // namespace buffy::viewer
