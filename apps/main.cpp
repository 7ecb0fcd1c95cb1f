// linework: exact line drawings and NPR shading from triangle meshes.
#include "apps/commands.h"
#include "apps/huge_pages.h"

int main(int argc, char** argv) {
  lw::reexec_with_huge_pages_if_large(argc, argv);
  return lw::run_linework(argc, argv);
}
