#include "icedem/run/ice_run.hpp"

#include "icedem/engine/decomposition.hpp"

#include "icedem/core/memory.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <system_error>
#include <utility>

#include "icedem/generate/bonding.hpp"
#include "icedem/io/atomic_file.hpp"
#include "icedem/io/checkpoint.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/io/output_folder.hpp"
#include "icedem/math/fnv.hpp"
#include "icedem/scenario/reader.hpp"
#include "icedem/version.hpp"

namespace icedem {

namespace fs = std::filesystem;

std::uint64_t scenario_hash(Scenario s) {
  s.run.duration = 1.0;
  s.run.threads = 0;
  s.output.progress_interval = 1.0;
  s.source.clear();
  s.bond.derived.reset();  // a resumed run reads the resolved file, which holds the strength itself
  for (StructureScenario& st : s.structures) st.shift_drawn_from = 0.0;  // and the shifted start
  Fnv1a h;
  h.text(resolved_toml(s, ""));
  return h.h;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

namespace {

std::uint64_t steps_per(double interval, double dt) {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval / dt)));
}

// Throws FileWriteError for `file` (open as f) when a write to it has failed: a record cut
// short by a full disk stops the run with the file named, not silently.
void check_written(std::FILE* f, const fs::path& file, int rc) {
  if (rc < 0 || std::ferror(f) != 0) {
    const int err = errno;
    throw FileWriteError(file, err != 0 ? std::strerror(err) : "write error");
  }
}

}  // namespace

const std::set<std::string>& run_output_names() {
  static const std::set<std::string> names{"scenario.resolved.toml",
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
                                           "breaking.csv",
                                           "analysis.json",
                                           "report",
                                           "bending.csv",
                                           "bending.json"};
  return names;
}

void prepare_run_folder(const fs::path& out, bool force, const Scenario& s) {
  prepare_output_folder(out, force, run_output_names(), "a previous run's output");
  fs::create_directories(out);
  write_text_atomic(out / "scenario.resolved.toml", resolved_toml(s, icedem::version));
}

double ice_load(const Simulation& sim, const Model& m, std::size_t k) {
  return 0.0 - dot(sim.structures[k].force, m.drive[k]);  // 0.0 - : no "-0" in the output
}

std::string duration_text(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 90.0) return fmt::format("{:.0f} s", s);
  if (s < 5400.0)
    return fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60.0), std::fmod(s, 60.0));
  return fmt::format("{:.0f} h {:02.0f} min", std::floor(s / 3600.0), std::fmod(s / 60.0, 60.0));
}

std::string progress_line(const RunProgress& p) {
  std::string load;
  if (p.ice_load) load = fmt::format(", ice load {:.1f} N", *p.ice_load);
  return fmt::format("t = {:.3f} s of {:.3g} s ({:.0f} %), ETA {}{}, bonds broken {}", p.time,
                     p.duration, 100.0 * p.fraction, duration_text(p.eta), load, p.broken);
}

// ---------------------------------------------------------------------------------------------
// the run's state in a checkpoint

std::string IceRun::State::encode() const {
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
  put(static_cast<std::uint64_t>(interval.size()));
  for (const LoadInterval& l : interval) {
    put(l.sum);
    put(l.peak);
    put(l.steps);
  }
  return s;
}

IceRun::State IceRun::State::decode(const std::string& bytes, const std::string& file) {
  State r;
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
  get(n);
  if (n != r.max_load.size()) throw CheckpointError(file + ": run state is inconsistent");
  r.interval.resize(n);
  for (LoadInterval& l : r.interval) {
    get(l.sum);
    get(l.peak);
    get(l.steps);
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// starting and resuming

IceRun::IceRun(Scenario s, Model m, fs::path out, bool resumed)
    : scenario_(std::move(s)), model_(std::move(m)), out_(std::move(out)), resumed_(resumed) {}

IceRun::IceRun(IceRun&& o) noexcept
    : scenario_(std::move(o.scenario_)),
      model_(std::move(o.model_)),
      out_(std::move(o.out_)),
      resumed_(o.resumed_),
      state_(std::move(o.state_)),
      forces_(std::exchange(o.forces_, nullptr)),
      breaks_(std::exchange(o.breaks_, nullptr)),
      total_steps_(o.total_steps_),
      start_step_(o.start_step_),
      force_every_(o.force_every_),
      snapshot_every_(o.snapshot_every_),
      checkpoint_every_(o.checkpoint_every_),
      time_decimals_(o.time_decimals_),
      t0_(o.t0_),
      profile_(o.profile_),
      output_seconds_(o.output_seconds_),
      loads_(std::move(o.loads_)),
      dist_(std::move(o.dist_)),
      writer_(o.writer_) {}

IceRun::~IceRun() { close_records(); }

IceRun IceRun::start(Scenario s, const fs::path& out, bool force, const ModelCheck& check) {
  Model m = build_model(s);  // before touching the folder: bad geometry changes nothing
  if (check) check(*m.sim);
  prepare_run_folder(out, force, s);
  IceRun run(std::move(s), std::move(m), out, false);
  run.state_.max_load.assign(run.sim().structures.size(), 0.0);
  run.state_.interval.assign(run.sim().structures.size(), LoadInterval{});
  run.state_.scenario_hash = scenario_hash(run.scenario_);
  run.set_cadence();
  run.open_records();
  return run;
}

Scenario IceRun::resumed_scenario(const fs::path& out, const std::vector<Override>& overrides) {
  const fs::path resolved = out / "scenario.resolved.toml";
  if (!fs::exists(out / "checkpoint.bin") || !fs::exists(resolved)) {
    throw InputError("", 0, "--resume",
                     fmt::format("'{}' holds no checkpoint of a run to continue", out.string()));
  }
  return load_scenario(resolved.string(), overrides);
}

namespace {

InputError resolved_changed(const fs::path& out) {
  return {(out / "scenario.resolved.toml").string(), 0, "",
          "changed since the checkpoint was written (a resume may change only run.duration, "
          "run.threads and output.progress_interval): start a new run instead"};
}

// The files the analysis of a run writes (analysis/load_analysis): stale once the run goes on.
constexpr const char* analysis_files[] = {"peaks.csv", "psd.csv", "load.csv", "breaking.csv",
                                          "analysis.json"};

}  // namespace

IceRun IceRun::resume(Scenario s, const fs::path& out, bool new_duration, const ModelCheck& check) {
  Model m = build_model(s);
  IceRun run(std::move(s), std::move(m), out, true);
  const fs::path ckpt = out / "checkpoint.bin";
  run.state_ = State::decode(load_checkpoint(ckpt, run.simulation()), ckpt.string());
  if (run.state_.scenario_hash != scenario_hash(run.scenario_)) throw resolved_changed(out);
  const double dt = run.sim().dt();
  if (new_duration && std::ceil(run.scenario_.run.duration / dt - 1e-9) <
                          static_cast<double>(run.sim().step_count())) {
    throw InputError("", 0, "--duration",
                     fmt::format("the run is at t = {:.6g} s already: give a longer duration "
                                 "to extend it",
                                 run.sim().time()));
  }
  if (run.state_.max_load.size() != run.sim().structures.size()) {
    throw CheckpointError(ckpt.string() + ": made for another number of structures");
  }
  run.set_cadence();
  run.check_records();  // a refused resume changes nothing in the folder
  if (check) check(run.sim());
  if (run.sim().step_count() < run.total_steps_) {
    // the run goes on: the status first, then the files it describes change
    for (const char* name : analysis_files) fs::remove(out / name);
    run.t0_ = std::chrono::steady_clock::now();
    run.write_summary(
        "running", fmt::format("resumed at t = {:.4f} s (step {}) toward {:g} s", run.sim().time(),
                               run.sim().step_count(), run.scenario_.run.duration));
  }
  // a new duration is part of the scenario from now on (written once the checkpoint loaded)
  if (new_duration) {
    write_text_atomic(out / "scenario.resolved.toml",
                      resolved_toml(run.scenario_, icedem::version));
  }
  run.open_records();
  return run;
}

IceRun IceRun::follow(Scenario s, const fs::path& out, bool resumed) {
  Model m = build_model(s);
  IceRun run(std::move(s), std::move(m), out, resumed);
  run.writer_ = false;
  if (resumed) {
    const fs::path ckpt = out / "checkpoint.bin";
    run.state_ = State::decode(load_checkpoint(ckpt, run.simulation()), ckpt.string());
  } else {
    run.state_.max_load.assign(run.sim().structures.size(), 0.0);
    run.state_.interval.assign(run.sim().structures.size(), LoadInterval{});
    run.state_.scenario_hash = scenario_hash(run.scenario_);
  }
  run.set_cadence();
  return run;
}

void IceRun::decompose(Communicator& comm) {
  dist_ = std::make_unique<DistributedSimulation>(sim(), comm);
}

void IceRun::advance() {
  if (dist_) {
    dist_->step();
    dist_->update_whole(simulation());
  } else {
    simulation().step();
  }
}

void IceRun::verify_completed(const fs::path& out) {
  Scenario s = resumed_scenario(out, {});
  Model m = build_model(s);
  const fs::path ckpt = out / "checkpoint.bin";
  const State st = State::decode(load_checkpoint(ckpt, *m.sim), ckpt.string());
  if (st.scenario_hash != scenario_hash(s)) throw resolved_changed(out);
  const auto total = static_cast<std::uint64_t>(std::ceil(s.run.duration / m.sim->dt() - 1e-9));
  if (m.sim->step_count() < total) {
    throw CheckpointError(
        fmt::format("{}: holds the state at t = {:.6g} s, before the run's end "
                    "at {:g} s, although summary.json says it completed",
                    ckpt.string(), m.sim->time(), s.run.duration));
  }
  for (const auto& [name, bytes] :
       {std::pair{"forces.csv", st.forces_bytes}, {"breaks.csv", st.breaks_bytes}}) {
    const fs::path path = out / name;
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) throw InputError(path.string(), 0, "", "missing: the completed run wrote it");
    if (size != bytes) {
      throw InputError(path.string(), 0, "",
                       fmt::format("{} bytes where the completed run wrote {}: it was cut or "
                                   "edited",
                                   size, bytes));
    }
  }
}

void IceRun::set_cadence() {
  const double dt = sim().dt();
  const OutputScenario& o = scenario_.output;
  time_decimals_ = std::clamp(static_cast<int>(std::ceil(-std::log10(dt))) + 1, 6, 12);
  total_steps_ = static_cast<std::uint64_t>(std::ceil(scenario_.run.duration / dt - 1e-9));
  start_step_ = sim().step_count();
  force_every_ = steps_per(o.force_interval, dt);
  snapshot_every_ = o.snapshot_interval > 0.0 ? steps_per(o.snapshot_interval, dt) : 0;
  checkpoint_every_ = o.checkpoint_interval > 0.0 ? steps_per(o.checkpoint_interval, dt) : 0;
  loads_.resize(sim().structures.size());
}

// ---------------------------------------------------------------------------------------------
// the records

void IceRun::check_records() const {
  for (const auto& [name, bytes] :
       {std::pair{"forces.csv", state_.forces_bytes}, {"breaks.csv", state_.breaks_bytes}}) {
    const fs::path path = out_ / name;
    if (!fs::exists(path) || fs::file_size(path) < bytes) {
      throw InputError(path.string(), 0, "",
                       fmt::format("shorter than the {} bytes it had at the checkpoint: it was "
                                   "cut or edited, so the run cannot be continued",
                                   bytes));
    }
  }
}

void IceRun::open_records() {
  const fs::path fp = out_ / "forces.csv", bp = out_ / "breaks.csv";
  if (snapshot_every_ > 0) fs::create_directories(out_ / "snapshots");
  if (resumed_) {
    check_records();
    // drop whatever was written after the checkpoint: the resumed run writes it again
    fs::resize_file(fp, state_.forces_bytes);
    fs::resize_file(bp, state_.breaks_bytes);
  }
  forces_ = std::fopen(fp.c_str(), resumed_ ? "ab" : "wb");
  breaks_ = std::fopen(bp.c_str(), resumed_ ? "ab" : "wb");
  if (forces_ == nullptr || breaks_ == nullptr) {
    close_records();
    throw std::runtime_error(fmt::format("cannot write into '{}'", out_.string()));
  }
  if (!resumed_) {
    std::vector<std::string> names;
    std::vector<bool> mounted;
    for (const Structure& c : sim().structures) {
      names.push_back(c.name);
      mounted.push_back(c.mount.active());
    }
    errno = 0;
    check_written(forces_, fp, std::fputs(forces_csv_header(names, mounted).c_str(), forces_));
    check_written(breaks_, bp, std::fputs(breaks_csv_header, breaks_));
  }
}

void IceRun::close_records() {
  if (forces_ != nullptr) std::fclose(std::exchange(forces_, nullptr));
  if (breaks_ != nullptr) std::fclose(std::exchange(breaks_, nullptr));
}

void IceRun::flush_records() {
  if (!writer_) return;
  for (const auto& [f, name] : {std::pair{forces_, "forces.csv"}, {breaks_, "breaks.csv"}}) {
    errno = 0;
    check_written(f, out_ / name, std::fflush(f) == 0 && ::fsync(fileno(f)) == 0 ? 0 : -1);
  }
}

void IceRun::write_forces_row() {
  for (std::size_t k = 0; k < loads_.size(); ++k) {
    const Structure& c = sim().structures[k];
    const double now = ice_load(k);
    LoadInterval& l = state_.interval[k];
    loads_[k] = {now,        l.mean(now),      l.max(now), c.force,   c.moment,
                 c.contacts, c.mount.active(), c.mount.u,  c.mount.v, c.mount.a};
    l = LoadInterval{};
  }
  if (!writer_) return;
  errno = 0;
  check_written(
      forces_, out_ / "forces.csv",
      std::fputs(forces_csv_row(sim().time(), time_decimals_, loads_, sim().breaks.size()).c_str(),
                 forces_));
}

void IceRun::write_new_breaks() {
  if (!writer_) {
    state_.breaks_written = sim().breaks.size();
    return;
  }
  errno = 0;
  try {
    write_break_rows(breaks_, sim().breaks, state_.breaks_written);
  } catch (const std::system_error& e) {  // fmt's print
    throw FileWriteError(out_ / "breaks.csv", e.code().message());
  }
  check_written(breaks_, out_ / "breaks.csv", 0);
  state_.breaks_written = sim().breaks.size();
}

void IceRun::write_snapshot() {
  const std::string name = fmt::format("snapshots/snapshot_{:06d}.vtp", state_.snapshots.size());
  if (dist_) dist_->gather_into(simulation());
  if (!writer_) {
    state_.snapshots.push_back({sim().time(), name});
    return;
  }
  write_vtp(out_ / name, sim());
  state_.snapshots.push_back({sim().time(), name});
  write_pvd(out_ / "snapshots.pvd", state_.snapshots);
}

void IceRun::checkpoint() {
  if (dist_) dist_->gather_into(simulation());
  if (!writer_) return;
  // the CSV files reach the disk before the checkpoint that records their lengths
  flush_records();
  state_.forces_bytes = static_cast<std::uint64_t>(std::ftell(forces_));
  state_.breaks_bytes = static_cast<std::uint64_t>(std::ftell(breaks_));
  State saved = state_;
  saved.wall_before += seconds_since(t0_);
  save_checkpoint(out_ / "checkpoint.bin", sim(), saved.encode());
}

void IceRun::write_summary(const std::string& status, const std::string& message) {
  if (!writer_) return;
  const double wall = state_.wall_before + seconds_since(t0_);
  nlohmann::json j;
  j["icedem_version"] = icedem::version;
  j["scenario"] = "scenario.resolved.toml";
  j["title"] = scenario_.title;
  j["seed"] = scenario_.run.seed;
  j["status"] = status;
  if (!message.empty()) j["message"] = message;
  j["particles"] = sim().particles.size();
  j["layers"] = model_.sheet.layers;
  j["modelled_thickness_m"] = model_.modelled_thickness;
  {  // the rectangle the sheet's cells tile
    const auto [length, width] = sheet_extent(model_.sheet, scenario_.ice.particle_diameter);
    j["modelled_length_m"] = length;
    j["modelled_width_m"] = width;
  }
  // the sheet's plate rigidity and characteristic length where they are known (lattice theory or
  // measured), for the closed forms of the benchmarks (tools/benchmark_strength.py)
  if (model_.plate_rigidity) j["plate_rigidity_N_m"] = *model_.plate_rigidity;
  if (model_.characteristic_length) j["characteristic_length_m"] = *model_.characteristic_length;
  j["bonds"] = sim().bonds.size();
  const SheetStats stats = sheet_stats(model_.sheet, sim().bonds);
  j["packing"] = packing_name(scenario_.ice.packing);
  j["area_fraction"] = stats.area_fraction;
  j["coordination"] = stats.coordination;  // 2 x bonds within a layer / particles
  j["layer_bonds"] = stats.layer_bonds;
  j["broken_bonds"] = sim().breaks.size();
  std::size_t tension = 0;
  for (const BondBreak& b : sim().breaks) tension += b.mode == BreakMode::tension ? 1 : 0;
  j["broken_in_tension"] = tension;
  j["broken_in_shear"] = sim().breaks.size() - tension;
  {  // the bond strengths as drawn (bond.strength_distribution)
    const BondScenario& b = scenario_.bond;
    const StrengthSummary f = summarize_strengths(sim().bonds);
    nlohmann::json st;
    st["distribution"] = scenario_detail::name_of(b.strength_distribution,
                                                  scenario_detail::strength_distribution_names);
    if (b.weibull_modulus) st["weibull_modulus"] = *b.weibull_modulus;
    if (b.strength_cv) st["strength_cv"] = *b.strength_cv;
    st["tensile_strength_Pa"] = b.tensile_strength;
    st["shear_strength_Pa"] = b.shear_strength;
    st["factor_mean"] = f.mean;
    st["factor_min"] = f.min;
    st["factor_max"] = f.max;
    st["tensile_strength_mean_Pa"] = f.mean * b.tensile_strength;
    st["tensile_strength_min_Pa"] = f.min * b.tensile_strength;
    st["tensile_strength_max_Pa"] = f.max * b.tensile_strength;
    j["bond_strength"] = st;
  }
  j["steps"] = sim().step_count();
  j["time_step_s"] = sim().dt();
  j["simulated_time_s"] = sim().time();
  j["wall_time_s"] = wall;
  j["threads"] = scenario_.run.threads > 0 ? scenario_.run.threads : omp_get_max_threads();
  // which build made the results: its instruction set (fused multiply-adds) changes their last
  // bits, the thread count does not
  j["simd_lanes"] = Simulation::simd_lanes();
  j["particle_steps_per_s"] =
      wall > 0.0 ? static_cast<double>(sim().particles.size() * sim().step_count()) / wall : 0.0;
  nlohmann::json structures = nlohmann::json::array();
  for (std::size_t k = 0; k < sim().structures.size(); ++k) {
    const Vec3& d = model_.drive[k];
    structures.push_back({{"name", sim().structures[k].name},
                          {"max_ice_load_N", state_.max_load[k]},
                          {"drive_direction", {d.x, d.y, d.z}}});
  }
  j["structures"] = structures;
  // the largest ice load of any step; the analysis adds max_force_N, that of the sampled record
  if (!sim().structures.empty()) j["max_ice_load_every_step_N"] = state_.max_load[0];
  if (profile_) j["profile"] = profile();  // wall-clock times of this leg of the run
  j["memory"] = memory_json(sim());
  write_text_atomic(out_ / "summary.json", j.dump(2) + "\n");
}

RunProgress IceRun::progress_now(bool last) const {
  RunProgress p;
  const double done = static_cast<double>(sim().step_count() - start_step_);
  const double left = static_cast<double>(total_steps_ - sim().step_count());
  p.time = sim().time();
  p.duration = scenario_.run.duration;
  p.fraction = static_cast<double>(sim().step_count()) / static_cast<double>(total_steps_);
  p.eta = done > 0.0 ? seconds_since(t0_) / done * left : NAN;
  if (!sim().structures.empty()) p.ice_load = ice_load(0);
  p.broken = sim().breaks.size();
  p.last = last;
  return p;
}

std::string IceRun::start_text() const {
  const Scenario& s = scenario_;
  std::string out =
      fmt::format("{}: {} particles, {} bonds, {} structure(s)\n", s.file, sim().particles.size(),
                  sim().bonds.size(), sim().structures.size());
  out += thickness_note(model_, s);
  out += structure_shift_note(s, "");
  if (s.run.time_step > 0.0) {
    out += fmt::format("time step {:.4g} s (set; the automatic choice would be {:.4g} s)\n",
                       sim().dt(), model_.time_step.dt);
  } else {
    out += model_.time_step.describe() + "\n";
  }
  if (resumed_ && sim().step_count() >= total_steps_) {
    out += fmt::format("the run is complete at t = {:.4f} s; give --duration to extend it\n",
                       sim().time());
  } else if (resumed_) {
    out += fmt::format("resuming at t = {:.4f} s (step {})\n", sim().time(), sim().step_count());
  }
  return out;
}

std::string IceRun::result_line() const {
  std::string loads;
  for (std::size_t k = 0; k < state_.max_load.size(); ++k) {
    loads.append(
        fmt::format("; max ice load on {} {:.1f} N", sim().structures[k].name, state_.max_load[k]));
  }
  return fmt::format("{}: {} particles, {} bonds, {} broken{}; results in {}", scenario_.file,
                     sim().particles.size(), sim().bonds.size(), sim().breaks.size(), loads,
                     out_.string());
}

// ---------------------------------------------------------------------------------------------
// the stage profile

nlohmann::ordered_json stage_profile_json(const StageTimes& t, std::size_t particles,
                                          double output_seconds) {
  const double particle_steps = static_cast<double>(particles) * static_cast<double>(t.steps);
  const double total = t.total() + (std::isnan(output_seconds) ? 0.0 : output_seconds);
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  const auto add = [&](const char* name, double seconds) {
    stages[name] = {
        {"ns_per_particle_step", particle_steps > 0 ? seconds * 1e9 / particle_steps : 0.0},
        {"seconds", seconds},
        {"fraction", total > 0.0 ? seconds / total : 0.0}};
  };
  for (int k = 0; k < StageTimes::count; ++k) {
    add(StageTimes::name(k), t.seconds[static_cast<std::size_t>(k)]);
  }
  if (!std::isnan(output_seconds)) add("output", output_seconds);
  nlohmann::ordered_json j;
  j["steps"] = t.steps;
  j["particles"] = particles;
  j["seconds"] = total;
  j["ns_per_particle_step"] = particle_steps > 0 ? total * 1e9 / particle_steps : 0.0;
  j["stages"] = stages;
  return j;
}

std::string stage_profile_table(const nlohmann::ordered_json& profile) {
  std::string out =
      fmt::format("{:<12} {:>14} {:>9} {:>7}\n", "stage", "ns/particle-step", "seconds", "share");
  for (const auto& [name, st] : profile["stages"].items()) {
    out += fmt::format("{:<12} {:>14.2f} {:>9.2f} {:>6.1f}%\n", name,
                       st["ns_per_particle_step"].get<double>(), st["seconds"].get<double>(),
                       100.0 * st["fraction"].get<double>());
  }
  out += fmt::format("{:<12} {:>14.2f} {:>9.2f} {:>6.1f}%  ({} steps of {} particles)\n", "total",
                     profile["ns_per_particle_step"].get<double>(),
                     profile["seconds"].get<double>(), 100.0, profile["steps"].get<std::uint64_t>(),
                     profile["particles"].get<std::size_t>());
  return out;
}

nlohmann::ordered_json memory_json(const Simulation& sim) {
  const MemoryUse m = sim.memory_use();
  const std::size_t n = sim.particles.size(), nb = sim.bonds.size();
  nlohmann::ordered_json j;
  j["particles_bytes"] = m.particles;
  j["bonds_bytes"] = m.bonds;
  j["neighbors_bytes"] = m.neighbors;
  j["structures_bytes"] = m.structures;
  j["other_bytes"] = m.other;
  j["total_bytes"] = m.total();
  j["bytes_per_particle"] =
      n > 0 ? static_cast<double>(m.total() - m.bonds) / static_cast<double>(n) : 0.0;
  j["bytes_per_bond"] = nb > 0 ? static_cast<double>(m.bonds) / static_cast<double>(nb) : 0.0;
  j["peak_resident_bytes"] = peak_resident_bytes();
  return j;
}

void IceRun::enable_profile() {
  profile_ = true;
  simulation().profile = true;
}

nlohmann::ordered_json IceRun::profile() const {
  if (!profile_) return nullptr;
  return stage_profile_json(sim().stage_times, sim().particles.size(), output_seconds_);
}

// ---------------------------------------------------------------------------------------------
// the loop

RunOutcome IceRun::run(const Progress& progress, const StopCheck& stop) {
  if (writer_ && forces_ == nullptr) throw std::logic_error("IceRun::run: the run has ended");
  t0_ = std::chrono::steady_clock::now();
  auto last_progress = t0_;
  if (!resumed_) {
    write_forces_row();
    if (snapshot_every_ > 0) write_snapshot();
  }
  const double progress_every = scenario_.output.progress_interval;
  using clock = std::chrono::steady_clock;
  clock::time_point stepped;
  try {
    while (sim().step_count() < total_steps_) {
      if (profile_) {
        const clock::time_point before = clock::now();
        if (stepped != clock::time_point{}) {
          output_seconds_ += std::chrono::duration<double>(before - stepped).count();
        }
        advance();
        stepped = clock::now();
      } else {
        advance();
      }
      const std::uint64_t step = sim().step_count();
      for (std::size_t k = 0; k < state_.max_load.size(); ++k) {
        const double load = ice_load(k);
        state_.max_load[k] = std::max(state_.max_load[k], load);
        state_.interval[k].add(load);
      }
      if (sim().breaks.size() > state_.breaks_written) write_new_breaks();
      if (step % force_every_ == 0 || step == total_steps_) write_forces_row();
      if (snapshot_every_ > 0 && (step % snapshot_every_ == 0 || step == total_steps_)) {
        write_snapshot();
      }
      if (checkpoint_every_ > 0 && step % checkpoint_every_ == 0) checkpoint();
      int sig = stop ? stop() : 0;
      // over ranks: every rank stops at the step where any was asked to
      if (dist_) sig = dist_->agree_stop(sig);
      if (sig != 0) {
        checkpoint();
        close_records();
        // sig < 0: asked to stop by its caller, not by a signal (an ensemble whose other run
        // could not write a file)
        RunOutcome out{RunStatus::interrupted, sig,
                       fmt::format("stopped {}at t = {:.4f} s (step {}); continue with: icedem "
                                   "run --resume --out {}",
                                   sig > 0 ? fmt::format("by signal {} ", sig) : "", sim().time(),
                                   step, out_.string())};
        write_summary("interrupted", out.message);
        return out;
      }
      if (progress) {
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last_progress).count() >= progress_every) {
          progress(progress_now(false));
          last_progress = now;
        }
      }
    }
  } catch (const NonFiniteState& e) {
    // keep everything written so far and the last checkpoint (the state now is not finite)
    flush_records();
    close_records();
    write_summary("failed", e.what());
    return {RunStatus::failed, 0, e.what()};
  }
  if (progress) progress(progress_now(true));
  checkpoint();  // lets a later resume with a longer duration extend the run
  close_records();
  write_summary("completed", "");
  return {};
}

}  // namespace icedem
