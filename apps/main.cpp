// linework: exact line drawings and NPR shading from triangle meshes. The OpenGL commands run
// in linework-gl (apps/gl_main.cpp), so this program links no GL, EGL, GLFW or X11 library.
#include "apps/commands.h"
#include "apps/huge_pages.h"

int main(int argc, char** argv) {
  if (lw::needs_gl_program(argc, argv)) return lw::exec_gl_program(argv);
  lw::reexec_with_huge_pages_if_large(argc, argv);
  return lw::run_linework(argc, argv);
}
