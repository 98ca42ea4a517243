// icedem: discrete element simulation of level ice acting on offshore structures.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "commands.hpp"
#include "icedem/io/checkpoint.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/version.hpp"
#include "mpi_world.hpp"

namespace {
// Over several MPI ranks only rank 0 speaks for the command (the others meet the same input)
void print_error(const char* what) {
  if (icedem::cli::mpi_world().rank == 0) std::cerr << "icedem: error: " << what << "\n";
}
}  // namespace

int main(int argc, char** argv) {
  std::optional<icedem::cli::MpiSession> mpi;
  try {
    mpi.emplace(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "icedem: error: " << e.what() << "\n";
    return icedem::cli::exit_bad_input;
  }
  CLI::App app{"icedem: discrete element simulation of level ice acting on offshore structures"};
  app.set_version_flag("--version", std::string("icedem ") + icedem::version);
  app.require_subcommand(1);
  icedem::cli::Action run;
  icedem::cli::add_bench_command(app, run);
  icedem::cli::add_run_command(app, run);
  icedem::cli::add_check_command(app, run);
  icedem::cli::add_analyze_command(app, run);
  icedem::cli::add_report_command(app, run);
  icedem::cli::add_calibrate_command(app, run);
  icedem::cli::add_ensemble_command(app, run);
  icedem::cli::add_schema_command(app, run);
  icedem::cli::check_every_number(app);
  app.failure_message(icedem::cli::failure_message);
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
    return icedem::cli::exit_bad_input;
  }
  const icedem::cli::MpiWorld& world = icedem::cli::mpi_world();
  const std::string command = app.get_subcommands().front()->get_name();
  const bool decomposed = command == "run" || command == "bench";
  if (world.size > 1 && command != "ensemble" && !decomposed) {
    print_error(fmt::format("icedem {} was started as {} MPI ranks: only `icedem run` and "
                            "`icedem bench` run one simulation over several ranks, `icedem "
                            "ensemble` its runs, and every rank would write the same files. Run "
                            "it as one process (its OpenMP threads use the machine's cores) "
                            "(docs/mpi.md)",
                            command, world.size)
                    .c_str());
    return icedem::cli::exit_bad_input;
  }
  try {
    return run();
  } catch (const icedem::cli::OtherRankFailed&) {  // another MPI rank said why
    return icedem::cli::exit_bad_input;
  } catch (const icedem::InputError& e) {
    print_error(e.what());
    return icedem::cli::exit_bad_input;
  } catch (const icedem::CheckpointError& e) {  // a damaged or mismatching checkpoint to resume
    print_error(e.what());
    return icedem::cli::exit_bad_input;
  } catch (const std::exception& e) {
    print_error(e.what());
    return 1;
  }
}
