#pragma once
// The GL path's drawing: a mesh uploaded once (corner vertices and GL_TRIANGLES_ADJACENCY
// indices from shading/gl/adjacency.h) and the outline program (shading/gl/shaders.h), drawn
// for a Camera into whatever framebuffer is bound. The same object serves the headless
// renderer (render_gl.h) and the preview window (apps/preview.cpp).
#include <cstdint>
#include <memory>

#include <glm/glm.hpp>

#include "geometry/camera.h"
#include "geometry/mesh.h"
#include "geometry/topology.h"
#include "shading/shade.h"

namespace lw {

// How a multisampled target is shaded.
enum class SampleShading {
  every_sample,  // the fragment shader runs per sample, as the CPU shader takes --samples
                 // samples per pixel: toon bands and hatching anti-alias, not only edges
  per_pixel,     // once per pixel, its colour written to the covered samples: edges still
                 // anti-alias, at about the cost of one sample (the interactive preview)
};

// Options of the GL path. Shading comes from ShadeOptions, with the CPU styles' parameters
// and defaults; the outline options are the report's uniforms.
struct GlOptions {
  ShadeOptions shade;
  bool outlines = true;          // the geometry shader's silhouette quads
  bool border_quads = true;      // quads on border edges too (adjacency.h: degenerate neighbour)
  double pct_extend = 0.1;       // PctExtend: fraction of each edge added at both ends
  double edge_width_px = 2.0;    // EdgeWidth, in output pixels
  glm::vec3 line_color{0.0f};    // linear RGB
  // Line masks with EdgeDepthTest::at_edge: how far (camera-space, world units) an edge may
  // lie behind the surface seen around it and still count as visible; 0 = 1% of the mesh's
  // bounding radius.
  double edge_depth_bias = 0.0;
  SampleShading sample_shading = SampleShading::every_sample;
};

// What a draw writes to colour attachment 0.
enum class GlOutput {
  shaded,      // the shaded image with black (line_color) outlines, the report's single pass
  line_mask,   // red = 1 on outline quads, 0 on triangles and background; same depth test
  edge_depth,  // outline quads only, no depth test, each kept when its edge is visible in the
               // depth texture passed to draw (the fix the report's section 2.3 suggests)
};

// Throws GlError when the current context cannot compile the shaders. Needs a current GL 4.5
// core context for its whole life (create, draw and destroy with the same context current).
class GlRenderer {
 public:
  // Uploads the mesh. shade.crease_degrees splits computed normals; textures of the materials
  // are read here (InputError naming a file that cannot be read).
  GlRenderer(const Mesh& mesh, const Topology& topology, const ShadeOptions& shade = {});
  ~GlRenderer();
  GlRenderer(GlRenderer&&) noexcept;
  GlRenderer& operator=(GlRenderer&&) noexcept;
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // Draws into the bound framebuffer over a viewport of camera.width x camera.height (set
  // here). Does not clear. Depth testing is on except for GlOutput::edge_depth, which reads
  // edge_depth_texture: a GL_TEXTURE_2D of window depths of the triangles alone.
  void draw(const Camera& camera, const GlOptions& options, GlOutput output,
            std::uint32_t edge_depth_texture = 0) const;

  std::size_t triangle_count() const;
  double bounds_radius() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lw
