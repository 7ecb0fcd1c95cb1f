#include "shading/gl/render_gl.h"

#include <algorithm>
#include <string>

#include <epoxy/gl.h>

#include "geometry/error.h"
#include "shading/gl/gl_context.h"

namespace lw {

namespace {

const HeadlessGlContext& context() { return shared_headless_context(); }

// A framebuffer with a colour and a depth attachment: multisampled renderbuffers, or (one
// sample) textures, so the depth can be sampled by the edge-depth pass.
class Framebuffer {
 public:
  Framebuffer(int width, int height, int samples, GLenum color_format) : samples_(samples) {
    glCreateFramebuffers(1, &fbo_);
    if (samples > 1) {
      glCreateRenderbuffers(1, &color_rb_);
      glNamedRenderbufferStorageMultisample(color_rb_, samples, color_format, width, height);
      glCreateRenderbuffers(1, &depth_rb_);
      glNamedRenderbufferStorageMultisample(depth_rb_, samples, GL_DEPTH_COMPONENT32F, width, height);
      glNamedFramebufferRenderbuffer(fbo_, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
      glNamedFramebufferRenderbuffer(fbo_, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
    } else {
      glCreateTextures(GL_TEXTURE_2D, 1, &color_tex_);
      glTextureStorage2D(color_tex_, 1, color_format, width, height);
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
      throw GlError("GL: the offscreen framebuffer (" + std::to_string(width) + "x" + std::to_string(height) +
                    ", " + std::to_string(samples) + " samples) is incomplete");
    }
  }
  ~Framebuffer() { release(); }
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  GLuint id() const { return fbo_; }
  GLuint depth_texture() const { return depth_tex_; }
  void detach_depth() const { glNamedFramebufferTexture(fbo_, GL_DEPTH_ATTACHMENT, 0, 0); }
  void bind_and_clear(const glm::vec4& color) const {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glClearColor(color.r, color.g, color.b, color.a);
    glClearDepth(1.0);
    glDepthMask(GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }

 private:
  void release() {
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
    if (color_rb_) glDeleteRenderbuffers(1, &color_rb_);
    if (depth_rb_) glDeleteRenderbuffers(1, &depth_rb_);
    if (color_tex_) glDeleteTextures(1, &color_tex_);
    if (depth_tex_) glDeleteTextures(1, &depth_tex_);
    fbo_ = color_rb_ = depth_rb_ = color_tex_ = depth_tex_ = 0;
  }
  int samples_ = 1;
  GLuint fbo_ = 0, color_rb_ = 0, depth_rb_ = 0, color_tex_ = 0, depth_tex_ = 0;
};

int msaa_samples(int wanted) {
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  return std::clamp(wanted, 1, std::max(1, int(max_samples)));
}

void validate(const Camera& camera) {
  if (camera.width <= 0 || camera.height <= 0)
    throw InputError("image size must be positive (got " + std::to_string(camera.width) + "x" +
                     std::to_string(camera.height) + ")");
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (camera.width > max_size || camera.height > max_size)
    throw InputError("--backend gl: image " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                     " exceeds the GL limit of " + std::to_string(max_size) + " pixels per side");
}

// Draws one output into a framebuffer of `samples` and returns its resolved colour.
Image draw_resolved(const GlRenderer& renderer, const Camera& camera, const GlOptions& options, GlOutput output,
                    int samples, const glm::vec4& clear) {
  const int w = camera.width, h = camera.height;
  Framebuffer target(w, h, samples, GL_RGBA32F);
  target.bind_and_clear(clear);
  if (samples > 1) {
    // Shade every sample, as the CPU shader does, so toon bands and hatching anti-alias alike.
    glEnable(GL_MULTISAMPLE);
    glEnable(GL_SAMPLE_SHADING);
    glMinSampleShading(1.0f);
  }
  renderer.draw(camera, options, output);
  glDisable(GL_SAMPLE_SHADING);
  if (samples <= 1) return read_framebuffer(target.id(), w, h);
  Framebuffer resolved(w, h, 1, GL_RGBA32F);
  glBlitNamedFramebuffer(target.id(), resolved.id(), 0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  return read_framebuffer(resolved.id(), w, h);
}

}  // namespace

Image read_framebuffer(std::uint32_t framebuffer, int width, int height) {
  std::vector<glm::vec4> rows(std::size_t(width) * std::size_t(height));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  if (framebuffer != 0) glNamedFramebufferReadBuffer(framebuffer, GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rows.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  check_gl("GL: reading the image back");
  Image image(width, height);
  for (int y = 0; y < height; ++y)  // GL's row 0 is the bottom one
    std::copy_n(rows.begin() + std::ptrdiff_t(height - 1 - y) * width, width, &image.at(0, y));
  return image;
}

OffscreenGl::OffscreenGl(const Mesh& mesh, const Topology& topology, const ShadeOptions& shade)
    : renderer_((context(), GlRenderer(mesh, topology, shade))) {}

Image OffscreenGl::render(const Camera& camera, const GlOptions& options) const {
  context();
  validate(camera);
  const ShadeOptions& o = options.shade;
  if (o.samples < 1) throw InputError("--samples must be at least 1 (got " + std::to_string(o.samples) + ")");
  const glm::vec4 clear = o.transparent ? glm::vec4(0.0f) : glm::vec4(o.background, 1.0f);
  const int samples = msaa_samples(o.samples);
  const int block = effective_pixel_block(o);
  if (block <= 1 && o.pixelate.palette_colors <= 0 && o.pixelate.palette.empty())
    return draw_resolved(renderer_, camera, options, GlOutput::shaded, samples, clear);

  // Pixelate the shading alone, then blend the outlines (their anti-aliased coverage) over it.
  GlOptions shading_only = options;
  shading_only.outlines = false;
  Image image = draw_resolved(renderer_, camera, shading_only, GlOutput::shaded, samples, clear);
  pixelate_image(image, std::max(block, 1), o.pixelate,
                 o.transparent ? std::nullopt : std::optional<glm::vec4>(clear));
  if (!options.outlines) return image;
  const Image coverage = draw_resolved(renderer_, camera, options, GlOutput::line_mask, samples, glm::vec4(0.0f));
  const glm::vec4 line(options.line_color, 1.0f);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const float c = coverage.pixels[i].r;
    image.pixels[i] = image.pixels[i] * (1.0f - c) + line * c;
  }
  return image;
}

LineMask OffscreenGl::render_lines(const Camera& camera, const GlOptions& options, EdgeDepthTest depth) const {
  context();
  validate(camera);
  const int w = camera.width, h = camera.height;
  Framebuffer target(w, h, 1, GL_R8);
  target.bind_and_clear(glm::vec4(0.0f));
  if (depth == EdgeDepthTest::standard) {
    renderer_.draw(camera, options, GlOutput::line_mask);
  } else {
    // Pass 1: the triangles' depth. Pass 2: the quads, kept where their edge is visible in it.
    GlOptions triangles_only = options;
    triangles_only.outlines = false;
    renderer_.draw(camera, triangles_only, GlOutput::line_mask);
    target.detach_depth();
    renderer_.draw(camera, options, GlOutput::edge_depth, target.depth_texture());
  }
  const Image image = read_framebuffer(target.id(), w, h);
  LineMask mask(w, h);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) mask.on[i] = image.pixels[i].r > 0.5f ? 1 : 0;
  return mask;
}

Image render_gl(const Mesh& mesh, const Topology& topology, const Camera& camera, const GlOptions& options) {
  return OffscreenGl(mesh, topology, options.shade).render(camera, options);
}

LineMask render_gl_lines(const Mesh& mesh, const Topology& topology, const Camera& camera,
                         const GlOptions& options, EdgeDepthTest depth) {
  return OffscreenGl(mesh, topology, options.shade).render_lines(camera, options, depth);
}

}  // namespace lw
