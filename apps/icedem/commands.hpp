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

#include "icedem/core/bonds.hpp"

namespace icedem {
struct Scenario;
}

namespace icedem::cli {

using Action = std::function<int()>;

void add_bench_command(CLI::App& app, Action& run);
void add_run_command(CLI::App& app, Action& run);  // run, check and analyze
void add_report_command(CLI::App& app, Action& run);
void add_calibrate_command(CLI::App& app, Action& run);
void add_schema_command(CLI::App& app, Action& run);  // the scenario keys (--markdown)

// `icedem run` of a three_point_bending scenario into `out` (prepared by the caller).
int run_bending_scenario(const icedem::Scenario& s, const std::string& out, bool quiet);
// `icedem check` of one: the model it builds
int check_bending_scenario(const icedem::Scenario& s);
// Builds the test once: throws InputError for a specimen or set-up that cannot be built.
void check_bending_spec(const icedem::Scenario& s);

// The Python interpreter for plots: `given`, then $ICEDEM_PYTHON, then /usr/bin/python3, then
// python3 from PATH.
std::string choose_python(const std::string& given);
// Runs `python - args...` with the script on its standard input; returns its exit status, or
// 128 + the signal that ended it. SIGINT and SIGTERM reach the interpreter, which ends; the
// caller then cleans up.
int run_script(const std::string& python, std::string_view script,
               const std::vector<std::string>& args);

// Makes `out` ready for new results: nothing to do when it does not exist; otherwise only with
// `force`, and only when it holds nothing but the files and folders in `names` (which are then
// removed; `what` says what such a folder is). Throws InputError naming --out.
void prepare_output_folder(const std::filesystem::path& out, bool force,
                           const std::set<std::string>& names, const std::string& what);

// The bond-failure record (breaks.csv): its header line and its rows from `from` on.
extern const char* const breaks_csv_header;
void write_break_rows(std::FILE* f, const std::vector<BondBreak>& breaks, std::size_t from);

// Exit code for bad input (malformed file, unknown key, invalid value).
inline constexpr int exit_bad_input = 2;

}  // namespace icedem::cli
