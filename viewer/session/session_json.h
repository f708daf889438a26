// The state-JSON fields of the aliasing analysis and of range checks (kept beside their code,
// aliasing_session.cpp and range_check.cpp; DebugSession::state_json calls them).
#pragma once

#include <nlohmann/json.hpp>

#include "viewer/debug_session.h"
#include "viewer/range_check.h"

namespace buffy::viewer {

// "range": [lo, hi] and "out_of_range": N on an inspector with a range check.
void add_range_state(const Inspector& inspector, nlohmann::json& out);
// "aliasing": null, or the analysis' statistics and spectrum (docs/viewer.md).
void add_aliasing_state(const DebugSession& session, nlohmann::json& state);

}  // namespace buffy::viewer
