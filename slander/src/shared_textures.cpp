// slander::shared_textures (shared_textures.h): the process's one texture system and the
// per-thread sink its warnings go to.
#include "slander/shared_textures.h"

namespace slander {

namespace {

thread_local DiagnosticSink* t_texture_sink = nullptr;

class ThreadSink : public DiagnosticSink {
 public:
  void report(const Diagnostic& d) override {
    if (t_texture_sink) t_texture_sink->report(d);
  }
};

}  // namespace

Textures& shared_textures() {
  static ThreadSink* sink = new ThreadSink;
  static Textures* textures = new Textures(sink);
  return *textures;
}

DiagnosticSink* set_thread_texture_sink(DiagnosticSink* sink) {
  DiagnosticSink* previous = t_texture_sink;
  t_texture_sink = sink;
  return previous;
}

}  // namespace slander
