// The render thread of a SessionEngine and the RenderFrame it fills. start() blanks the frame
// (a w x h black one whose version moves on) and runs the engine's render on a worker thread;
// the render lands its buckets or tiles through update(); when it returns the frame is done.
// snapshot() copies the frame for the GUI (skipped when the caller's copy is current).
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <thread>

#include "viewer/debug_session.h"

namespace buffy::viewer {

class RenderWorker {
 public:
  ~RenderWorker() { wait(); }

  bool running() const { return running_; }
  // Waits for a render in flight first; `buckets_total` may be set later by the render.
  void start(int width, int height, int buckets_total, std::function<void()> render);
  void wait();
  // Forgets the frame (a new document).
  void reset();
  void snapshot(RenderFrame& frame);
  // Runs f(frame) under the frame's lock (a finished bucket or tile, progress).
  template <class F>
  void update(F&& f) {
    std::lock_guard lock(mutex_);
    f(frame_);
  }

 private:
  std::thread worker_;
  std::atomic<bool> running_{false};
  std::mutex mutex_;
  RenderFrame frame_;
};

}  // namespace buffy::viewer
