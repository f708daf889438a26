// An OpenGL texture holding one RGBA8 image (the render, an inspector's grid), re-uploaded when
// its pixels change. Nearest filtering so grid points stay crisp when zoomed.
#pragma once

#include <cstdint>

#include "viewer/inspector_image.h"

namespace buffy::viewer::gui {

class Texture {
 public:
  Texture() = default;
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;
  Texture(Texture&& other) noexcept;
  Texture& operator=(Texture&& other) noexcept;
  ~Texture();

  void upload(const RgbaImage& image);
  void* imgui_id() const;  // ImTextureID
  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return id_ == 0 || width_ == 0; }

 private:
  unsigned id_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace buffy::viewer::gui
