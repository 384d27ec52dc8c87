#include "widgets/texture.h"

#include <utility>

#include "widgets/gl_api.h"

namespace mt::widgets {

Texture::~Texture() {
  if (tex_ && mtgl_glDeleteTextures) glDeleteTextures(1, &tex_);
}

Texture::Texture(Texture&& o) noexcept { *this = std::move(o); }

Texture& Texture::operator=(Texture&& o) noexcept {
  std::swap(tex_, o.tex_);
  std::swap(width_, o.width_);
  std::swap(height_, o.height_);
  std::swap(channels_, o.channels_);
  return *this;
}

void Texture::Upload(const uint8_t* pixels, int width, int height, int channels, int stride) {
  // Core profile has no GL_LUMINANCE or GL_BGR for internal formats: grey goes
  // to GL_RED with a swizzle, BGR is given as the upload format.
  const GLenum format = channels == 1 ? GL_RED : channels == 3 ? GL_BGR : GL_BGRA;
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, stride / channels);
  if (!tex_) glGenTextures(1, &tex_);
  glBindTexture(GL_TEXTURE_2D, tex_);
  if (width != width_ || height != height_ || channels != channels_) {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    // nearest when magnified: zoomed-in pixels stay pixels, for clicking
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    if (channels == 1) {
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_G, GL_RED);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_B, GL_RED);
    }
    glTexImage2D(GL_TEXTURE_2D, 0, channels == 1 ? GL_R8 : GL_RGBA8, width, height, 0, format, GL_UNSIGNED_BYTE, pixels);
    width_ = width;
    height_ = height;
    channels_ = channels;
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, format, GL_UNSIGNED_BYTE, pixels);
  }
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
}

}  // namespace mt::widgets
