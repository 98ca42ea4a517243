// Subcommands of the icedem program. Each registers its options on the parent app and sets
// `run` to the action to perform when it is chosen.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace icedem::cli {

using Action = std::function<int()>;

void add_bench_command(CLI::App& app, Action& run);
void add_run_command(CLI::App& app, Action& run);  // run, check and analyze
void add_report_command(CLI::App& app, Action& run);

// Exit code for bad input (malformed file, unknown key, invalid value).
inline constexpr int exit_bad_input = 2;

}  // namespace icedem::cli
