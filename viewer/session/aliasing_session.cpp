// The debug session's side of the aliasing analysis (aliasing.h): read the variable over the
// object's grids, let the VM compute its change per micropolygon exactly as a shader would
// (`Du(x) * du`, `Dv(x) * dv`, compiled by giles as watches and run on each grid), take the
// scene's PixelSamples from the engine, analyse, and describe the result in the state JSON.
#include <fmt/format.h>

#include <cctype>

#include "session_json.h"
#include "viewer/debug_session.h"

namespace buffy::viewer {

namespace {

// "name.x" / "name[2]": the expression SL can differentiate (name) and the component (0..2).
struct Component {
  std::string base;
  int index = -1;
};

Component split_component(const std::string& var) {
  Component c;
  const std::size_t dot = var.rfind('.');
  if (dot != std::string::npos && dot + 2 == var.size()) {
    static const std::string kNames[2] = {"xyz", "rgb"};
    for (const std::string& names : kNames)
      if (names.find(var[dot + 1]) != std::string::npos) c.index = int(names.find(var[dot + 1]));
    c.base = var.substr(0, dot);
    return c;
  }
  const std::size_t open = var.rfind('[');
  if (open != std::string::npos && var.back() == ']' && open + 3 == var.size() &&
      std::isdigit(static_cast<unsigned char>(var[open + 1]))) {
    c.index = var[open + 1] - '0';
    c.base = var.substr(0, open);
  }
  if (c.index > 2) c.index = -1;
  return c;
}

GridValues pick_channel(const GridValues& g, int channel) {
  GridValues out = g;
  out.channels = 1;
  out.data.resize(std::size_t(g.npoints()));
  for (int p = 0; p < g.npoints(); ++p) out.data[std::size_t(p)] = g.value(p, channel);
  return out;
}

}  // namespace

bool DebugSession::analyse_aliasing(const std::string& var, int spectrum_grid) {
  alias_var_ = var;
  alias_grid_ = spectrum_grid;
  refresh_aliasing();
  if (!alias_error_.empty()) {
    report("alias " + var + ": " + alias_error_);
    return false;
  }
  return true;
}

void DebugSession::clear_aliasing() {
  alias_var_.clear();
  alias_error_.clear();
  alias_.reset();
}

void DebugSession::refresh_aliasing() {
  if (alias_var_.empty() || !history_.live()) return;
  alias_.reset();
  alias_error_.clear();
  if (!debugging_) {
    alias_error_ = "no shader running";
    return;
  }
  std::vector<GridValues> values, du, dv;
  std::string error;
  if (!engine_->read(alias_var_, values, error)) {
    error.clear();
    if (!engine_->evaluate(alias_var_, values, error)) {
      alias_error_ = error;
      return;
    }
  }
  // The change per micropolygon as SL computes it: the VM's own Du/Dv on each grid.
  auto derive = [&](const char* fn, const char* step, std::vector<GridValues>& out) {
    std::string why;
    if (engine_->evaluate(fmt::format("{}(({})) * {}", fn, alias_var_, step), out, why))
      return true;
    const Component c = split_component(alias_var_);
    std::string why2;
    if (c.index >= 0 &&
        engine_->evaluate(fmt::format("{}(({})) * {}", fn, c.base, step), out, why2)) {
      for (GridValues& g : out)
        if (g.channels == 3) g = pick_channel(g, c.index);
      return true;
    }
    alias_error_ = fmt::format("cannot differentiate '{}': {}", alias_var_, why);
    return false;
  };
  if (!derive("Du", "du", du) || !derive("Dv", "dv", dv)) return;
  if (du.size() != values.size() || dv.size() != values.size()) {
    alias_error_ = "the derivatives do not cover every grid";
    return;
  }
  std::vector<AliasInput> inputs;
  for (std::size_t g = 0; g < values.size(); ++g) inputs.push_back({&values[g], &du[g], &dv[g]});
  AliasReport report;
  if (!viewer::analyse_aliasing(inputs, engine_->pixel_sampling(), alias_grid_, report,
                                alias_error_))
    return;
  report.var = alias_var_;
  alias_ = std::move(report);
}

void add_aliasing_state(const DebugSession& session, nlohmann::json& state) {
  const auto& a = session.aliasing();
  if (!a) {
    state["aliasing"] =
        session.aliasing_var().empty()
            ? nlohmann::json(nullptr)
            : nlohmann::json{{"var", session.aliasing_var()}, {"error", session.aliasing_error()}};
    return;
  }
  const AliasStats& s = a->stats;
  nlohmann::json j;
  j["var"] = a->var;
  j["points"] = s.points;
  j["measured"] = s.measured;
  j["aliasing"] = s.aliasing;
  j["fraction"] = s.fraction;
  j["area"] = s.measured_area;
  j["aliasing_area"] = s.aliasing_area;
  j["grid_limited"] = s.grid_limited;
  j["max_frequency"] = s.max_frequency;
  j["max_ratio"] = s.max_ratio;
  j["pixel_samples"] = {a->sampling.x, a->sampling.y};
  j["pixel_nyquist"] = {s.pixel_nyquist_x, s.pixel_nyquist_y};
  j["grid_nyquist"] = s.grid_nyquist;
  j["change_per_micropolygon"] = {{"max_u", s.max_change_u},
                                  {"max_v", s.max_change_v},
                                  {"mean_u", s.mean_change_u},
                                  {"mean_v", s.mean_change_v}};
  j["change_per_pixel"] = {{"max", s.max_change_pixel}, {"mean", s.mean_change_pixel}};
  nlohmann::json limit = nlohmann::json::array();
  if (a->spectrum.has_limit)
    for (int k = 0; k < 4; ++k)
      limit.push_back(
          {a->spectrum.limit[std::size_t(k) * 2], a->spectrum.limit[std::size_t(k) * 2 + 1]});
  j["spectrum"] = {{"size", a->spectrum.size},
                   {"grid", a->spectrum.grid},
                   {"power_beyond", a->spectrum.power_beyond},
                   {"limit", limit}};
  state["aliasing"] = j;
}

}  // namespace buffy::viewer
