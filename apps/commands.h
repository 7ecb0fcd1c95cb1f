#pragma once
// The `linework` command: one add_*_command per subcommand file, and the entry point.
#include <string>

#include <CLI/CLI.hpp>

namespace lw {

int run_linework(int argc, char** argv);

// The OpenGL commands (preview, compare) and --backend gl are linework-gl's, so that `linework`
// needs no GL, EGL, GLFW or X11 library. linework-gl registers its commands before
// run_linework; `linework` hands such a command line to linework-gl beside it.
void set_gl_commands(void (*add)(CLI::App&));
bool needs_gl_program(int argc, char** argv);
// Replaces the process with linework-gl (beside this executable) on the same arguments; returns
// 2, having said why, when it cannot.
int exec_gl_program(char** argv);

// `command_line`: the command as typed, written into the metadata of SVG and PDF outputs.
void add_render_command(CLI::App& app, const std::string& command_line = {});
void add_generate_command(CLI::App& app);
void add_montage_command(CLI::App& app);
void add_bench_command(CLI::App& app);

}  // namespace lw
