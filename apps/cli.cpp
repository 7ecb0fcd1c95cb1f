#include <cstdio>
#include <exception>
#include <new>

#include "apps/commands.h"
#ifdef LINEWORK_HAVE_GL
#include "apps/gl_commands.h"
#endif
#include "geometry/error.h"

namespace lw {

int run_linework(int argc, char** argv) {
  CLI::App app{"linework: exact line drawings and non-photorealistic shading from triangle meshes.\n"
               "Contours, borders, creases, material and intersection lines are found on the mesh,\n"
               "their visibility decided by ray casting, and drawn over toon, Gooch, hatch or\n"
               "pixel shading into PNG, TIFF, EXR, PDF or layered SVG."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "linework 0.1.0");
  add_render_command(app);
  add_generate_command(app);
  add_montage_command(app);
  add_bench_command(app);
#ifdef LINEWORK_HAVE_GL
  add_preview_command(app);
  add_compare_command(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "linework: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "linework: out of memory (try a smaller --size or --max-triangles)\n");
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "linework: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace lw
