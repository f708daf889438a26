// make_scene_engine for a build without the renderer modules: there is no engine to make, and
// `buffy view` says so (see scene_engine.h). engine_scene.cpp replaces this file when they exist.
#include "viewer/scene_engine.h"

namespace buffy::viewer {

std::unique_ptr<SessionEngine> make_scene_engine(MessageSink) { return nullptr; }

}  // namespace buffy::viewer
