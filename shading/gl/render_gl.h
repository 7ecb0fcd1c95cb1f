#pragma once
// Headless rendering of the GL path (EGL surfaceless context + framebuffer objects), for
// `linework render --backend gl`, `linework compare` and the tests. Images come back in the
// project's conventions (shading/image.h): linear premultiplied RGBA, row 0 at the top (GL's
// window rows run bottom-up, so read-back flips them), pixel for pixel the exact path's camera.
#include <memory>

#include "geometry/camera.h"
#include "geometry/mesh.h"
#include "geometry/topology.h"
#include "shading/gl/gl_renderer.h"
#include "shading/gl/line_mask.h"
#include "shading/image.h"

namespace lw {

enum class EdgeDepthTest {
  standard,  // the report's: every quad fragment is depth tested (section 2.3's clipping flaw)
  at_edge,   // a quad is kept where its edge itself is visible: the report's suggested fix,
             // used to tell depth-clipping losses from other misses
};

// The mesh uploaded once to the shared headless context, for several renders of it. All
// methods throw GlError when there is no usable EGL/GL 4.5 context.
class OffscreenGl {
 public:
  OffscreenGl(const Mesh& mesh, const Topology& topology, const ShadeOptions& shade = {});

  // render_gl_image on the shared headless context.
  Image render(const Camera& camera, const GlOptions& options) const;
  // The outline pixels alone, one sample per pixel at its centre: the line mask compared
  // with the exact lines. options.shade is ignored.
  LineMask render_lines(const Camera& camera, const GlOptions& options,
                        EdgeDepthTest depth = EdgeDepthTest::standard) const;

  const GlRenderer& renderer() const { return renderer_; }

 private:
  GlRenderer renderer_;
};

// Shading with outlines, the report's single pass, drawn with whatever GL context is current
// (the shared headless one, or the preview window's), always into framebuffer objects.
// options.shade.samples becomes the MSAA sample count (capped at GL_MAX_SAMPLES, see
// msaa_samples in framebuffer.h) with per-sample shading, as the CPU shader takes that many
// samples per pixel. The screen-space pixel pass (style pixel, block_px > 0 or a palette) runs
// pixelate_image on the read-back shading, as the CPU path; the outlines then go over the
// blocks on the block grid, one block wide, in the palette (the quads drawn one block wide, a
// block inked where they cover the pixel its colour came from), or, without blocks, blended with their
// anti-aliased coverage.
Image render_gl_image(const GlRenderer& renderer, const Camera& camera, const GlOptions& options);

Image render_gl(const Mesh& mesh, const Topology& topology, const Camera& camera, const GlOptions& options);
LineMask render_gl_lines(const Mesh& mesh, const Topology& topology, const Camera& camera,
                         const GlOptions& options, EdgeDepthTest depth = EdgeDepthTest::standard);

// Reads the colour attachment 0 of `framebuffer` (0 = the default one) as an Image, flipped to
// row 0 at the top. For the preview's --screenshot too.
Image read_framebuffer(std::uint32_t framebuffer, int width, int height);

}  // namespace lw
