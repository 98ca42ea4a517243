// icedem: discrete element simulation of level ice acting on offshore structures.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "icedem/io/checkpoint.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/version.hpp"

int main(int argc, char** argv) {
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
  try {
    return run();
  } catch (const icedem::InputError& e) {
    std::cerr << "icedem: error: " << e.what() << "\n";
    return icedem::cli::exit_bad_input;
  } catch (const icedem::CheckpointError& e) {  // a damaged or mismatching checkpoint to resume
    std::cerr << "icedem: error: " << e.what() << "\n";
    return icedem::cli::exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "icedem: error: " << e.what() << "\n";
    return 1;
  }
}
