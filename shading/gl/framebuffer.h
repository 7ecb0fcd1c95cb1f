#pragma once
// Offscreen framebuffers of the GL path, shared by the headless renderer (render_gl.h) and the
// preview window (apps/gl/preview.cpp): the scene is always drawn into one of these, never
// straight into a window's default framebuffer, because a window's multisampling depends on
// the visuals the display offers (Xvfb offers none, so GLFW_SAMPLES silently gave one sample)
// while a framebuffer object's does not. Needs a current GL 4.5 core context, as GlRenderer.
#include <cstdint>

#include <glm/glm.hpp>

#include "shading/gl/gl_renderer.h"

namespace lw {

// A framebuffer with a colour and a depth attachment: multisampled renderbuffers, or (one
// sample) textures, so the colour can be sampled by a later pass and the depth by the
// edge-depth pass. Move-only; throws GlError when the driver calls it incomplete.
class GlFramebuffer {
 public:
  GlFramebuffer(int width, int height, int samples, std::uint32_t color_format);  // format: GL_RGBA32F, GL_R8, ...
  ~GlFramebuffer();
  GlFramebuffer(GlFramebuffer&& other) noexcept;
  GlFramebuffer& operator=(GlFramebuffer&& other) noexcept;
  GlFramebuffer(const GlFramebuffer&) = delete;
  GlFramebuffer& operator=(const GlFramebuffer&) = delete;

  std::uint32_t id() const { return fbo_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }
  std::uint32_t color_texture() const { return color_tex_; }  // 0 when multisampled
  std::uint32_t depth_texture() const { return depth_tex_; }  // 0 when multisampled
  void detach_depth() const;
  // Binds it as the draw and read framebuffer and clears colour to `color`, depth to 1.
  void bind_and_clear(const glm::vec4& color) const;

 private:
  void release() noexcept;
  int width_ = 0, height_ = 0, samples_ = 1;
  std::uint32_t fbo_ = 0, color_rb_ = 0, depth_rb_ = 0, color_tex_ = 0, depth_tex_ = 0;
};

// GL_MAX_SAMPLES of the current context (llvmpipe: 8).
int max_msaa_samples();
// The sample count for `wanted` samples (--samples) on the current context: clamped to
// [1, GL_MAX_SAMPLES]. The caller compares with `wanted` to tell the user it was capped.
int msaa_samples(int wanted);

// Clears `target` to `clear` and draws one output of `renderer` into it, a multisampled target
// shaded as options.sample_shading says.
void draw_into(const GlFramebuffer& target, const GlRenderer& renderer, const Camera& camera,
               const GlOptions& options, GlOutput output, const glm::vec4& clear);
// Resolves (averages the samples of) `from`'s colour into `to`, the same size: glBlitFramebuffer.
void resolve_into(const GlFramebuffer& from, const GlFramebuffer& to);

}  // namespace lw
