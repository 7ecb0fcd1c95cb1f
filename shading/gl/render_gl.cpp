#include "shading/gl/render_gl.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "geometry/error.h"
#include "shading/gl/framebuffer.h"
#include "shading/gl/gl_context.h"

namespace lw {

namespace {

const HeadlessGlContext& context() { return shared_headless_context(); }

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
  const GlFramebuffer target(w, h, samples, GL_RGBA32F);
  draw_into(target, renderer, camera, options, output, clear);
  if (samples <= 1) return read_framebuffer(target.id(), w, h);
  const GlFramebuffer resolved(w, h, 1, GL_RGBA32F);
  resolve_into(target, resolved);
  return read_framebuffer(resolved.id(), w, h);
}

// Pixel art's outline as the CPU path draws it (shading/composite.h composite_strokes_on_grid):
// one block wide, whole blocks, no anti-aliasing, in the palette. The quads are drawn one block
// wide at one sample per pixel, and a block is ink where they cover the pixel the pixel pass
// took its colour from (top_left: its top-left pixel; average: its centre). The quads reach a
// block outward from the silhouette, so the block just outside the surface's samples is always
// ink: no paper notch between outline and blocks (sampling the centre in top_left mode left
// one wherever a silhouette block's top-left pixel was paper).
void draw_lines_on_grid(Image& image, const GlRenderer& renderer, const Camera& camera, const GlOptions& options,
                        int block, const std::vector<glm::vec3>& palette) {
  const int w = camera.width, h = camera.height;
  GlOptions grid = options;
  grid.edge_width_px = double(block);
  const Image mask = draw_resolved(renderer, camera, grid, GlOutput::line_mask, 1, glm::vec4(0.0f));
  const glm::vec4 ink(nearest_palette_color(palette, options.line_color), 1.0f);
  const bool centre = options.shade.pixelate.mode == PixelateMode::average;
  for (int y0 = 0; y0 < h; y0 += block)
    for (int x0 = 0; x0 < w; x0 += block) {
      const int x1 = std::min(x0 + block, w), y1 = std::min(y0 + block, h);
      const int sx = centre ? (x0 + x1 - 1) / 2 : x0, sy = centre ? (y0 + y1 - 1) / 2 : y0;
      if (mask.at(sx, sy).r < 0.5f) continue;
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) image.at(x, y) = ink;
    }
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

Image render_gl_image(const GlRenderer& renderer, const Camera& camera, const GlOptions& options) {
  validate(camera);
  const ShadeOptions& o = options.shade;
  if (o.samples < 1) throw InputError("--samples must be at least 1 (got " + std::to_string(o.samples) + ")");
  const glm::vec4 clear = o.transparent ? glm::vec4(0.0f) : glm::vec4(o.background, 1.0f);
  const int samples = msaa_samples(o.samples);
  if (!has_pixel_pass(o)) return draw_resolved(renderer, camera, options, GlOutput::shaded, samples, clear);

  // Pixelate the shading alone, then draw the outlines over it: on the block grid when there
  // are blocks (as the CPU pipeline composites lines after pixelation).
  const int block = std::max(effective_pixel_block(o), 1);
  GlOptions shading_only = options;
  shading_only.outlines = false;
  // Drawn on transparent black, so a block's coverage is its alpha and pixelate_image makes
  // it paper or surface, never a blend with paper (as the CPU path: no light halo blocks).
  Image image = draw_resolved(renderer, camera, shading_only, GlOutput::shaded, samples, glm::vec4(0.0f));
  PixelateParams params = o.pixelate;
  // A counted palette keeps the ink, as the CPU path keeps its strokes' colours.
  if (options.outlines && block > 1 && params.palette.empty() && params.keep_colors.empty())
    params.keep_colors = {options.line_color};
  const std::vector<glm::vec3> palette =
      pixelate_image(image, block, params, o.transparent ? std::nullopt : std::optional<glm::vec4>(clear));
  if (!options.outlines) return image;
  if (block > 1) {
    draw_lines_on_grid(image, renderer, camera, options, block, palette);
    return image;
  }
  // A palette without blocks: the outlines' anti-aliased coverage blended over it.
  const Image coverage = draw_resolved(renderer, camera, options, GlOutput::line_mask, samples, glm::vec4(0.0f));
  const glm::vec4 line(options.line_color, 1.0f);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const float c = coverage.pixels[i].r;
    image.pixels[i] = image.pixels[i] * (1.0f - c) + line * c;
  }
  return image;
}

OffscreenGl::OffscreenGl(const Mesh& mesh, const Topology& topology, const ShadeOptions& shade)
    : renderer_((context(), GlRenderer(mesh, topology, shade))) {}

Image OffscreenGl::render(const Camera& camera, const GlOptions& options) const {
  context();
  return render_gl_image(renderer_, camera, options);
}

LineMask OffscreenGl::render_lines(const Camera& camera, const GlOptions& options, EdgeDepthTest depth) const {
  context();
  validate(camera);
  const int w = camera.width, h = camera.height;
  const GlFramebuffer target(w, h, 1, GL_R8);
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
