// The Debug Adapter Protocol server (dap_server.h) over a DebugSession.
#include "viewer/dap_server.h"

#include "viewer/image_engine.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <istream>
#include <ostream>

namespace buffy::viewer {

namespace {

using nlohmann::json;

constexpr int kScopeKinds = 3;          // Locals, Parameters, Globals
constexpr int kStatsBase = 1 << 20;     // variablesReference of a variable's statistics
const char* const kScopeNames[kScopeKinds] = {"Locals", "Parameters", "Globals"};
const char* const kScopeOf[kScopeKinds] = {"local", "param", "global"};

std::string number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Inf" : "-Inf";
  return fmt::format("{:.6g}", v);
}

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// The launch arguments of an image shader: "inputs" ["[NAME=]FILE", ...], "params" {NAME: number,
// [numbers] or string}, "res" [w, h], "tile" N.
bool image_options(const json& args, ImageDebugOptions& out, std::string& error) {
  if (args.contains("inputs")) {
    const json& in = args["inputs"];
    if (!in.is_array()) {
      error = "launch: \"inputs\" is a list of \"[NAME=]FILE\" strings";
      return false;
    }
    for (const json& i : in) {
      if (!i.is_string()) {
        error = "launch: \"inputs\" is a list of \"[NAME=]FILE\" strings";
        return false;
      }
      out.inputs.push_back(i.get<std::string>());
    }
  }
  if (args.contains("params")) {
    const json& params = args["params"];
    if (!params.is_object()) {
      error = "launch: \"params\" is an object {NAME: value}";
      return false;
    }
    for (const auto& [name, value] : params.items()) {
      std::string text;
      if (value.is_string()) text = value.get<std::string>();
      else if (value.is_number()) text = fmt::format("{}", value.get<double>());
      else if (value.is_array() && std::all_of(value.begin(), value.end(), [](const json& v) { return v.is_number(); })) {
        for (const json& v : value) text += (text.empty() ? "" : ",") + fmt::format("{}", v.get<double>());
      } else {
        error = "launch: parameter \"" + name + "\" wants a number, a list of numbers or a string";
        return false;
      }
      out.params.emplace_back(name, text);
    }
  }
  if (args.contains("res")) {
    const json& r = args["res"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number_integer() || !r[1].is_number_integer() || r[0].get<int>() < 1 ||
        r[1].get<int>() < 1 || r[0].get<int>() > 65536 || r[1].get<int>() > 65536) {
      error = "launch: \"res\" is [width, height] (1..65536)";
      return false;
    }
    out.xres = r[0].get<int>();
    out.yres = r[1].get<int>();
  }
  if (args.contains("tile")) {
    if (!args["tile"].is_number_integer() || args["tile"].get<int>() < 1 || args["tile"].get<int>() > 4096) {
      error = "launch: \"tile\" is a tile edge in pixels (1..4096)";
      return false;
    }
    out.tile = args["tile"].get<int>();
  }
  return true;
}

}  // namespace

DapServer::DapServer(EngineFactory make_engine)
    : make_engine_(std::move(make_engine)) {}

DapServer::~DapServer() = default;

json DapServer::response(const json& request, bool success, json body, const std::string& message) {
  json r = {{"seq", seq_++},
            {"type", "response"},
            {"request_seq", request.value("seq", 0)},
            {"command", request.value("command", std::string())},
            {"success", success}};
  if (!body.is_null() && !body.empty()) r["body"] = std::move(body);
  if (!message.empty()) r["message"] = message;
  return r;
}

json DapServer::event(const std::string& name, json body) {
  json e = {{"seq", seq_++}, {"type", "event"}, {"event", name}};
  if (!body.empty()) e["body"] = std::move(body);
  return e;
}

void DapServer::choose_focus(int x, int y) {
  focus_grid_ = 0;
  focus_point_ = -1;
  std::vector<GridValues> grids;
  std::string error;
  if (!session_->read("P", grids, error)) return;
  double best = 1e30;
  for (std::size_t g = 0; g < grids.size(); ++g)
    for (int i = 0; i < grids[g].npoints() && std::size_t(i) * 2 + 1 < grids[g].raster.size(); ++i) {
      const double dx = grids[g].raster[i * 2] - (x + 0.5), dy = grids[g].raster[i * 2 + 1] - (y + 0.5);
      if (dx * dx + dy * dy < best) best = dx * dx + dy * dy, focus_grid_ = int(g), focus_point_ = i;
    }
}

bool DapServer::launch(const json& args, std::string& error) {
  const auto text_arg = [&](const char* name) {
    return args.contains(name) && args[name].is_string() ? args[name].get<std::string>() : std::string();
  };
  const std::string scene = text_arg("scene"), shader = text_arg("shader"), image = text_arg("image");
  stop_on_entry_ = args.value("stopOnEntry", false);
  if (int(!scene.empty()) + int(!shader.empty()) + int(!image.empty()) != 1) {
    error = "launch: give \"scene\" (a RIB file), \"shader\" (an .sl file) or \"image\" (an image shader)";
    return false;
  }
  const MessageSink output = [this](const std::string& m) {
    std::lock_guard<std::mutex> lock(output_mutex_);
    pending_output_.push_back(m);
  };
  if (!image.empty()) {
    ImageDebugOptions options;
    if (!image_options(args, options, error)) return false;
    session_ = std::make_unique<DebugSession>(make_image_engine(std::move(options), output), output);
  } else {
    session_ = std::make_unique<DebugSession>(make_engine_(output), output);
  }
  const std::string document = !scene.empty() ? scene : !shader.empty() ? shader : image;
  if (!session_->open(document)) {
    error = "launch: cannot open " + document;
    return false;
  }
  session_->wait_render();
  RenderFrame frame;
  session_->update_frame(frame);
  int px = frame.width / 2, py = frame.height / 2;
  bool picked = false;
  if (!scene.empty() && args.contains("object")) {
    if (!args["object"].is_string()) {
      error = "launch: \"object\" is an identifier name (a string)";
      return false;
    }
    picked = session_->select_named(args["object"].get<std::string>());
  } else if (!scene.empty() || (!image.empty() && args.contains("pixel"))) {
    const json& p = args.contains("pixel") ? args["pixel"] : json();
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      error = !image.empty() ? "launch: \"pixel\" is [x, y]" : "launch: a scene needs \"object\" (name) or \"pixel\" [x, y]";
      return false;
    }
    px = p[0].get<int>();
    py = p[1].get<int>();
    picked = session_->pick(px, py);
  } else {
    picked = session_->pick(px, py);
  }
  if (!picked) {
    error = "launch: no object to debug (see the output)";
    return false;
  }
  if (args.contains("pixel") || scene.empty()) choose_focus(px, py);
  launched_ = true;
  return true;
}

std::string DapServer::value_text(const std::vector<GridValues>& grids) const {
  if (grids.empty()) return "?";
  const int g = std::clamp(focus_grid_, 0, int(grids.size()) - 1);
  const GridValues& grid = grids[g];
  int p = focus_point_;
  if (grid.npoints() == 1) p = 0;
  if (p < 0 || p >= grid.npoints()) {
    p = 0;
    for (int i = 0; i < grid.npoints(); ++i)
      if (grid.is_active(i)) {
        p = i;
        break;
      }
  }
  if (grid.channels == 1) return number(grid.value(p, 0));
  std::string out = "(";
  for (int c = 0; c < grid.channels; ++c) out += (c ? ", " : "") + number(grid.value(p, c));
  return out + ")";
}

json DapServer::variables(int reference) {
  json list = json::array();
  if (reference >= kStatsBase) {
    // A variable's statistics over the active points of every grid: its children.
    const int k = reference - kStatsBase;
    const int frame = k / 4096;
    const std::vector<VariableInfo> vars = session_->variables_in_frame(frame);
    const int index = k % 4096;
    if (index >= int(vars.size())) return list;
    std::vector<GridValues> grids;
    std::string error;
    if (!session_->read_in_frame(vars[index].name, grids, error, frame)) return list;
    std::vector<const GridValues*> ptrs;
    for (const GridValues& g : grids) ptrs.push_back(&g);
    const GridStats st = compute_stats(ptrs);
    const std::pair<const char*, std::string> rows[] = {
        {"min", number(st.min)},   {"max", number(st.max)},          {"mean", number(st.mean)},
        {"stddev", number(st.stddev)}, {"NaN", std::to_string(st.nan_count)}, {"Inf", std::to_string(st.inf_count)},
        {"active points", std::to_string(st.points)}};
    for (const auto& [name, value] : rows) list.push_back({{"name", name}, {"value", value}, {"variablesReference", 0}});
    return list;
  }
  const int frame = (reference - 1) / kScopeKinds, kind = (reference - 1) % kScopeKinds;
  const std::vector<VariableInfo> vars = session_->variables_in_frame(frame);
  for (std::size_t i = 0; i < vars.size(); ++i) {
    const VariableInfo& v = vars[i];
    if (v.scope != kScopeOf[kind]) continue;
    std::vector<GridValues> grids;
    std::string error;
    const bool ok = session_->read_in_frame(v.name, grids, error, frame);
    list.push_back({{"name", v.name},
                    {"value", ok ? value_text(grids) : error},
                    {"type", (v.varying ? "varying " : "uniform ") + v.type},
                    {"variablesReference", ok && v.varying ? kStatsBase + frame * 4096 + int(i) : 0}});
  }
  return list;
}

void DapServer::after_move(bool ok, const char* reason, std::vector<json>& out) {
  if (!ok) {
    out.push_back(event("output", {{"category", "stderr"}, {"output", "the step failed\n"}}));
  }
  if (session_->stop_reason() == StopReason::Finished && session_->history().live()) {
    if (!terminated_) {
      out.push_back(event("terminated"));
      out.push_back(event("exited", {{"exitCode", 0}}));
      terminated_ = true;
    }
    return;
  }
  std::string why = reason;
  std::string text;
  if (session_->stop_reason() == StopReason::Breakpoint) why = "breakpoint";
  if (const auto& f = session_->fault()) {
    why = "exception";
    text = fmt::format("{} produced at line {} by {}", f->nan ? "NaN" : "Inf", f->line, f->instruction);
  }
  json body = {{"reason", why}, {"threadId", focus_grid_ + 1}, {"allThreadsStopped", true}};
  if (!text.empty()) body["text"] = text;
  out.push_back(event("stopped", body));
}

std::vector<json> DapServer::handle(const json& m) {
  std::vector<json> out;
  if (!m.is_object() || m.value("type", std::string()) != "request" || !m.contains("command") ||
      !m["command"].is_string()) {
    out.push_back(event("output", {{"category", "stderr"}, {"output", "ignored a message that is not a request\n"}}));
    return out;
  }
  const std::string cmd = m["command"];
  const json args = m.contains("arguments") && m["arguments"].is_object() ? m["arguments"] : json::object();
  auto flush_output = [&] {
    std::vector<std::string> texts;
    {
      std::lock_guard<std::mutex> lock(output_mutex_);
      texts.swap(pending_output_);
    }
    for (const std::string& text : texts)
      out.push_back(event("output", {{"category", "console"}, {"output", text + "\n"}}));
  };
  auto need_session = [&]() -> bool {
    if (session_ && launched_) return true;
    out.push_back(response(m, false, {}, "not launched"));
    return false;
  };
  if (cmd == "initialize") {
    lines_from_1_ = args.value("linesStartAt1", true);
    out.push_back(response(m, true,
                           {{"supportsConfigurationDoneRequest", true},
                            {"supportsConditionalBreakpoints", true},
                            {"supportsHitConditionalBreakpoints", true},
                            {"supportsEvaluateForHovers", true},
                            {"supportsStepBack", true},
                            {"supportsTerminateRequest", false}}));
    out.push_back(event("initialized"));
    return out;
  }
  if (cmd == "launch") {
    std::string error;
    const bool ok = launch(args, error);
    flush_output();
    out.push_back(response(m, ok, {}, error));
    return out;
  }
  if (cmd == "disconnect") {
    out.push_back(response(m, true));
    done_ = true;
    return out;
  }
  if (cmd == "setExceptionBreakpoints") {
    out.push_back(response(m, true, {{"breakpoints", json::array()}}));
    return out;
  }
  if (!need_session()) return out;
  const int base = lines_from_1_ ? 0 : 1;  // session lines are 1-based
  if (cmd == "setBreakpoints") {
    const std::string path = args.contains("source") ? args["source"].value("path", std::string()) : std::string();
    const bool surface = file_name(path) == file_name(session_->source_path());
    // Another shader of the object (a light, the displacement, the atmosphere), or a header one
    // of them includes: its own file.
    bool other = false;
    if (!surface && session_->selected())
      for (const ShaderRef& sh : session_->selected()->shaders) {
        other |= !sh.source_path.empty() && file_name(sh.source_path) == file_name(path);
        for (const std::string& f : sh.files) other |= file_name(f) == file_name(path);
      }
    const bool ours = surface || other;
    const std::string bp_file = surface ? std::string() : path;
    json list = json::array();
    if (ours) session_->clear_breakpoints_in(bp_file);
    if (args.contains("breakpoints") && args["breakpoints"].is_array())
      for (const json& b : args["breakpoints"]) {
        const int line = b.value("line", 0) + base;
        int hits = 0;
        if (b.contains("hitCondition") && b["hitCondition"].is_string()) {
          const std::string h = b["hitCondition"];  // "3", "== 3": stop at the 3rd hit
          const std::size_t digit = h.find_first_of("0123456789");
          if (digit != std::string::npos) hits = std::atoi(h.c_str() + digit);
        }
        if (ours && line > 0) session_->set_breakpoint(line, b.value("condition", std::string()), hits, bp_file);
        json r = {{"verified", ours && line > 0}, {"line", line - base}};
        if (!ours) r["message"] = "not a source of the debugged object's shaders (" + file_name(session_->source_path()) + ")";
        list.push_back(r);
      }
    out.push_back(response(m, true, {{"breakpoints", list}}));
    return out;
  }
  if (cmd == "configurationDone") {
    out.push_back(response(m, true));
    configured_ = true;
    if (stop_on_entry_) {
      out.push_back(event("stopped", {{"reason", "entry"}, {"threadId", focus_grid_ + 1}, {"allThreadsStopped", true}}));
    } else {
      const bool ok = session_->continue_();
      flush_output();
      after_move(ok, "breakpoint", out);
    }
    return out;
  }
  if (cmd == "threads") {
    json threads = json::array();
    for (int g = 0; g < std::max(1, session_->grid_count()); ++g)
      threads.push_back({{"id", g + 1}, {"name", fmt::format("{} grid {}", session_->shader_name(), g + 1)}});
    out.push_back(response(m, true, {{"threads", threads}}));
    return out;
  }
  if (cmd == "continue" || cmd == "next" || cmd == "stepIn" || cmd == "stepOut" || cmd == "stepBack" ||
      cmd == "reverseContinue" || cmd == "pause") {
    bool ok = true;
    const char* reason = "step";
    if (cmd == "continue") ok = session_->continue_(), reason = "breakpoint";
    else if (cmd == "next") ok = session_->step_over();
    else if (cmd == "stepIn") ok = session_->step_line();
    else if (cmd == "stepOut") ok = session_->step_out();
    else if (cmd == "stepBack") ok = session_->history_back();
    else if (cmd == "reverseContinue") {
      // Back to the previous recorded breakpoint stop, else the oldest stop.
      ok = session_->history_back();
      while (ok && session_->stop_reason() != StopReason::Breakpoint && session_->history().index() > 0)
        ok = session_->history_back();
      reason = "breakpoint";
    } else {
      reason = "pause";  // the session runs each request to its stop: already paused
    }
    flush_output();
    json body = json::object();
    if (cmd == "continue") body["allThreadsContinued"] = true;
    out.push_back(response(m, true, body));
    after_move(ok || cmd == "stepBack" || cmd == "reverseContinue", reason, out);
    return out;
  }
  if (cmd == "stackTrace") {
    json frames = json::array();
    const std::vector<FrameInfo> fs = session_->frames();
    for (std::size_t k = 0; k < fs.size(); ++k) {
      const std::string path = fs[k].file.empty() ? session_->source_path() : fs[k].file;
      // Frames of the surface being debugged keep their function's name; those of its other
      // shaders say which: a shader's body by the shader ("distantlight light 'key'"), a
      // function by itself and its shader ("bands (dented displacement)"). source.origin
      // names every frame's shader.
      const std::string& shader = fs[k].shader;
      const bool surface = shader.empty() || shader == session_->shader_name() + " surface";
      const std::string name = surface                                   ? fs[k].function
                               : shader.rfind(fs[k].function + " ", 0) == 0 ? shader
                                                                          : fs[k].function + " (" + shader + ")";
      json source = {{"name", file_name(path)}, {"path", path}};
      if (!shader.empty()) source["origin"] = shader;
      frames.push_back({{"id", int(k)},
                        {"name", name},
                        {"source", source},
                        {"line", fs[k].line - base},
                        {"column", lines_from_1_ ? 1 : 0}});
    }
    out.push_back(response(m, true, {{"stackFrames", frames}, {"totalFrames", frames.size()}}));
    return out;
  }
  if (cmd == "scopes") {
    const int frame = args.value("frameId", 0);
    json scopes = json::array();
    for (int k = 0; k < kScopeKinds; ++k)
      scopes.push_back({{"name", kScopeNames[k]},
                        {"variablesReference", 1 + frame * kScopeKinds + k},
                        {"expensive", k == 2},
                        {"presentationHint", k == 0 ? "locals" : k == 1 ? "arguments" : "registers"}});
    out.push_back(response(m, true, {{"scopes", scopes}}));
    return out;
  }
  if (cmd == "variables") {
    const int ref = args.value("variablesReference", 0);
    if (ref <= 0) {
      out.push_back(response(m, false, {}, "no such variables reference"));
      return out;
    }
    out.push_back(response(m, true, {{"variables", variables(ref)}}));
    return out;
  }
  if (cmd == "evaluate") {
    const std::string expr = args.value("expression", std::string());
    const int frame = args.value("frameId", 0);
    if (expr.rfind("alias ", 0) == 0) {  // "alias EXPR": the aliasing analysis' statistics (docs/viewer.md)
      if (!session_->analyse_aliasing(expr.substr(6))) {
        out.push_back(response(m, false, {}, session_->aliasing_error()));
        return out;
      }
      const AliasReport& r = *session_->aliasing();
      const std::string text = fmt::format(
          "aliasing on {:.1f}% of the object ({} of {} points), max frequency {} cycles/pixel = {}x the limit "
          "(PixelSamples {} x {}), grid Nyquist {}",
          r.stats.fraction * 100.0, r.stats.aliasing, r.stats.measured, number(r.stats.max_frequency),
          number(r.stats.max_ratio), r.sampling.x, r.sampling.y, number(r.stats.grid_nyquist));
      out.push_back(response(m, true, {{"result", text}, {"variablesReference", 0}}));
      return out;
    }
    std::vector<GridValues> grids;
    std::string error, watch_error;
    bool ok = session_->read_in_frame(expr, grids, error, frame);
    if (!ok) ok = session_->evaluate(expr, grids, watch_error);
    if (!ok) {
      out.push_back(response(m, false, {}, watch_error.empty() ? error : watch_error));
      return out;
    }
    std::vector<const GridValues*> ptrs;
    for (const GridValues& g : grids) ptrs.push_back(&g);
    const GridStats st = compute_stats(ptrs);
    std::string text = value_text(grids);
    if (st.points > 1)
      text += fmt::format("  [min {} max {} mean {}{}]", number(st.min), number(st.max), number(st.mean),
                          st.nan_count ? fmt::format(" NaN {}", st.nan_count) : std::string());
    out.push_back(response(m, true, {{"result", text}, {"variablesReference", 0}}));
    return out;
  }
  out.push_back(response(m, false, {}, "unsupported request '" + cmd + "'"));
  return out;
}

int run_dap(std::istream& in, std::ostream& out, DapServer& server) {
  auto send = [&](const json& j) {
    const std::string text = j.dump();
    out << "Content-Length: " << text.size() << "\r\n\r\n" << text;
    out.flush();
  };
  std::uint64_t seq = 1u << 30;  // our own events about bad input
  while (!server.done()) {
    std::string line;
    std::size_t length = 0;
    bool have_length = false, eof = false;
    while (true) {  // headers up to the empty line
      if (!std::getline(in, line)) {
        eof = true;
        break;
      }
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) {
        if (have_length) break;
        continue;
      }
      const std::string key = "Content-Length:";
      if (line.compare(0, key.size(), key) == 0) {
        length = std::strtoull(line.c_str() + key.size(), nullptr, 10);
        have_length = length > 0 && length < (std::size_t(64) << 20);
      }
    }
    if (eof) break;
    std::string body(length, '\0');
    in.read(body.data(), std::streamsize(length));
    if (std::size_t(in.gcount()) != length) break;
    const json message = json::parse(body, nullptr, false);
    if (message.is_discarded()) {
      send({{"seq", seq++}, {"type", "event"}, {"event", "output"},
            {"body", {{"category", "stderr"}, {"output", "buffy dap: a message is not valid JSON\n"}}}});
      continue;
    }
    for (const json& reply : server.handle(message)) send(reply);
  }
  return 0;
}

}  // namespace buffy::viewer
