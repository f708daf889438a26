#include "synthetic_engine.h"

#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

using namespace buffy::viewer;

namespace {

constexpr int kW = 320, kH = 240, kN = 12;
constexpr const char* kSource =
    "surface synthetic(float Kd = 1)\n"
    "{\n"
    "  float x = s;\n"
    "  if (s > 0.5)\n"
    "    x = x * 2;\n"
    "  Ci = color(x, t, 0.5);\n"
    "}\n";

struct Disc {
  float cx, cy, r;
};
constexpr Disc kDiscs[2] = {{95, 120, 70}, {230, 120, 60}};

class SyntheticEngine : public SessionEngine {
 public:
  ~SyntheticEngine() override { wait_render(); }
  bool open(const std::string& path, std::string& error) override {
    path_ = path;
    return true;
  }
  void start_render() override {
    wait_render();
    {
      std::lock_guard lock(mutex_);
      frame_ = RenderFrame{};
      frame_.width = kW;
      frame_.height = kH;
      frame_.rgba.assign(std::size_t(kW) * kH * 4, 0.0f);
      frame_.ids.assign(std::size_t(kW) * kH, 0);
      frame_.buckets_total = 4;
    }
    worker_ = std::thread([this] {
      for (int b = 0; b < 4; ++b) {
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        std::lock_guard lock(mutex_);
        for (int y = b * kH / 4; y < (b + 1) * kH / 4; ++y)
          for (int x = 0; x < kW; ++x)
            for (int d = 0; d < 2; ++d) {
              const float dx = x + 0.5f - kDiscs[d].cx, dy = y + 0.5f - kDiscs[d].cy;
              if (dx * dx + dy * dy > kDiscs[d].r * kDiscs[d].r) continue;
              float* px = &frame_.rgba[(std::size_t(y) * kW + x) * 4];
              const float shade = 0.4f + 0.5f * (1.0f - std::sqrt(dx * dx + dy * dy) / kDiscs[d].r);
              px[0] = d == 0 ? shade : 0.3f * shade;
              px[1] = 0.6f * shade;
              px[2] = d == 0 ? 0.3f * shade : shade;
              px[3] = 1.0f;
              frame_.ids[std::size_t(y) * kW + x] = std::uint32_t(d + 1);
            }
        frame_.buckets_done = b + 1;
        frame_.done = b == 3;
        ++frame_.version;
      }
    });
  }
  void snapshot(RenderFrame& frame) override {
    std::lock_guard lock(mutex_);
    frame = frame_;
  }
  void wait_render() override {
    if (worker_.joinable()) worker_.join();
  }
  std::optional<ObjectInfo> object(std::uint32_t id) override {
    if (id < 1 || id > 2) return std::nullopt;
    return ObjectInfo{id, id == 1 ? "left" : "right", {{"surface", "synthetic", "synthetic.sl", {"synthetic.sl"}}}};
  }
  bool begin_debug(std::uint32_t id, const std::string& source, std::vector<CompileError>& errors,
                   std::string& error) override {
    if (source.find("error") != std::string::npos) {
      errors.push_back({3, 3, "synthetic.sl:3:3: error: the word 'error' is not allowed"});
      return false;
    }
    object_ = id;
    line_ = 3;
    return true;
  }
  std::string shader_name() override { return "synthetic"; }
  std::string source_path() override { return "synthetic.sl"; }
  std::string source_text() override { return kSource; }
  int grid_count() override { return 1; }
  StopReason step(Step kind, int target, const std::vector<Breakpoint>& bps, std::string& error) override {
    auto advance = [&] {
      ++line_;
      return line_ >= 7;
    };
    if (kind == Step::RunToLine) {
      while (line_ != target)
        if (advance()) return StopReason::Finished;
      return StopReason::Step;
    }
    if (kind == Step::Continue) {
      while (!advance())
        for (const Breakpoint& b : bps)
          if (b.line == line_) return StopReason::Breakpoint;
      return StopReason::Finished;
    }
    return advance() ? StopReason::Finished : StopReason::Step;
  }
  SourceLocation location() override { return {"synthetic.sl", line_}; }
  std::vector<std::string> call_stack() override { return {"synthetic"}; }
  std::vector<VariableInfo> variables() override {
    return {{"x", "float", true, "local", "x"}, {"s", "float", true, "global", "s"}, {"Ci", "color", true, "global", "Ci"}};
  }
  bool read(const std::string& name, std::vector<GridValues>& grids, std::string& error) override {
    if (name != "x" && name != "s" && name != "Ci" && name != "P") {
      error = "unknown variable '" + name + "'";
      return false;
    }
    GridValues g;
    g.nu = g.nv = kN;
    g.channels = name == "Ci" || name == "P" ? 3 : 1;
    const Disc& d = kDiscs[object_ - 1];
    for (int v = 0; v < kN; ++v)
      for (int u = 0; u < kN; ++u) {
        const float s = u / float(kN - 1), t = v / float(kN - 1);
        const float x = line_ > 5 && s > 0.5f ? s * 2 : s;  // line 5 doubles x where s > 0.5
        if (g.channels == 1) g.data.push_back(name == "s" ? s : x);
        else if (name == "Ci") g.data.insert(g.data.end(), {x, t, 0.5f});
        else g.data.insert(g.data.end(), {s, t, 1.0f});
        g.active.push_back(line_ == 5 && s <= 0.5f ? 0 : 1);
        // The disc's inscribed square, in raster space.
        const float half = d.r * 0.7f;
        g.raster.push_back(d.cx - half + 2 * half * s);
        g.raster.push_back(d.cy - half + 2 * half * t);
      }
    grids.push_back(std::move(g));
    return true;
  }
  std::string path_;
  std::mutex mutex_;
  RenderFrame frame_;
  std::thread worker_;
  std::uint32_t object_ = 1;
  int line_ = 3;
};

}  // namespace

std::unique_ptr<SessionEngine> make_synthetic_engine() { return std::make_unique<SyntheticEngine>(); }
