// `icedem run SCENARIO` and `icedem check SCENARIO`: a scenario file from start to results, with
// checkpoints, resume, snapshots and a progress line.
#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "commands.hpp"
#include "icedem/analysis/load_analysis.hpp"
#include "icedem/core/fnv.hpp"
#include "icedem/core/timestep.hpp"
#include "icedem/io/atomic_file.hpp"
#include "icedem/io/checkpoint.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/io/vtk.hpp"
#include "icedem/scenario/build.hpp"
#include "icedem/scenario/scenario.hpp"
#include "icedem/version.hpp"

namespace icedem::cli {

namespace fs = std::filesystem;

namespace {

struct RunOpts {
  std::string scenario, out;
  std::vector<std::string> sets;
  double duration = 0.0;  // 0: the scenario's
  int threads = -1;       // < 0: the scenario's
  bool force = false, resume = false, quiet = false;
};

// exit codes besides 0 and exit_bad_input
constexpr int exit_failed = 3;  // the simulation stopped on a non-finite state

volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int sig) { stop_signal = sig; }

// Files and folders a run writes into its output folder (and --force may replace).
const std::set<std::string> output_names{"scenario.resolved.toml",
                                         "forces.csv",
                                         "breaks.csv",
                                         "summary.json",
                                         "checkpoint.bin",
                                         "checkpoint.bin.tmp",
                                         "snapshots",
                                         "snapshots.pvd",
                                         "snapshots.pvd.tmp",
                                         "peaks.csv",
                                         "psd.csv",
                                         "load.csv",
                                         "analysis.json",
                                         "report",
                                         "bending.csv",
                                         "bending.json"};

// The run loop's own state, saved in every checkpoint beside the simulation's.
struct RunState {
  std::uint64_t forces_bytes = 0, breaks_bytes = 0;  // lengths of the CSV files at the checkpoint
  std::uint64_t breaks_written = 0;
  double wall_before = 0.0;         // wall-clock time of the earlier legs of the run [s]
  std::uint64_t scenario_hash = 0;  // of the resolved scenario, less what a resume may change
  std::vector<double> max_load;     // per structure [N]
  std::vector<PvdEntry> snapshots;

  [[nodiscard]] std::string encode() const {
    std::string s;
    const auto put = [&s](const auto& v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); };
    put(forces_bytes);
    put(breaks_bytes);
    put(breaks_written);
    put(wall_before);
    put(scenario_hash);
    put(static_cast<std::uint64_t>(max_load.size()));
    for (double m : max_load) put(m);
    put(static_cast<std::uint64_t>(snapshots.size()));
    for (const PvdEntry& e : snapshots) {
      put(e.time);
      put(static_cast<std::uint64_t>(e.file.size()));
      s.append(e.file);
    }
    return s;
  }

  static RunState decode(const std::string& bytes, const std::string& file) {
    RunState r;
    std::size_t at = 0;
    const auto get = [&](auto& v) {
      if (at + sizeof v > bytes.size()) throw CheckpointError(file + ": run state is truncated");
      std::memcpy(&v, bytes.data() + at, sizeof v);
      at += sizeof v;
    };
    std::uint64_t n = 0;
    get(r.forces_bytes);
    get(r.breaks_bytes);
    get(r.breaks_written);
    get(r.wall_before);
    get(r.scenario_hash);
    get(n);
    r.max_load.resize(n);
    for (double& m : r.max_load) get(m);
    get(n);
    r.snapshots.resize(n);
    for (PvdEntry& e : r.snapshots) {
      std::uint64_t len = 0;
      get(e.time);
      get(len);
      if (at + len > bytes.size()) throw CheckpointError(file + ": run state is truncated");
      e.file.assign(bytes.data() + at, len);
      at += len;
    }
    return r;
  }
};

// FNV-1a of the resolved scenario without the values a resume may change (duration, threads,
// progress interval) and without its provenance.
std::uint64_t scenario_hash(Scenario s) {
  s.run.duration = 1.0;
  s.run.threads = 0;
  s.output.progress_interval = 1.0;
  s.source.clear();
  s.bond.derived.reset();  // a resumed run reads the resolved file, which holds the strength itself
  Fnv1a h;
  h.text(resolved_toml(s, ""));
  return h.h;
}

// A TOML basic string holding s.
std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

std::uint64_t steps_per(double interval, double dt) {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval / dt)));
}

std::string duration_text(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 90.0) return fmt::format("{:.0f} s", s);
  if (s < 5400.0)
    return fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60.0), std::fmod(s, 60.0));
  return fmt::format("{:.0f} h {:02.0f} min", std::floor(s / 3600.0), std::fmod(s / 60.0, 60.0));
}

// The sheet is round(h / D) layers of D: say so when that is not the thickness asked for.
void thickness_note(const Model& m, const Scenario& s) {
  if (std::fabs(m.modelled_thickness - s.ice.thickness) > 0.01 * s.ice.thickness) {
    std::cerr << fmt::format(
        "note: the sheet is {} layer(s) of {:.4g} m particles, {:.4g} m thick, for "
        "ice.thickness = {:.4g} m\n",
        m.sheet.layers, s.ice.particle_diameter, m.modelled_thickness, s.ice.thickness);
  }
}

// The load record of a run folder analysed, with how its bonds failed.
LoadAnalysis analyze_folder(const std::string& dir, const Scenario& s) {
  const LoadRecord record =
      read_load_record((fs::path(dir) / "forces.csv").string(), s.analysis.structure);
  LoadAnalysis a = analyze_load(record, s);
  const fs::path breaks = fs::path(dir) / "breaks.csv";
  if (fs::exists(breaks)) a.failure = summarize_failure(breaks.string(), s, a.structure);
  return a;
}

// Analyses the ice-load record of a run folder; a record too short to analyse is reported, not
// an error of the run.
void run_analysis(const std::string& dir, const Scenario& s, bool quiet) {
  try {
    const LoadAnalysis a = analyze_folder(dir, s);
    write_load_analysis(dir, a, s);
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

}  // namespace

void prepare_output_folder(const fs::path& out, bool force, const std::set<std::string>& names,
                           const std::string& what) {
  if (!fs::exists(out)) return;
  if (!force) {
    throw InputError(
        "", 0, "--out",
        fmt::format("output folder '{}' exists; use --force to replace it", out.string()));
  }
  if (!fs::is_directory(out)) {
    throw InputError("", 0, "--out", fmt::format("'{}' is not a folder", out.string()));
  }
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    if (names.count(name) == 0) {
      throw InputError("", 0, "--out",
                       fmt::format("'{}' holds '{}', which icedem did not write: --force replaces "
                                   "only {}; choose another folder",
                                   out.string(), name, what));
    }
  }
  for (const std::string& name : names) fs::remove_all(out / name);
}

const char* const breaks_csv_header =
    "time_s,step,bond,particle_i,particle_j,mode,x_m,y_m,z_m,sigma_Pa,tau_Pa,bending_sigma_Pa\n";

void write_break_rows(std::FILE* f, const std::vector<BondBreak>& breaks, std::size_t from) {
  for (std::size_t k = from; k < breaks.size(); ++k) {
    const BondBreak& b = breaks[k];
    fmt::print(f, "{:.6f},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", b.time,
               b.step, b.bond, b.particle_i, b.particle_j,
               b.mode == BreakMode::tension ? "tension" : "shear", b.location.x, b.location.y,
               b.location.z, b.sigma, b.tau, b.sigma_bending);
  }
}

namespace {

class Run {
 public:
  Run(RunOpts o, Scenario s, Model m, const fs::path& out, bool resumed)
      : o_(std::move(o)), s_(std::move(s)), m_(std::move(m)), out_(out), resumed_(resumed) {}

  int execute();

 private:
  Simulation& sim() { return *m_.sim; }
  void open_outputs();
  void write_forces_row();
  void write_new_breaks();
  void write_snapshot();
  void checkpoint();
  void write_summary(const std::string& status, const std::string& message);
  void progress(bool last);
  [[nodiscard]] double ice_load(std::size_t k) const {
    return 0.0 - dot(m_.sim->structures[k].force, m_.drive[k]);  // 0.0 - : no "-0" in the output
  }

  RunOpts o_;
  Scenario s_;
  Model m_;
  fs::path out_;
  bool resumed_;
  RunState st_;
  std::FILE* forces_ = nullptr;
  std::FILE* breaks_ = nullptr;
  std::uint64_t total_steps_ = 0, start_step_ = 0;
  std::chrono::steady_clock::time_point t0_, last_progress_;
  bool tty_ = false;
  int time_decimals_ = 6;  // enough to tell consecutive steps apart
};

void Run::open_outputs() {
  const fs::path fp = out_ / "forces.csv", bp = out_ / "breaks.csv";
  if (resumed_) {
    for (const auto& [path, bytes] : {std::pair{fp, st_.forces_bytes}, {bp, st_.breaks_bytes}}) {
      if (!fs::exists(path) || fs::file_size(path) < bytes) {
        throw InputError(path.string(), 0, "",
                         fmt::format("shorter than the {} bytes it had at the checkpoint: it was "
                                     "cut or edited, so the run cannot be continued",
                                     bytes));
      }
    }
    // drop whatever was written after the checkpoint: the resumed run writes it again
    fs::resize_file(fp, st_.forces_bytes);
    fs::resize_file(bp, st_.breaks_bytes);
    forces_ = std::fopen(fp.c_str(), "ab");
    breaks_ = std::fopen(bp.c_str(), "ab");
  } else {
    forces_ = std::fopen(fp.c_str(), "wb");
    breaks_ = std::fopen(bp.c_str(), "wb");
  }
  if (forces_ == nullptr || breaks_ == nullptr) {
    throw std::runtime_error(fmt::format("cannot write into '{}'", out_.string()));
  }
  if (!resumed_) {
    std::string head = "time_s";
    for (const Structure& c : sim().structures) {
      const std::string& n = c.name;
      head.append(
          fmt::format(",{0}_ice_load_N,{0}_Fx_N,{0}_Fy_N,{0}_Fz_N,{0}_Mx_Nm,{0}_My_Nm,"
                      "{0}_Mz_Nm,{0}_contacts",
                      n));
    }
    head.append(",broken_bonds\n");
    std::fputs(head.c_str(), forces_);
    std::fputs(breaks_csv_header, breaks_);
  }
}

void Run::write_forces_row() {
  std::string row = fmt::format("{:.{}f}", sim().time(), time_decimals_);
  for (std::size_t k = 0; k < sim().structures.size(); ++k) {
    const Structure& c = sim().structures[k];
    row.append(fmt::format(",{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{}", ice_load(k),
                           c.force.x, c.force.y, c.force.z, c.moment.x, c.moment.y, c.moment.z,
                           c.contacts));
  }
  row.append(fmt::format(",{}\n", sim().breaks.size()));
  std::fputs(row.c_str(), forces_);
}

void Run::write_new_breaks() {
  write_break_rows(breaks_, sim().breaks, st_.breaks_written);
  st_.breaks_written = sim().breaks.size();
}

void Run::write_snapshot() {
  const std::string name = fmt::format("snapshots/snapshot_{:06d}.vtp", st_.snapshots.size());
  write_vtp(out_ / name, sim());
  st_.snapshots.push_back({sim().time(), name});
  write_pvd(out_ / "snapshots.pvd", st_.snapshots);
}

void Run::checkpoint() {
  // the CSV files reach the disk before the checkpoint that records their lengths
  std::fflush(forces_);
  std::fflush(breaks_);
  ::fsync(fileno(forces_));
  ::fsync(fileno(breaks_));
  st_.forces_bytes = static_cast<std::uint64_t>(std::ftell(forces_));
  st_.breaks_bytes = static_cast<std::uint64_t>(std::ftell(breaks_));
  RunState saved = st_;
  saved.wall_before +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  save_checkpoint(out_ / "checkpoint.bin", sim(), saved.encode());
}

void Run::write_summary(const std::string& status, const std::string& message) {
  const double wall = st_.wall_before +
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  nlohmann::json j;
  j["icedem_version"] = icedem::version;
  j["scenario"] = "scenario.resolved.toml";
  j["title"] = s_.title;
  j["seed"] = s_.run.seed;
  j["status"] = status;
  if (!message.empty()) j["message"] = message;
  j["particles"] = sim().particles.size();
  j["layers"] = m_.sheet.layers;
  j["modelled_thickness_m"] = m_.modelled_thickness;
  j["bonds"] = sim().bonds.size();
  j["broken_bonds"] = sim().breaks.size();
  std::size_t tension = 0;
  for (const BondBreak& b : sim().breaks) tension += b.mode == BreakMode::tension ? 1 : 0;
  j["broken_in_tension"] = tension;
  j["broken_in_shear"] = sim().breaks.size() - tension;
  j["steps"] = sim().step_count();
  j["time_step_s"] = sim().dt();
  j["simulated_time_s"] = sim().time();
  j["wall_time_s"] = wall;
  j["threads"] = s_.run.threads > 0 ? s_.run.threads : omp_get_max_threads();
  j["particle_steps_per_s"] =
      wall > 0.0 ? static_cast<double>(sim().particles.size() * sim().step_count()) / wall : 0.0;
  nlohmann::json structures = nlohmann::json::array();
  for (std::size_t k = 0; k < sim().structures.size(); ++k) {
    structures.push_back({{"name", sim().structures[k].name},
                          {"max_ice_load_N", st_.max_load[k]},
                          {"drive_direction", {m_.drive[k].x, m_.drive[k].y, m_.drive[k].z}}});
  }
  j["structures"] = structures;
  // the largest ice load of any step; the analysis adds max_force_N, that of the sampled record
  if (!sim().structures.empty()) j["max_ice_load_every_step_N"] = st_.max_load[0];
  write_text_atomic(out_ / "summary.json", j.dump(2) + "\n");
}

void Run::progress(bool last) {
  const auto now = std::chrono::steady_clock::now();
  const double el = std::chrono::duration<double>(now - t0_).count();
  const double done = static_cast<double>(sim().step_count() - start_step_);
  const double left = static_cast<double>(total_steps_ - sim().step_count());
  const double eta = done > 0.0 ? el / done * left : NAN;
  std::string load;
  if (!sim().structures.empty()) load = fmt::format(", ice load {:.1f} N", ice_load(0));
  const std::string line = fmt::format(
      "t = {:.3f} s of {:.3g} s ({:.0f} %), ETA {}{}, bonds broken {}", sim().time(),
      s_.run.duration,
      100.0 * static_cast<double>(sim().step_count()) / static_cast<double>(total_steps_),
      duration_text(eta), load, sim().breaks.size());
  if (tty_) {
    std::cerr << "\r" << line << "   " << (last ? "\n" : "") << std::flush;
  } else {
    std::cerr << line << "\n";
  }
  last_progress_ = now;
}

int Run::execute() {
  const auto ckpt = out_ / "checkpoint.bin";
  if (resumed_) {
    st_ = RunState::decode(load_checkpoint(ckpt, sim()), ckpt.string());
    if (st_.scenario_hash != scenario_hash(s_)) {
      throw InputError((out_ / "scenario.resolved.toml").string(), 0, "",
                       "changed since the checkpoint was written (a resume may change only "
                       "run.duration, run.threads and output.progress_interval): start a new run "
                       "instead");
    }
    const double dt = sim().dt();
    if (o_.duration > 0.0 &&
        std::ceil(s_.run.duration / dt - 1e-9) < static_cast<double>(sim().step_count())) {
      throw InputError("", 0, "--duration",
                       fmt::format("the run is at t = {:.6g} s already: give a longer duration "
                                   "to extend it",
                                   sim().time()));
    }
    // a new --duration is part of the scenario from now on (written once the checkpoint loaded)
    if (o_.duration > 0.0) {
      write_text_atomic(out_ / "scenario.resolved.toml", resolved_toml(s_, icedem::version));
    }
  } else {
    st_.max_load.assign(sim().structures.size(), 0.0);
    st_.scenario_hash = scenario_hash(s_);
  }
  if (st_.max_load.size() != sim().structures.size()) {
    throw CheckpointError(ckpt.string() + ": made for another number of structures");
  }
  const double dt = sim().dt();
  time_decimals_ = std::clamp(static_cast<int>(std::ceil(-std::log10(dt))) + 1, 6, 12);
  total_steps_ = static_cast<std::uint64_t>(std::ceil(s_.run.duration / dt - 1e-9));
  start_step_ = sim().step_count();
  const std::uint64_t force_every = steps_per(s_.output.force_interval, dt);
  const std::uint64_t snap_every =
      s_.output.snapshot_interval > 0.0 ? steps_per(s_.output.snapshot_interval, dt) : 0;
  const std::uint64_t ckpt_every =
      s_.output.checkpoint_interval > 0.0 ? steps_per(s_.output.checkpoint_interval, dt) : 0;
  if (snap_every > 0) fs::create_directories(out_ / "snapshots");
  open_outputs();
  tty_ = isatty(STDERR_FILENO) != 0;
  t0_ = last_progress_ = std::chrono::steady_clock::now();

  if (!o_.quiet) {
    std::cerr << fmt::format("{}: {} particles, {} bonds, {} structure(s)\n", s_.file,
                             sim().particles.size(), sim().bonds.size(), sim().structures.size());
    thickness_note(m_, s_);
    if (s_.run.time_step > 0.0) {
      std::cerr << fmt::format("time step {:.4g} s (set; the automatic choice would be {:.4g} s)\n",
                               dt, m_.time_step.dt);
    } else {
      std::cerr << m_.time_step.describe() << "\n";
    }
    if (resumed_ && sim().step_count() >= total_steps_) {
      std::cerr << fmt::format(
          "the run is complete at t = {:.4f} s; give --duration to extend it\n", sim().time());
    } else if (resumed_) {
      std::cerr << fmt::format("resuming at t = {:.4f} s (step {})\n", sim().time(),
                               sim().step_count());
    }
  }
  if (!resumed_) {
    write_forces_row();
    if (snap_every > 0) write_snapshot();
  }

  stop_signal = 0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const auto restore = [] {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  };
  const double progress_every = s_.output.progress_interval;
  try {
    while (sim().step_count() < total_steps_) {
      sim().step();
      const std::uint64_t step = sim().step_count();
      for (std::size_t k = 0; k < st_.max_load.size(); ++k) {
        st_.max_load[k] = std::max(st_.max_load[k], ice_load(k));
      }
      if (sim().breaks.size() > st_.breaks_written) write_new_breaks();
      if (step % force_every == 0 || step == total_steps_) write_forces_row();
      if (snap_every > 0 && (step % snap_every == 0 || step == total_steps_)) write_snapshot();
      if (ckpt_every > 0 && step % ckpt_every == 0) checkpoint();
      if (stop_signal != 0) {
        const int sig = stop_signal;
        checkpoint();
        std::fflush(forces_);
        std::fclose(forces_);
        std::fclose(breaks_);
        const std::string msg = fmt::format(
            "stopped by signal {} at t = {:.4f} s (step {}); continue with: icedem run --resume "
            "--out {}",
            sig, sim().time(), step, out_.string());
        write_summary("interrupted", msg);
        restore();
        if (!o_.quiet && tty_) std::cerr << "\n";
        std::cerr << "icedem: " << msg << "\n";
        return 128 + sig;
      }
      if (!o_.quiet &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - last_progress_)
                  .count() >= progress_every) {
        progress(false);
      }
    }
  } catch (const NonFiniteState& e) {
    // keep everything written so far and the last checkpoint (the state now is not finite)
    std::fflush(forces_);
    std::fclose(forces_);
    std::fclose(breaks_);
    write_summary("failed", e.what());
    restore();
    if (!o_.quiet && tty_) std::cerr << "\n";
    std::cerr << "icedem: error: " << e.what() << "\n";
    return exit_failed;
  }
  restore();
  if (!o_.quiet) progress(true);
  checkpoint();  // lets a later `--resume --duration LONGER` extend the run
  std::fclose(forces_);
  std::fclose(breaks_);
  write_summary("completed", "");
  if (!o_.quiet) {
    std::string loads;
    for (std::size_t k = 0; k < st_.max_load.size(); ++k) {
      loads.append(
          fmt::format("; max ice load on {} {:.1f} N", sim().structures[k].name, st_.max_load[k]));
    }
    std::cout << fmt::format("{}: {} particles, {} bonds, {} broken{}; results in {}\n", s_.file,
                             sim().particles.size(), sim().bonds.size(), sim().breaks.size(), loads,
                             out_.string());
  }
  if (!sim().structures.empty()) run_analysis(out_.string(), s_, o_.quiet);
  return 0;
}

std::vector<Override> overrides_of(const RunOpts& o) {
  std::vector<Override> out;
  for (const std::string& s : o.sets) out.push_back(parse_override(s));
  if (!(o.duration >= 0.0 && std::isfinite(o.duration))) {
    throw InputError("", 0, "--duration", "must be a positive number of seconds");
  }
  if (o.duration > 0.0) out.push_back({"run.duration", fmt::format("{}", o.duration)});
  if (o.threads >= 0) out.push_back({"run.threads", std::to_string(o.threads)});
  return out;
}

int run_scenario(const RunOpts& o) {
  if (o.resume) {
    if (o.out.empty()) throw InputError("", 0, "--resume", "needs --out DIR, the run to continue");
    if (!o.sets.empty()) {
      throw InputError("", 0, "--set",
                       "cannot change a scenario on --resume (only --duration and --threads)");
    }
    const fs::path out = o.out;
    const fs::path resolved = out / "scenario.resolved.toml";
    if (!fs::exists(out / "checkpoint.bin") || !fs::exists(resolved)) {
      throw InputError("", 0, "--resume",
                       fmt::format("'{}' holds no checkpoint of a run to continue", out.string()));
    }
    Scenario s = load_scenario(resolved.string(), overrides_of(o));
    if (!o.scenario.empty()) {
      std::cerr << fmt::format("icedem: note: resuming from {}; {} is not read again\n",
                               resolved.string(), o.scenario);
    }
    Model m = build_model(s);
    Run run(o, std::move(s), std::move(m), out, true);
    return run.execute();
  }
  if (o.scenario.empty()) throw InputError("", 0, "SCENARIO", "give a scenario file to run");
  Scenario s = load_scenario(o.scenario, overrides_of(o));
  const fs::path out =
      o.out.empty() ? fs::path(fs::path(o.scenario).stem().string() + "-out") : fs::path(o.out);
  const bool bending = s.kind == ScenarioKind::three_point_bending;
  // before touching the folder: bad geometry changes nothing
  Model m = bending ? Model{} : build_model(s);
  if (bending) check_bending_spec(s);
  prepare_output_folder(out, o.force, output_names, "a previous run's output");
  fs::create_directories(out);
  write_text_atomic(out / "scenario.resolved.toml", resolved_toml(s, icedem::version));
  if (bending) return run_bending_scenario(s, out.string(), o.quiet);
  Run run(o, std::move(s), std::move(m), out, false);
  return run.execute();
}

int check_scenario(const RunOpts& o) {
  const Scenario s = load_scenario(o.scenario, overrides_of(o));
  if (s.kind == ScenarioKind::three_point_bending) return check_bending_scenario(s);
  const Model m = build_model(s);
  const TimeStepEstimate& est = m.time_step;
  std::cout << resolved_toml(s, icedem::version);
  thickness_note(m, s);
  const double dt = m.sim->dt();
  const double steps = std::ceil(s.run.duration / dt - 1e-9);
  std::cout << fmt::format(
      "# model: {} particles ({} columns x {} rows x {} layers, {:.4g} m thick), {} bonds, {} "
      "structure(s)\n"
      "# {}; {:.0f} steps, {:.3g} particle-steps\n",
      m.sim->particles.size(), m.sheet.columns, m.sheet.rows, m.sheet.layers, m.modelled_thickness,
      m.sim->bonds.size(), m.sim->structures.size(),
      s.run.time_step > 0.0 ? fmt::format("time step {:.4g} s (set)", dt) : est.describe(), steps,
      steps * static_cast<double>(m.sim->particles.size()));
  return 0;
}

struct AnalyzeOpts {
  std::string dir, reference;
  std::vector<std::string> sets;
};

int analyze_run(const AnalyzeOpts& o) {
  const fs::path resolved = fs::path(o.dir) / "scenario.resolved.toml";
  if (!fs::exists(resolved)) {
    throw InputError("", 0, "DIR",
                     fmt::format("'{}' holds no run (no {})", o.dir, resolved.filename().string()));
  }
  std::vector<Override> overrides;
  for (const std::string& text : o.sets) {
    Override ov = parse_override(text);
    if (ov.key.rfind("analysis.", 0) != 0) {
      throw InputError("--set " + text, 0, ov.key,
                       "icedem analyze changes only analysis.* keys (the run is done)");
    }
    overrides.push_back(std::move(ov));
  }
  if (!o.reference.empty()) {
    overrides.push_back(
        {"analysis.reference", toml_string(fs::absolute(o.reference).lexically_normal().string())});
  }
  const Scenario s = load_scenario(resolved.string(), overrides);
  if (s.kind != ScenarioKind::ice_structure) {
    throw InputError("", 0, "DIR",
                     fmt::format("'{}' holds a three-point bending test (its results are in "
                                 "bending.json); icedem analyze reads ice-load records",
                                 o.dir));
  }
  const LoadAnalysis a = analyze_folder(o.dir, s);
  write_load_analysis(o.dir, a, s);
  std::cout << fmt::format(
      "{}: max {:.1f} N, {} peaks, mean peak {:.1f} N, median interval {:.3g} s, PSD maximum "
      "at {:.3g} Hz; results in {}\n",
      a.structure, a.max_force, a.stats.count, a.stats.mean, a.stats.median_interval,
      a.dominant_frequency, (fs::path(o.dir) / "analysis.json").string());
  return 0;
}

void add_common(CLI::App* cmd, RunOpts& o) {
  cmd->add_option("--set", o.sets, "Override a scenario value, KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);  // one KEY=VALUE per --set: the scenario may follow
  cmd->add_option("--duration", o.duration, "Simulated time [s] (overrides run.duration)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", o.threads, "OpenMP threads (0: all cores; overrides run.threads)")
      ->check(CLI::Range(0, 1024));
}

}  // namespace

void add_run_command(CLI::App& app, Action& run) {
  auto o = std::make_shared<RunOpts>();
  auto* cmd = app.add_subcommand("run", "Run a scenario file; results go to the output folder");
  cmd->add_option("SCENARIO", o->scenario, "Scenario file (TOML); not needed with --resume");
  cmd->add_option("--out", o->out, "Output folder (default: SCENARIO's name + '-out')");
  add_common(cmd, *o);
  cmd->add_flag("--force", o->force, "Replace an existing output folder of an earlier run");
  cmd->add_flag("--resume", o->resume, "Continue the run in --out from its last checkpoint");
  cmd->add_flag("--quiet", o->quiet, "No progress output");
  cmd->callback([o, &run] { run = [o] { return run_scenario(*o); }; });

  auto c = std::make_shared<RunOpts>();
  auto* chk =
      app.add_subcommand("check", "Validate a scenario and print it resolved; runs nothing");
  chk->add_option("SCENARIO", c->scenario, "Scenario file (TOML)")->required();
  add_common(chk, *c);
  chk->callback([c, &run] { run = [c] { return check_scenario(*c); }; });

  auto a = std::make_shared<AnalyzeOpts>();
  auto* an = app.add_subcommand("analyze", "Analyse the ice-load record of a run folder");
  an->add_option("DIR", a->dir, "Output folder of a run")->required();
  an->add_option("--set", a->sets, "Change an analysis choice, analysis.KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  an->add_option("--reference", a->reference,
                 "Figures of a measured record to compare with (TOML, [measured] max_force_N, "
                 "mean_peak_force_N)");
  an->callback([a, &run] { run = [a] { return analyze_run(*a); }; });
}

}  // namespace icedem::cli
