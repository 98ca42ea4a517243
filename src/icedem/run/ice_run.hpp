// The ice-structure run as a library: a scenario from its model to its results folder. The run
// owns its output cadence (forces.csv every output.force_interval, breaks.csv as bonds break,
// VTK snapshots, checkpoints), the rule for resuming from a checkpoint with output identical to
// an uninterrupted run, the definition of the ice load and its running maximum, and summary.json.
// A command (or a script) chooses what to print: the run reports progress through a callback
// and stops when asked to (e.g. the flag a signal handler sets).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "icedem/io/records.hpp"
#include "icedem/io/vtk.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"

namespace icedem {

class Communicator;
class DistributedSimulation;

// The files and folders a run writes into its output folder (and --force may replace), for either
// kind of scenario.
const std::set<std::string>& run_output_names();

// Makes `out` ready for a new run of `s` (prepare_output_folder with run_output_names) and writes
// scenario.resolved.toml into it.
void prepare_run_folder(const std::filesystem::path& out, bool force, const Scenario& s);

// The ice load on structure k: the force on it against its drive direction (its motion relative
// to the ice), -F . drive [N].
double ice_load(const Simulation& sim, const Model& m, std::size_t k);

// Where a run stands, for a progress line.
struct RunProgress {
  double time = 0.0;               // simulated [s]
  double duration = 0.0;           // run.duration [s]
  double fraction = 0.0;           // of the steps [-]
  double eta = NAN;                // wall-clock time left [s]; NaN when not known yet
  std::optional<double> ice_load;  // on the first structure [N]
  std::size_t broken = 0;          // bonds broken so far
  bool last = false;               // the run's final report
};
std::string progress_line(const RunProgress& p);
std::string duration_text(double seconds);  // "42 s", "3 min 05 s", "2 h 10 min"
double seconds_since(std::chrono::steady_clock::time_point t);  // wall-clock seconds

// FNV-1a of the resolved scenario without the values a resume may change (duration, threads,
// progress interval) and without its provenance: the fingerprint a resume is checked against.
std::uint64_t scenario_hash(Scenario s);

// The ice load over one output interval of forces.csv: the sum of the load of every step in it
// (the impulse / dt) and its largest value. The row that closes the interval gets the mean,
// sum / steps (= impulse / interval length), and the maximum; an interval of no step (the row at
// t = 0) gets the load of its instant for both.
struct LoadInterval {
  double sum = 0.0;         // [N] (sum over steps of the load)
  double peak = -INFINITY;  // [N]
  std::uint64_t steps = 0;
  void add(double load) {
    sum += load;
    peak = std::max(peak, load);
    ++steps;
  }
  [[nodiscard]] double mean(double now) const {
    return steps > 0 ? sum / static_cast<double>(steps) : now;
  }
  [[nodiscard]] double max(double now) const { return steps > 0 ? peak : now; }
};

// The stage profile of a run or benchmark: per stage, the wall-clock time in ns per particle-step
// and its share of the total, the steps and particles it covers; `output_seconds` (when not NaN):
// the time of a run outside its steps (records, snapshots, checkpoints, the ice-load
// bookkeeping), as the stage "output".
nlohmann::ordered_json stage_profile_json(const StageTimes& t, std::size_t particles,
                                          double output_seconds = NAN);
// The same as a table for the terminal (one line a stage).
std::string stage_profile_table(const nlohmann::ordered_json& profile);

// A simulation's memory: bytes by store, bytes per particle (everything but the bonds, over the
// particles) and per bond (the bond store over the bonds), and the process's peak resident memory.
nlohmann::ordered_json memory_json(const Simulation& sim);

enum class RunStatus : std::uint8_t { completed, interrupted, failed };

struct RunOutcome {
  RunStatus status = RunStatus::completed;
  int signal = 0;       // what stopped an interrupted run
  std::string message;  // why it stopped (also in summary.json)
};

class IceRun {
 public:
  using Progress = std::function<void(const RunProgress&)>;
  // nonzero: stop now (the signal number; negative: the caller's own reason)
  using StopCheck = std::function<int()>;

  // A new run of an ice_structure scenario into `out`: the model is built before the folder is
  // touched (bad geometry changes nothing), then the folder is prepared (see prepare_run_folder).
  // Throws InputError.
  // `check` (may be empty) sees the model before the folder is touched, and may throw.
  using ModelCheck = std::function<void(const Simulation&)>;
  static IceRun start(Scenario s, const std::filesystem::path& out, bool force,
                      const ModelCheck& check = {});

  // The scenario of the run in `out`, to be resumed: its scenario.resolved.toml with `overrides`
  // (run.duration, run.threads). Throws InputError when `out` holds no checkpoint of a run.
  static Scenario resumed_scenario(const std::filesystem::path& out,
                                   const std::vector<Override>& overrides);
  // Continues the run in `out` from its checkpoint with the scenario from resumed_scenario;
  // `new_duration`: run.duration was changed (the run is extended). Throws InputError or
  // CheckpointError when the checkpoint or the records do not fit the scenario. A run that has
  // steps left loses its earlier analysis files and its summary.json says "running" (written
  // before the new duration), so that a run killed on its way never shows the status and the
  // analysis of its shorter self beside its longer records.
  static IceRun resume(Scenario s, const std::filesystem::path& out, bool new_duration,
                       const ModelCheck& check = {});
  // Checks the folder of a run that says it completed as a resume would: its resolved scenario
  // against its checkpoint, the checkpoint at the run's end, and forces.csv and breaks.csv at
  // exactly the lengths the checkpoint recorded. Throws InputError or CheckpointError naming the
  // file that does not fit.
  static void verify_completed(const std::filesystem::path& out);
  // A rank other than 0 of a run over several ranks: the run's model (from the checkpoint in
  // `out` when `resumed`) and its cadence, without touching the folder (rank 0's start or
  // resume prepares it, before this). Then decompose(), as on rank 0.
  static IceRun follow(Scenario s, const std::filesystem::path& out, bool resumed);
  // Over the ranks of `comm` (mpirun -np N icedem run): the simulation is cut into slabs
  // (engine/decomposition.hpp) and every rank steps its part; rank 0 writes every file, the
  // snapshots and checkpoints from the state gathered onto it (those of one process, which
  // resume on any rank count); a stop is agreed by all ranks at one step. Collective: on every
  // rank, before run().
  void decompose(Communicator& comm);

  IceRun(IceRun&&) noexcept;
  IceRun& operator=(IceRun&&) = delete;
  IceRun(const IceRun&) = delete;
  ~IceRun();

  // Steps to run.duration. `progress` (may be empty) is called every output.progress_interval
  // of wall-clock time and once at the end; `stop` (may be empty) is asked after every step.
  // Interrupted: a checkpoint is written to resume from. Failed (a non-finite state): the
  // records so far and the last checkpoint are kept.
  RunOutcome run(const Progress& progress = {}, const StopCheck& stop = {});

  // Times each stage of the steps and the run's output from now on (this leg of a resumed run);
  // the profile (stage_profile_json) goes into summary.json as "profile".
  void enable_profile();
  // The profile so far; null when it is not enabled.
  [[nodiscard]] nlohmann::ordered_json profile() const;

  // What the run is about to do: its size, the sheet's thickness note, the time step and, for a
  // resumed run, where it resumes (lines with their newlines).
  [[nodiscard]] std::string start_text() const;
  // What it did: particles, bonds, broken bonds, the largest ice loads and the folder.
  [[nodiscard]] std::string result_line() const;

  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] const Model& model() const { return model_; }
  [[nodiscard]] const Simulation& sim() const { return *model_.sim; }
  [[nodiscard]] const std::filesystem::path& folder() const { return out_; }
  [[nodiscard]] bool resumed() const { return resumed_; }
  [[nodiscard]] std::uint64_t total_steps() const { return total_steps_; }
  [[nodiscard]] double ice_load(std::size_t k) const { return icedem::ice_load(sim(), model_, k); }
  // the largest ice load of any step so far, per structure [N]
  [[nodiscard]] const std::vector<double>& max_load() const { return state_.max_load; }

  // The run's own state, saved in every checkpoint beside the simulation's.
  struct State {
    std::uint64_t forces_bytes = 0, breaks_bytes = 0;  // lengths of the CSV files
    std::uint64_t breaks_written = 0;
    double wall_before = 0.0;         // wall-clock time of the earlier legs of the run [s]
    std::uint64_t scenario_hash = 0;  // of the resolved scenario, less what a resume may change
    std::vector<double> max_load;     // per structure [N]
    // per structure, the output interval under way (a checkpoint may fall inside one)
    std::vector<LoadInterval> interval;
    std::vector<PvdEntry> snapshots;
    [[nodiscard]] std::string encode() const;
    static State decode(const std::string& bytes, const std::string& file);
  };

 private:
  IceRun(Scenario s, Model m, std::filesystem::path out, bool resumed);
  Simulation& simulation() { return *model_.sim; }
  void advance();  // one step, of the simulation or of this rank's part of it
  void set_cadence();
  void open_records();
  void close_records();
  // Flushes both records to the disk; throws FileWriteError naming the one that failed.
  void flush_records();
  // Throws InputError when a record of a resumed run is shorter than at its checkpoint.
  void check_records() const;
  void write_forces_row();
  void write_new_breaks();
  void write_snapshot();
  void checkpoint();
  void write_summary(const std::string& status, const std::string& message);
  [[nodiscard]] RunProgress progress_now(bool last) const;

  Scenario scenario_;
  Model model_;
  std::filesystem::path out_;
  bool resumed_ = false;
  State state_;
  std::FILE* forces_ = nullptr;
  std::FILE* breaks_ = nullptr;
  std::uint64_t total_steps_ = 0, start_step_ = 0;
  std::uint64_t force_every_ = 1, snapshot_every_ = 0, checkpoint_every_ = 0;
  int time_decimals_ = 6;  // enough to tell consecutive steps apart
  std::chrono::steady_clock::time_point t0_;
  bool profile_ = false;
  double output_seconds_ = 0.0;             // of the profile: the loop's time outside step() [s]
  std::vector<StructureLoadSample> loads_;  // the row being written (reused)
  // over several ranks (decompose): this rank's part, and whether it writes the files (rank 0)
  std::unique_ptr<DistributedSimulation> dist_;
  bool writer_ = true;
};

}  // namespace icedem
