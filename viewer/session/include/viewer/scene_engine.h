// The SessionEngine that drives the real renderer (dice) and VM (slander): a RIB scene, or one
// .sl shader on a preview sphere, rendered on a worker thread; a picked object re-diced exactly
// as the render did and its surface shader run grid by grid under slander's debug Execution.
#pragma once

#include <memory>

#include "viewer/debug_session.h"

namespace buffy::viewer {

std::unique_ptr<SessionEngine> make_scene_engine(MessageSink sink);

}  // namespace buffy::viewer
