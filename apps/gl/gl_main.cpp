// linework-gl: the `linework` command with the OpenGL path (preview, compare, --backend gl),
// which needs GL, EGL, GLFW and X11 libraries. `linework` runs it for those commands, so a
// headless node without them still renders.
#include <cstdio>

#include "apps/commands.h"
#include "apps/gl/gl_commands.h"
#include "apps/huge_pages.h"
#include "apps/pipeline.h"
#include "shading/gl/framebuffer.h"
#include "shading/gl/gl_context.h"
#include "shading/gl/render_gl.h"

namespace {

lw::Image render_with_gl(const lw::Mesh& mesh, const lw::Topology& topology, const lw::Camera& camera,
                         const lw::ShadeOptions& shade, bool outlines) {
  lw::GlOptions gl;
  gl.shade = shade;
  gl.outlines = outlines;
  // --samples beyond GL_MAX_SAMPLES is capped (render_gl.h); said once per run, not per image.
  static bool told = false;
  lw::shared_headless_context();
  if (const int max_samples = lw::max_msaa_samples(); shade.samples > max_samples && !told) {
    std::fprintf(stderr, "linework: --backend gl: --samples %d is more than this GL driver allows (GL_MAX_SAMPLES %d): using %d\n",
                 shade.samples, max_samples, max_samples);
    told = true;
  }
  return lw::render_gl(mesh, topology, camera, gl);
}

void add_gl_commands(CLI::App& app) {
  lw::add_preview_command(app);
  lw::add_compare_command(app);
}

}  // namespace

int main(int argc, char** argv) {
  lw::gl_backend().render = render_with_gl;
  lw::set_gl_commands(add_gl_commands);
  lw::reexec_with_huge_pages_if_large(argc, argv);
  return lw::run_linework(argc, argv);
}
