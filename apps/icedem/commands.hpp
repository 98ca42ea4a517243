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
void add_ensemble_command(CLI::App& app, Action& run);

// While one lives, SIGINT and SIGTERM only set a flag (signal() returns it, 0 before): the runs
// stop after their step with a checkpoint to resume from.
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
  static int signal();
};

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

// Checks of numeric options, with messages that print their bounds as a user writes them
// (options.cpp). check_every_number adds finite_number to every floating-point option of the
// command line (of every subcommand): NaN and infinity are refused by one rule.
CLI::Validator finite_number();
CLI::Validator positive_number();
CLI::Validator non_negative_number();
CLI::Validator number_in(double lo, double hi);
// A transform that turns a fraction "p/q" into its value (other text is left to the option).
CLI::Validator fraction();
void check_every_number(CLI::App& app);
// The text of a command-line error: "icedem: error: ..." and a pointer to --help.
std::string failure_message(const CLI::App* app, const CLI::Error& e);

// Exit code for bad input (malformed file, unknown key, invalid value).
inline constexpr int exit_bad_input = 2;
// a simulation stopped on a non-finite state (or, in an ensemble, a run could not run)
inline constexpr int exit_failed = 3;

}  // namespace icedem::cli
