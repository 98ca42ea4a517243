// Subcommands of the icedem program. Each registers its options on the parent app and sets
// `run` to the action to perform when it is chosen.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "icedem/scenario/scenario.hpp"

namespace icedem::cli {

using Action = std::function<int()>;

void add_bench_command(CLI::App& app, Action& run);
void add_run_command(CLI::App& app, Action& run);
void add_check_command(CLI::App& app, Action& run);
void add_analyze_command(CLI::App& app, Action& run);
void add_report_command(CLI::App& app, Action& run);
void add_calibrate_command(CLI::App& app, Action& run);
void add_schema_command(CLI::App& app, Action& run);  // the scenario keys (--markdown)

// The scenario options of `icedem run` and `icedem check`.
struct ScenarioOptions {
  std::string scenario;
  std::vector<std::string> sets;  // KEY=VALUE
  double duration = 0.0;          // 0: the scenario's
  int threads = -1;               // < 0: the scenario's
};
void add_scenario_options(CLI::App* cmd, ScenarioOptions& o);
// The overrides they make (--set, --duration, --threads). Throws InputError.
std::vector<Override> overrides_of(const ScenarioOptions& o);

// The Python interpreter for plots: `given`, then $ICEDEM_PYTHON, then /usr/bin/python3, then
// python3 from PATH.
std::string choose_python(const std::string& given);
// Runs `python - args...` with the script on its standard input; returns its exit status, or
// 128 + the signal that ended it. SIGINT and SIGTERM reach the interpreter, which ends; the
// caller then cleans up.
int run_script(const std::string& python, std::string_view script,
               const std::vector<std::string>& args);

// Exit code for bad input (malformed file, unknown key, invalid value).
inline constexpr int exit_bad_input = 2;

}  // namespace icedem::cli
