// The session engines' render thread (render_worker.h).
#include "render_worker.h"

namespace buffy::viewer {

void RenderWorker::start(int width, int height, int buckets_total, std::function<void()> render) {
  wait();
  {
    std::lock_guard lock(mutex_);
    const std::uint64_t version = frame_.version + 1;
    frame_ = RenderFrame{};
    frame_.width = width;
    frame_.height = height;
    frame_.rgba.assign(std::size_t(width) * height * 4, 0.0f);
    frame_.ids.assign(std::size_t(width) * height, 0);
    frame_.version = version;
    frame_.buckets_total = buckets_total;
  }
  running_ = true;
  worker_ = std::thread([this, render = std::move(render)] {
    render();
    std::lock_guard lock(mutex_);
    frame_.done = true;
    ++frame_.version;
    running_ = false;
  });
}

void RenderWorker::wait() {
  if (worker_.joinable()) worker_.join();
}

void RenderWorker::reset() {
  std::lock_guard lock(mutex_);
  frame_ = RenderFrame{};
}

void RenderWorker::snapshot(RenderFrame& frame) {
  std::lock_guard lock(mutex_);
  if (frame.version == frame_.version && frame.done == frame_.done && frame.width == frame_.width &&
      !frame.rgba.empty())
    return;
  frame = frame_;
}

}  // namespace buffy::viewer
