#pragma once
// The `linework` command: one add_*_command per subcommand file, and the entry point.
#include <CLI/CLI.hpp>

namespace lw {

int run_linework(int argc, char** argv);

void add_render_command(CLI::App& app);
void add_generate_command(CLI::App& app);
void add_montage_command(CLI::App& app);
void add_bench_command(CLI::App& app);

}  // namespace lw
