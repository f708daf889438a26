// giles: the command-line SL compiler, a thin main over giles::Compiler.
//   giles shader.sl            -> ./NAME.slc (NAME: the shader the file defines)
//   giles -o out.slc -I dir -D NAME=VAL shader.sl
//   giles -E shader.sl         -> preprocessed text on stdout
//   giles --info shader.slc|shader.sl  (read through slander's loader: giles::read_shader_info)
// Exit status 0 on success, 1 on any error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "buffy/read_file.h"
#include "giles/compiler.h"

int main(int argc, char** argv) {
  CLI::App app{"giles: RenderMan Shading Language compiler (writes .slc)"};
  std::vector<std::string> inputs;
  std::string output;
  std::vector<std::string> includes, defines;
  bool preprocess_only = false, no_warnings = false, werror = false;
  std::string info;
  app.add_option("files", inputs, "SL source files");
  app.add_option("-o,--output", output, "output file (default: <shader name>.slc in the current folder)");
  app.add_option("-I", includes, "add an #include search folder")->allow_extra_args(false);
  app.add_option("-D", defines, "define a macro: NAME or NAME=VALUE")->allow_extra_args(false);
  app.add_flag("-E", preprocess_only, "preprocess only, to standard output");
  app.add_flag("-w", no_warnings, "no warnings");
  app.add_flag("--Werror", werror, "warnings are errors");
  app.add_option("--info", info, "print the shader type, name and parameters of a .slc or .sl file");
  CLI11_PARSE(app, argc, argv);

  giles::Options opts;
  opts.include_paths = includes;
  for (const auto& d : defines) {
    auto eq = d.find('=');
    if (eq == std::string::npos) opts.defines.push_back({d, "1"});
    else opts.defines.push_back({d.substr(0, eq), d.substr(eq + 1)});
  }
  opts.warnings = !no_warnings;
  opts.warnings_as_errors = werror;
  giles::Compiler compiler(opts);

  if (!info.empty()) {
    std::string slc;
    if (info.size() > 4 && info.substr(info.size() - 4) == ".slc") {
      std::string err;
      if (!buffy::read_file(info, &slc, &err)) {
        std::cerr << info << ": error: " << err << "\n";
        return 1;
      }
    } else {
      giles::Result r = compiler.compile(info);
      std::cerr << r.diagnostics_text();
      if (!r.ok) return 1;
      slc = r.slc;
    }
    giles::ShaderInfo si;
    buffy::StderrSink sink;
    if (!giles::read_shader_info(slc, info, si, sink)) return 1;
    std::cout << giles::format_shader_info(si);
    return 0;
  }

  if (inputs.empty()) {
    std::cerr << "giles: error: no input files (see --help)\n";
    return 1;
  }
  if (!output.empty() && inputs.size() > 1) {
    std::cerr << "giles: error: -o needs exactly one input file\n";
    return 1;
  }
  int status = 0;
  for (const auto& in : inputs) {
    if (preprocess_only) {
      giles::Result r = compiler.preprocess(in);
      std::cerr << r.diagnostics_text();
      if (!r.ok) {
        status = 1;
        continue;
      }
      if (output.empty()) std::cout << r.slc;
      else {
        std::ofstream o(output, std::ios::binary);
        o << r.slc;
      }
      continue;
    }
    giles::Result r = compiler.compile(in);
    std::cerr << r.diagnostics_text();
    if (!r.ok) {
      status = 1;
      continue;
    }
    if (r.no_shader) continue;  // functions only: checked, nothing to write (a note said so)
    // Named after the shader, as PRMan's shader, Aqsis' aqsl and Pixie's sdrc name theirs: a RIB
    // asks for the shader by that name (scales.sl defining fish_scales -> fish_scales.slc).
    const std::string base =
        r.shader_name.empty() ? std::filesystem::path(in).stem().string() : r.shader_name;
    std::string out = output.empty() ? base + ".slc" : output;
    std::ofstream o(out, std::ios::binary);
    o << r.slc;
    if (!o) {
      std::cerr << out << ": error: cannot write file\n";
      status = 1;
    }
  }
  return status;
}
