// The debugger's edited shader source (edited_shader.h).
#include "edited_shader.h"

#include <fmt/format.h>
#include <giles/compiler.h>

#include "session_messages.h"

namespace buffy::viewer {

std::shared_ptr<const slander::Program> compile_edited(const std::string& source, const std::string& name,
                                                       const std::vector<std::string>& include_paths,
                                                       std::vector<CompileError>& errors, std::string& error) {
  giles::Options options;
  options.include_paths = include_paths;
  const giles::Result result = giles::Compiler(options).compile_buffer(source, name);
  for (const giles::Diagnostic& d : result.diagnostics)
    if (d.severity == giles::Severity::Error) errors.push_back(compile_error(d));
  if (!result.ok) return nullptr;
  MessageCollector load_sink;
  auto program = slander::load_slc_text(result.slc, name, load_sink);
  if (!program) {
    error = fmt::format("the recompiled shader does not load:\n{}", load_sink.take());
    return nullptr;
  }
  return program;
}

std::unique_ptr<slander::ShaderInstance> edited_instance(std::shared_ptr<const slander::Program> edited,
                                                         const slander::ShaderInstance& base) {
  auto instance = std::make_unique<slander::ShaderInstance>(std::move(edited));
  instance->params = base.params;
  instance->shader_to_current = base.shader_to_current;
  return instance;
}

}  // namespace buffy::viewer
