#pragma once
// A GL texture holding one 8-bit image (BGR, BGRA or grey), re-uploaded in
// place when the size stays the same.

#include <cstdint>

#include <imgui.h>

namespace mt::widgets {

class Texture {
 public:
  Texture() = default;
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;
  Texture(Texture&& o) noexcept;
  Texture& operator=(Texture&& o) noexcept;

  // channels: 1 (grey), 3 (BGR) or 4 (BGRA); stride in bytes.
  void Upload(const uint8_t* pixels, int width, int height, int channels, int stride);
  ImTextureID id() const { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(tex_)); }
  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return tex_ == 0; }

 private:
  unsigned tex_ = 0;
  int width_ = 0, height_ = 0, channels_ = 0;
};

}  // namespace mt::widgets
