// The process-wide texture system of programs that shade without a renderer of their own.
#pragma once

#include "slander/shading_engine.h"

namespace slander {

// One texture system for the whole process, never destroyed, for programs that shade without a
// renderer of their own (imgshade, the embedding API, the image debugger): OpenImageIO keys its
// per-thread state by the cache's address, so caches made and destroyed in turn while worker
// threads live on can meet a dead cache's state. Its warnings go to the calling thread's sink.
Textures& shared_textures();
// Sets where shared_textures()' warnings go on the calling thread (null: nowhere); returns the
// previous sink.
DiagnosticSink* set_thread_texture_sink(DiagnosticSink* sink);

}  // namespace slander
