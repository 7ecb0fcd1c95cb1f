#pragma once
// The `linework` command: one add_*_command per subcommand file, and the entry point.
#include <string>

#include <CLI/CLI.hpp>

namespace lw {

int run_linework(int argc, char** argv);

// `command_line`: the command as typed, written into the metadata of SVG and PDF outputs.
void add_render_command(CLI::App& app, const std::string& command_line = {});
void add_generate_command(CLI::App& app);
void add_montage_command(CLI::App& app);
void add_bench_command(CLI::App& app);

}  // namespace lw
