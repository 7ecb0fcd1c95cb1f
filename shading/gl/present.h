#pragma once
// Puts a linear image on a window: a full-screen pass that copies a texture pixel for pixel into
// the bound framebuffer, sRGB-encoded by the shader. The preview draws the scene offscreen
// (framebuffer.h), so that multisampling and the pixel pass do not depend on what the window
// offers; this is its last step. Encoding in the shader (not with GL_FRAMEBUFFER_SRGB) gives
// the same bytes whether or not the window's framebuffer is sRGB-capable (Xvfb's is not).
#include <cstdint>

#include "shading/image.h"

namespace lw {

class GlPresenter {
 public:
  GlPresenter();  // throws GlError when the program does not build; needs a current context
  ~GlPresenter();
  GlPresenter(const GlPresenter&) = delete;
  GlPresenter& operator=(const GlPresenter&) = delete;

  // Draws `texture` (linear RGBA, width x height, GL's rows: row 0 at the bottom) over the
  // viewport (0, 0, width, height) of the bound draw framebuffer, opaque, sRGB-encoded.
  void show(std::uint32_t texture, int width, int height) const;
  // The same for an Image (row 0 at the top, shading/image.h), uploaded to a texture kept
  // for the next frames of that size.
  void show(const Image& image);

 private:
  std::uint32_t program_ = 0, vao_ = 0, texture_ = 0;
  int texture_width_ = 0, texture_height_ = 0;
};

}  // namespace lw
