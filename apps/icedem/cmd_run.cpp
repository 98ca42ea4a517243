// `icedem run SCENARIO`, `icedem check SCENARIO` and `icedem analyze DIR`: the arguments, the
// library's run (run/ice_run.hpp, run/bending_run.hpp) or analysis, and what is printed.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "icedem/analysis/load_analysis.hpp"
#include "icedem/engine/decomposition.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/run/bending_run.hpp"
#include "icedem/run/ice_run.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"
#include "icedem/version.hpp"
#include "mpi_world.hpp"

namespace icedem::cli {

namespace fs = std::filesystem;

namespace {

struct RunOpts : ScenarioOptions {
  std::string out;
  bool force = false, resume = false, quiet = false, profile = false;
};

// exit codes besides 0 and exit_bad_input

// Analyses the ice-load record of a finished run; a record too short to analyse is reported, not
// an error of the run.
void run_analysis(const std::string& dir, const Scenario& s, bool quiet) {
  try {
    const LoadAnalysis a = analyze_run_folder(dir, s);
    if (!quiet) {
      std::string iso;
      if (a.ralston) {
        iso = fmt::format("; ISO 19906: Ralston {:.1f} N, Croasdale {:.1f} N", a.ralston->total,
                          a.croasdale->total);
      }
      std::cout << fmt::format(
          "analysis of {}: max {:.1f} N, {} peaks, mean peak {:.1f} N (std {:.1f} N), median "
          "interval {:.3g} s, PSD maximum at {:.3g} Hz{}\n",
          a.structure, a.max_force, a.stats.count, a.stats.mean, a.stats.std_dev,
          a.stats.median_interval, a.dominant_frequency, iso);
    }
  } catch (const InputError& e) {
    std::cerr << "icedem: note: no load analysis: " << e.what() << "\n";
  }
}

// Steps the run with a progress line on stderr, then prints and analyses its results (over
// several ranks, the ranks but 0 print nothing and leave the analysis to it).
int execute(IceRun& run, bool quiet, bool profile) {
  if (mpi_world().rank != 0) {
    const StopOnSignals signals;
    const RunOutcome outcome = run.run({}, [] { return StopOnSignals::signal(); });
    if (outcome.status == RunStatus::interrupted) return 128 + outcome.signal;
    return outcome.status == RunStatus::completed ? 0 : exit_failed;
  }
  if (profile) run.enable_profile();
  const Scenario& s = run.scenario();
  const Simulation& sim = run.sim();
  const bool tty = isatty(STDERR_FILENO) != 0;
  if (!quiet) {
    std::cerr << run.start_text();
  }
  IceRun::Progress progress;
  if (!quiet) {
    progress = [tty](const RunProgress& p) {
      const std::string line = progress_line(p);
      if (tty) {
        std::cerr << "\r" << line << "   " << (p.last ? "\n" : "") << std::flush;
      } else {
        std::cerr << line << "\n";
      }
    };
  }
  RunOutcome outcome;
  {
    const StopOnSignals signals;
    outcome = run.run(progress, [] { return StopOnSignals::signal(); });
  }
  if (outcome.status != RunStatus::completed) {
    if (!quiet && tty) std::cerr << "\n";
    if (outcome.status == RunStatus::interrupted) {
      std::cerr << "icedem: " << outcome.message << "\n";
      return 128 + outcome.signal;
    }
    std::cerr << "icedem: error: " << outcome.message << "\n";
    return exit_failed;
  }
  if (!quiet) std::cout << run.result_line() << "\n";
  if (profile) {
    std::cout << "time per stage of the step (wall clock; also in summary.json):\n"
              << stage_profile_table(run.profile());
    const auto memory = memory_json(sim);
    std::cout << fmt::format(
        "memory: {:.0f} bytes per particle, {:.0f} per bond, {:.1f} MiB in all; peak resident "
        "{:.1f} MiB\n",
        memory["bytes_per_particle"].get<double>(), memory["bytes_per_bond"].get<double>(),
        static_cast<double>(memory["total_bytes"].get<std::size_t>()) / 1048576.0,
        static_cast<double>(memory["peak_resident_bytes"].get<std::size_t>()) / 1048576.0);
  }
  if (!sim.structures.empty()) run_analysis(run.folder().string(), s, quiet);
  return 0;
}

// A three-point bending test into `out`, with its result line.
int run_bending(const Scenario& s, const fs::path& out, bool quiet) {
  BendingRunOptions options;
  if (!quiet) {
    options.progress = [](const BendingSample& q, double t_fail) {
      std::cerr << bending_progress_line(q, t_fail) << "\n";
    };
  }
  const BendingRun r = run_bending_test(s, out, options);
  std::cout << bending_result_line(s, r.result)
            << fmt::format("; {:.1f} s; results in {}\n", r.wall, (out / "bending.json").string());
  if (!r.result.failed) {
    std::cerr << fmt::format(
        "icedem: note: the beam did not fail ({}): the peak is a lower bound "
        "of its strength\n",
        r.result.stop_reason);
  }
  return 0;
}

// Over several MPI ranks: rank 0 starts or resumes the run as one process would (its checks,
// its folder); when it could, the others follow it (the same model, nothing written), and the
// simulation is cut over them all. Bad input stops every rank with rank 0's message.
int run_over_ranks(const RunOpts& o, Scenario s, const fs::path& out) {
  if (o.profile) {
    throw InputError("", 0, "--profile",
                     "times the stages of one process's step: run without mpirun to profile");
  }
  std::optional<IceRun> run;
  int failed = 0;
  std::exception_ptr error;
  if (mpi_world().rank == 0) {
    // too many ranks for the model is bad input, found before the folder is touched
    const IceRun::ModelCheck ranks = [](const Simulation& whole) {
      try {
        DistributedSimulation::check_ranks(whole, mpi_world().size);
      } catch (const TooManyRanks& e) {
        throw InputError("", 0, "mpirun -np", e.what());
      }
    };
    try {
      run.emplace(o.resume ? IceRun::resume(std::move(s), out, o.duration > 0.0, ranks)
                           : IceRun::start(std::move(s), out, o.force, ranks));
    } catch (...) {
      error = std::current_exception();
      failed = 1;
    }
  }
  if (mpi_max(failed) != 0) {
    if (error) std::rethrow_exception(error);
    throw OtherRankFailed{};
  }
  try {
    if (mpi_world().rank != 0) {
      // rank 0's resume may have written the new duration into the resolved scenario
      Scenario f = o.resume ? IceRun::resumed_scenario(out, overrides_of(o)) : std::move(s);
      run.emplace(IceRun::follow(std::move(f), out, o.resume));
    }
    const auto comm = mpi_communicator();
    run->decompose(*comm);
    return execute(*run, o.quiet, o.profile);
  } catch (const std::exception& e) {
    // the other ranks would wait for this one in their next message: stop them all
    std::cerr << fmt::format("icedem: error: {} (MPI rank {})\n", e.what(), mpi_world().rank);
    mpi_abort(exit_failed);
  }
}

int run_scenario(const RunOpts& o) {
  const bool ranks = mpi_world().size > 1;
  if (o.resume) {
    if (o.out.empty()) throw InputError("", 0, "--resume", "needs --out DIR, the run to continue");
    if (!o.sets.empty()) {
      throw InputError("", 0, "--set",
                       "cannot change a scenario on --resume (only --duration and --threads)");
    }
    Scenario s = IceRun::resumed_scenario(o.out, overrides_of(o));
    if (!o.scenario.empty()) {
      std::cerr << fmt::format("icedem: note: resuming from {}; {} is not read again\n",
                               (fs::path(o.out) / "scenario.resolved.toml").string(), o.scenario);
    }
    if (ranks) return run_over_ranks(o, std::move(s), o.out);
    IceRun run = IceRun::resume(std::move(s), o.out, o.duration > 0.0);
    return execute(run, o.quiet, o.profile);
  }
  if (o.scenario.empty()) throw InputError("", 0, "SCENARIO", "give a scenario file to run");
  Scenario s = load_scenario(o.scenario, overrides_of(o));
  const fs::path out =
      o.out.empty() ? fs::path(fs::path(o.scenario).stem().string() + "-out") : fs::path(o.out);
  if (s.kind == ScenarioKind::three_point_bending) {
    if (ranks) {
      throw InputError(o.scenario, 0, "kind",
                       "a three-point bending test runs in one process: start it without "
                       "mpirun (its OpenMP threads use the machine's cores)");
    }
    (void)make_bending_test(s);  // before touching the folder: bad geometry changes nothing
    prepare_run_folder(out, o.force, s);
    return run_bending(s, out, o.quiet);
  }
  if (ranks) return run_over_ranks(o, std::move(s), out);
  IceRun run = IceRun::start(std::move(s), out, o.force);
  return execute(run, o.quiet, o.profile);
}

}  // namespace

namespace {
// a lock-free atomic: safe in a signal handler and read by the ensemble's worker threads
std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);
extern "C" void on_stop_signal(int sig) { stop_signal = sig; }
}  // namespace

StopOnSignals::StopOnSignals() {
  stop_signal = 0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}
StopOnSignals::~StopOnSignals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}
int StopOnSignals::signal() { return stop_signal.load(); }

std::vector<Override> overrides_of(const ScenarioOptions& o) {
  std::vector<Override> out = parse_overrides(o.sets);
  if (!(o.duration >= 0.0 && std::isfinite(o.duration))) {
    throw InputError("", 0, "--duration", "must be a positive number of seconds");
  }
  if (o.duration > 0.0) out.push_back({"run.duration", fmt::format("{}", o.duration)});
  if (o.threads >= 0) out.push_back({"run.threads", std::to_string(o.threads)});
  return out;
}

void add_scenario_options(CLI::App* cmd, ScenarioOptions& o) {
  cmd->add_option("--set", o.sets, "Override a scenario value, KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);  // one KEY=VALUE per --set: the scenario may follow
  cmd->add_option("--duration", o.duration, "Simulated time [s] (overrides run.duration)")
      ->check(positive_number());
  cmd->add_option("--threads", o.threads, "OpenMP threads (0: all cores; overrides run.threads)")
      ->check(CLI::Range(0, 1024));
}

void add_run_command(CLI::App& app, Action& run) {
  auto o = std::make_shared<RunOpts>();
  auto* cmd = app.add_subcommand("run", "Run a scenario file; results go to the output folder");
  cmd->add_option("SCENARIO", o->scenario, "Scenario file (TOML); not needed with --resume");
  cmd->add_option("--out", o->out, "Output folder (default: SCENARIO's name + '-out')");
  add_scenario_options(cmd, *o);
  cmd->add_flag("--force", o->force, "Replace an existing output folder of an earlier run");
  cmd->add_flag("--resume", o->resume, "Continue the run in --out from its last checkpoint");
  cmd->add_flag("--quiet", o->quiet, "No progress output");
  cmd->add_flag("--profile", o->profile,
                "Time each stage of the step and the output; print them and add them to "
                "summary.json");
  cmd->callback([o, &run] { run = [o] { return run_scenario(*o); }; });
}

}  // namespace icedem::cli
