// A synthetic SessionEngine for the GUI's own tests: a 320×240 "render" of two discs (objects
// 1 "left" and 2 "right") that lands in 4 buckets, each disc one 12×12 grid with raster
// positions, and a 6-line "shader" whose steps change one variable `x` (line number × s) and a
// mask that drops half the points on line 4. It exercises the window, panels, script runner and
// screenshots without the renderer; the real-engine tests use scenes/ (see CMakeLists.txt).
#pragma once

#include <memory>

#include "viewer/debug_session.h"

std::unique_ptr<buffy::viewer::SessionEngine> make_synthetic_engine();
