// linework: exact line drawings and NPR shading from triangle meshes.
#include "apps/commands.h"

int main(int argc, char** argv) { return lw::run_linework(argc, argv); }
