#include "shading/gl/framebuffer.h"

#include <algorithm>
#include <string>
#include <utility>

#include <epoxy/gl.h>

#include "shading/gl/gl_context.h"

namespace lw {

GlFramebuffer::GlFramebuffer(int width, int height, int samples, std::uint32_t color_format)
    : width_(width), height_(height), samples_(std::max(samples, 1)) {
  glCreateFramebuffers(1, &fbo_);
  if (samples_ > 1) {
    glCreateRenderbuffers(1, &color_rb_);
    glNamedRenderbufferStorageMultisample(color_rb_, samples_, color_format, width, height);
    glCreateRenderbuffers(1, &depth_rb_);
    glNamedRenderbufferStorageMultisample(depth_rb_, samples_, GL_DEPTH_COMPONENT32F, width, height);
    glNamedFramebufferRenderbuffer(fbo_, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
    glNamedFramebufferRenderbuffer(fbo_, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
  } else {
    glCreateTextures(GL_TEXTURE_2D, 1, &color_tex_);
    glTextureStorage2D(color_tex_, 1, color_format, width, height);
    glTextureParameteri(color_tex_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(color_tex_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glCreateTextures(GL_TEXTURE_2D, 1, &depth_tex_);
    glTextureStorage2D(depth_tex_, 1, GL_DEPTH_COMPONENT32F, width, height);
    glTextureParameteri(depth_tex_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(depth_tex_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glNamedFramebufferTexture(fbo_, GL_COLOR_ATTACHMENT0, color_tex_, 0);
    glNamedFramebufferTexture(fbo_, GL_DEPTH_ATTACHMENT, depth_tex_, 0);
  }
  const GLenum status = glCheckNamedFramebufferStatus(fbo_, GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    release();
    throw GlError("GL: the offscreen framebuffer (" + std::to_string(width) + "x" + std::to_string(height) + ", " +
                  std::to_string(samples) + " samples) is incomplete");
  }
}

GlFramebuffer::~GlFramebuffer() { release(); }

GlFramebuffer::GlFramebuffer(GlFramebuffer&& other) noexcept
    : width_(other.width_), height_(other.height_), samples_(other.samples_),
      fbo_(std::exchange(other.fbo_, 0)), color_rb_(std::exchange(other.color_rb_, 0)),
      depth_rb_(std::exchange(other.depth_rb_, 0)), color_tex_(std::exchange(other.color_tex_, 0)),
      depth_tex_(std::exchange(other.depth_tex_, 0)) {}

GlFramebuffer& GlFramebuffer::operator=(GlFramebuffer&& other) noexcept {
  if (this != &other) {
    release();
    width_ = other.width_;
    height_ = other.height_;
    samples_ = other.samples_;
    fbo_ = std::exchange(other.fbo_, 0);
    color_rb_ = std::exchange(other.color_rb_, 0);
    depth_rb_ = std::exchange(other.depth_rb_, 0);
    color_tex_ = std::exchange(other.color_tex_, 0);
    depth_tex_ = std::exchange(other.depth_tex_, 0);
  }
  return *this;
}

void GlFramebuffer::release() noexcept {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_rb_) glDeleteRenderbuffers(1, &color_rb_);
  if (depth_rb_) glDeleteRenderbuffers(1, &depth_rb_);
  if (color_tex_) glDeleteTextures(1, &color_tex_);
  if (depth_tex_) glDeleteTextures(1, &depth_tex_);
  fbo_ = color_rb_ = depth_rb_ = color_tex_ = depth_tex_ = 0;
}

void GlFramebuffer::detach_depth() const { glNamedFramebufferTexture(fbo_, GL_DEPTH_ATTACHMENT, 0, 0); }

void GlFramebuffer::bind_and_clear(const glm::vec4& color) const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glClearColor(color.r, color.g, color.b, color.a);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

int max_msaa_samples() {
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  return std::max(1, int(max_samples));
}

int msaa_samples(int wanted) { return std::clamp(wanted, 1, max_msaa_samples()); }

void draw_into(const GlFramebuffer& target, const GlRenderer& renderer, const Camera& camera,
               const GlOptions& options, GlOutput output, const glm::vec4& clear) {
  target.bind_and_clear(clear);
  if (target.samples() > 1) {
    glEnable(GL_MULTISAMPLE);
    if (options.sample_shading == SampleShading::every_sample) {
      glEnable(GL_SAMPLE_SHADING);
      glMinSampleShading(1.0f);
    }
  } else {
    // A one-sample target takes one sample at each pixel's centre, whatever state a window
    // context was left in.
    glDisable(GL_MULTISAMPLE);
  }
  renderer.draw(camera, options, output);
  glDisable(GL_SAMPLE_SHADING);
}

void resolve_into(const GlFramebuffer& from, const GlFramebuffer& to) {
  glBlitNamedFramebuffer(from.id(), to.id(), 0, 0, from.width(), from.height(), 0, 0, to.width(), to.height(),
                         GL_COLOR_BUFFER_BIT, GL_NEAREST);
  check_gl("GL: resolving the multisampled image");
}

}  // namespace lw
