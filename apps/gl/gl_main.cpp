// linework-gl: the `linework` command with the OpenGL path (preview, compare, --backend gl),
// which needs GL, EGL, GLFW and X11 libraries. `linework` runs it for those commands, so a
// headless node without them still renders.
#include "apps/commands.h"
#include "apps/gl/gl_commands.h"
#include "apps/huge_pages.h"
#include "apps/pipeline.h"
#include "shading/gl/gl_context.h"
#include "shading/gl/render_gl.h"

namespace {

lw::Image render_with_gl(const lw::Mesh& mesh, const lw::Topology& topology, const lw::Camera& camera,
                         const lw::ShadeOptions& shade, bool outlines) {
  lw::GlOptions gl;
  gl.shade = shade;
  gl.outlines = outlines;
  lw::shared_headless_context();
  lw::say_if_samples_capped("linework: --backend gl", shade.samples);  // capped in render_gl.h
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
