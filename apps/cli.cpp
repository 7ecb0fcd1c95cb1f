#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <system_error>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

#include "apps/commands.h"
#include "geometry/error.h"
#include "geometry/suggest.h"

namespace lw {
namespace {

// Long option names of a command and of its option groups (CLI11 keeps each group's options in
// a nameless sub-app).
void collect_long_options(const CLI::App& app, std::vector<std::string>& names) {
  for (const CLI::Option* option : app.get_options())
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  for (const CLI::App* group : app.get_subcommands([](const CLI::App* sub) { return sub->get_name().empty(); }))
    collect_long_options(*group, names);
}

// Misspelt commands and options, caught before CLI11 sees them: it would take `--stlye gooch`
// as an unknown option and then "gooch" as a mesh file that does not exist. Throws InputError
// with the nearest name.
void check_names(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return;
  std::vector<std::string_view> commands;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App* sub) { return !sub->get_name().empty(); }))
    commands.push_back(sub->get_name());
  const std::string_view command = argv[1];
  CLI::App* sub = nullptr;
  try {
    sub = app.get_subcommand(std::string(command));
  } catch (const CLI::OptionNotFound&) {
    std::string list;
    for (const std::string_view name : commands) list += (list.empty() ? "" : ", ") + std::string(name);
    throw InputError("unknown command '" + std::string(command) + "' (commands: " + list + ")" +
                     did_you_mean(command, commands));
  }
  std::vector<std::string> names{"--help"};
  collect_long_options(*sub, names);
  const std::vector<std::string_view> candidates(names.begin(), names.end());
  for (int i = 2; i < argc; ++i) {
    std::string_view arg = argv[i];
    if (arg == "--") break;  // the rest are values
    if (arg.size() < 3 || arg.substr(0, 2) != "--") continue;
    arg = arg.substr(0, arg.find('='));
    if (std::find(candidates.begin(), candidates.end(), arg) != candidates.end()) continue;
    throw InputError("unknown option " + std::string(arg) + " for '" + std::string(command) + "'" +
                     did_you_mean(arg, candidates) + " (see linework " + std::string(command) + " --help)");
  }
}

// The command as typed, words with spaces or quotes quoted, for the metadata of vector files.
std::string command_line(int argc, char** argv) {
  std::string line = "linework";
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    const bool plain = !arg.empty() && arg.find_first_of(" \t\"'\\$`") == std::string_view::npos;
    line += ' ';
    if (plain) {
      line += arg;
    } else {
      line += '\'';
      for (const char c : arg) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
      line += '\'';
    }
  }
  return line;
}

void (*g_add_gl_commands)(CLI::App&) = nullptr;

// Without the GL path the commands are still listed (--help, did-you-mean); main() hands them to
// linework-gl before they are parsed here.
void add_gl_command_stubs(CLI::App& app) {
  app.add_subcommand("preview", "Open a window with the report's geometry-shader outlines (runs linework-gl)")
      ->prefix_command();
  app.add_subcommand("compare", "Measure the GL outlines against the exact lines (runs linework-gl)")->prefix_command();
}

}  // namespace

void set_gl_commands(void (*add)(CLI::App&)) { g_add_gl_commands = add; }

bool needs_gl_program(int argc, char** argv) {
  if (argc < 2) return false;
  const std::string_view command = argv[1];
  if (command == "preview" || command == "compare") return true;
  if (command != "render") return false;
  for (int i = 2; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--") break;
    if (arg == "--backend=gl" || (arg == "--backend" && i + 1 < argc && std::string_view(argv[i + 1]) == "gl")) return true;
  }
  return false;
}

int exec_gl_program(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path program = self.parent_path() / "linework-gl";
  if (!ec) ::execv(program.c_str(), argv);
  const int error = ec ? ec.value() : errno;
  std::fprintf(stderr,
               "linework: %s: the OpenGL path is a program of its own, linework-gl, and there is none at %s "
               "(%s; install the linework-gl package, or build with LINEWORK_GL=ON)\n",
               argv[1], program.c_str(), std::strerror(error));
  return 2;
}

int run_linework(int argc, char** argv) {
  CLI::App app{"linework: exact line drawings and non-photorealistic shading from triangle meshes.\n"
               "Contours, borders, creases, material and intersection lines are found on the mesh,\n"
               "their visibility decided by ray casting, and drawn over toon, Gooch, hatch or\n"
               "pixel shading into PNG, TIFF, EXR, PDF or layered SVG."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "linework 0.1.0");
  add_render_command(app, command_line(argc, argv));
  add_generate_command(app);
  add_montage_command(app);
  add_bench_command(app);
  if (g_add_gl_commands)
    g_add_gl_commands(app);
  else
    add_gl_command_stubs(app);
  try {
    check_names(app, argc, argv);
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
