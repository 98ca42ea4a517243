// `icedem bench`: times a workload and prints one JSON object. bonded_sheet: the peers' workload,
// a square bonded sheet with random velocities; cone: the shortened HSVA test 1010 case continued
// from a state in mid-breaking (contacts, breaks, water and the cone all count).

#include <fmt/format.h>
#include <chrono>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>
#include <thread>

#include "commands.hpp"
#include "icedem/core/memory.hpp"
#include "icedem/core/parallel.hpp"
#include "icedem/engine/decomposition.hpp"
#include "icedem/generate/bench_sheet.hpp"
#include "icedem/io/checkpoint.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/run/builtin_files.hpp"
#include "icedem/run/ice_run.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/version.hpp"
#include "mpi_world.hpp"

namespace icedem::cli {
namespace {

struct BenchOpts {
  std::string workload = "bonded_sheet";
  int nx = 200, ny = 200, steps = 1000, threads = 0, warmup = 20;
  std::uint64_t seed = 12345;
  std::string state;        // cone: the mid-breaking state's checkpoint ("": made, not kept)
  double start_time = 2.0;  // cone: simulated time of the state [s]
};

// The figures both workloads report, after `steps` timed steps that took `sec`.
nlohmann::ordered_json timing_json(const Simulation& sim, const BenchOpts& o, double sec,
                                   std::uint64_t rebuilds) {
  const double n = static_cast<double>(sim.particles.size());
  nlohmann::ordered_json j;
  j["version"] = icedem::version;
  j["workload"] = o.workload;
  j["particles"] = sim.particles.size();
  j["bonds"] = sim.bonds.size();
  j["intact_bonds"] = sim.bonds.intact_count();
  j["contact_pairs"] = sim.neighbors.size();
  j["steps"] = o.steps;
  j["warmup_steps"] = o.warmup;
  j["threads"] = team_size(o.threads);
  j["cores"] = std::thread::hardware_concurrency();
  j["simd_lanes"] = Simulation::simd_lanes();  // doubles per SIMD batch of this build
  j["time_step_s"] = sim.dt();
  j["neighbor_rebuilds"] = rebuilds;
  j["seconds"] = sec;
  j["particle_steps_per_s"] = n * o.steps / sec;
  j["state_hash"] = fmt::format("{:016x}", sim.state_hash());
  j["profile"] = stage_profile_json(sim.stage_times, sim.particles.size());
  j["memory"] = memory_json(sim);
  return j;
}

// Times o.steps steps of `sim` after o.warmup untimed ones; returns seconds and rebuilds.
std::pair<double, std::uint64_t> time_steps(Simulation& sim, const BenchOpts& o) {
  for (int s = 0; s < o.warmup; ++s) sim.step();
  const auto builds0 = sim.neighbors.builds();
  sim.profile = true;  // 14 clock reads a step: well under 0.1 % of a step of these sheets
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < o.steps; ++s) sim.step();
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {sec, sim.neighbors.builds() - builds0};
}

// Over several MPI ranks (mpirun -np N icedem bench ...): the same workload cut into slabs along
// x (engine/decomposition.hpp), o.warmup and o.steps steps of it; rank 0 prints the figures of
// timing_json that apply, with each rank's share and traffic. `extra` adds the workload's own.
int bench_decomposed(const Simulation& whole, const BenchOpts& o, nlohmann::ordered_json extra) {
  const auto comm = mpi_communicator();
  std::optional<DistributedSimulation> part;
  try {
    part.emplace(whole, *comm);
  } catch (const TooManyRanks& e) {  // every rank alike: no rank is left waiting
    throw InputError("", 0, "mpirun -np", e.what());
  }
  DistributedSimulation& d = *part;
  for (int s = 0; s < o.warmup; ++s) d.step();
  const Traffic before = d.traffic();
  const auto moves0 = d.redistributions();
  const std::size_t broken0 = d.breaks().size();
  mpi_barrier();
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < o.steps; ++s) d.step();
  mpi_barrier();
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Traffic& after = d.traffic();
  const double steps = o.steps;
  nlohmann::ordered_json mine;
  mine["rank"] = mpi_world().rank;
  mine["owned_particles"] = d.owned_count();
  mine["ghost_particles"] = d.local().particles.size() - d.owned_count();
  mine["bytes_sent_per_step"] = static_cast<double>(after.bytes - before.bytes) / steps;
  mine["messages_sent_per_step"] = static_cast<double>(after.messages - before.messages) / steps;
  mine["collectives_per_step"] =
      static_cast<double>(after.collectives - before.collectives) / steps;
  mine["part_bytes"] = d.local().memory_use().total();  // the rank's own stores
  mine["peak_resident_bytes"] = peak_resident_bytes();  // with the whole model it was cut from
  const std::uint64_t hash = d.state_hash();
  const std::size_t intact = d.intact_bonds(), pairs = d.contact_pairs();
  const std::vector<std::string> ranks = mpi_gather(mine.dump());
  if (mpi_world().rank != 0) return 0;
  const double n = static_cast<double>(d.global_particles());
  nlohmann::ordered_json j;
  j["version"] = icedem::version;
  j["workload"] = o.workload;
  j["particles"] = d.global_particles();
  j["bonds"] = d.global_bonds();
  j["intact_bonds"] = intact;
  j["contact_pairs"] = pairs;
  j["steps"] = o.steps;
  j["warmup_steps"] = o.warmup;
  j["mpi_ranks"] = mpi_world().size;
  j["threads"] = team_size(o.threads);
  j["cores"] = std::thread::hardware_concurrency();
  j["simd_lanes"] = Simulation::simd_lanes();
  j["time_step_s"] = d.dt();
  j["neighbor_rebuilds"] = d.redistributions() - moves0;
  j["seconds"] = sec;
  j["particle_steps_per_s"] = n * o.steps / sec;
  j["state_hash"] = fmt::format("{:016x}", hash);
  j["bonds_broken_while_timed"] = d.breaks().size() - broken0;
  for (auto& [key, value] : extra.items()) j[key] = value;
  j["ranks"] = nlohmann::ordered_json::array();
  for (const std::string& r : ranks) j["ranks"].push_back(nlohmann::ordered_json::parse(r));
  std::cout << j.dump() << "\n";
  return 0;
}

int bench_sheet(const BenchOpts& o) {
  BenchSheetSpec spec{o.nx, o.ny, o.seed, o.threads};
  auto sim = make_bench_sheet(spec);
  if (mpi_world().size > 1) return bench_decomposed(*sim, o, {});
  const auto [sec, rebuilds] = time_steps(*sim, o);
  std::cout << timing_json(*sim, o, sec, rebuilds).dump() << "\n";
  return 0;
}

// The shortened HSVA case (tools/hsva-short.sh: 3 m x 2.5 m) of the built-in
// scenarios/hsva-1010.toml, without its reference file (no analysis is made).
Scenario cone_scenario() {
  const std::vector<Override> sets =
      parse_overrides({"ice.length=3", "ice.width=2.5", "analysis.reference=\"\""});
  return parse_scenario(std::string(hsva_scenario_text), "scenarios/hsva-1010.toml (built in)",
                        sets);
}

int bench_cone(const BenchOpts& o) {
  const Scenario s = cone_scenario();
  Model m = build_model(s, o.threads);
  Simulation& sim = *m.sim;
  const std::filesystem::path state = o.state;
  // the state is the one after this many steps of the case's own time step
  const auto state_steps = static_cast<std::uint64_t>(std::llround(o.start_time / sim.dt()));
  bool made = false;
  double making_s = 0.0;
  if (!o.state.empty() && std::filesystem::is_directory(state)) {
    throw InputError("", 0, "--state",
                     fmt::format("'{}' is a folder: give the name of a checkpoint file (made "
                                 "there if it does not exist)",
                                 o.state));
  }
  // over several ranks every rank reads the state (one process makes it); without --state every
  // rank makes it alike
  const bool ranks = mpi_world().size > 1;
  if (ranks && !o.state.empty() && !std::filesystem::exists(state)) {
    throw InputError("", 0, "--state",
                     fmt::format("'{}' does not exist: over several ranks the state is read, "
                                 "not made; make it first with one process (icedem bench "
                                 "--workload cone --state {})",
                                 o.state, o.state));
  }
  if (!o.state.empty() && std::filesystem::exists(state)) {
    std::exception_ptr error;
    try {
      try {
        (void)load_checkpoint(state, sim);
      } catch (const CheckpointError& e) {
        throw InputError("", 0, "--state",
                         fmt::format("{} (delete it, and the state is made again)", e.what()));
      }
      if (sim.step_count() != state_steps) {
        throw InputError("", 0, "--state",
                         fmt::format("{} holds the state at t = {:g} s, not at --start-time {:g} "
                                     "s: delete it or give its time",
                                     o.state, sim.time(), o.start_time));
      }
    } catch (...) {
      error = std::current_exception();
    }
    // over ranks, a state one rank could not read stops them all (none is left waiting)
    if (ranks && mpi_max(error ? 1 : 0) != 0 && !error) throw OtherRankFailed{};
    if (error) std::rethrow_exception(error);
  } else {
    // a state that could not be kept should fail now, not after minutes of making it
    if (!o.state.empty()) {
      const std::filesystem::path dir = state.has_parent_path() ? state.parent_path() : ".";
      if (!std::filesystem::is_directory(dir)) {
        throw InputError("", 0, "--state",
                         fmt::format("{}: folder '{}' does not exist", o.state, dir.string()));
      }
    }
    // to the middle of the breaking: the cone meets the edge at once and breaks bonds from
    // about 0.1 s on; the analysis leaves out the first second
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t tenth = std::max<std::uint64_t>(1, state_steps / 10);
    for (std::uint64_t k = 0; k < state_steps; ++k) {
      sim.step();
      if ((k + 1) % tenth == 0) {
        std::cerr << fmt::format(
            "icedem bench: making the mid-breaking state: t = {:.2f} of {:g} s\n", sim.time(),
            o.start_time);
      }
    }
    making_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    made = true;
    if (!o.state.empty()) save_checkpoint(state, sim, "");
  }
  const auto broken = [&sim] { return sim.bonds.size() - sim.bonds.intact_count(); };
  const std::size_t broken0 = broken();
  if (ranks) {
    nlohmann::ordered_json extra;
    extra["scenario"] = "scenarios/hsva-1010.toml (built in), 3 m x 2.5 m (the shortened case)";
    extra["start_time_s"] = o.start_time;
    extra["broken_bonds_at_start"] = broken0;
    return bench_decomposed(sim, o, extra);
  }
  const auto [sec, rebuilds] = time_steps(sim, o);
  nlohmann::ordered_json j = timing_json(sim, o, sec, rebuilds);
  j["scenario"] = "scenarios/hsva-1010.toml (built in), 3 m x 2.5 m (the shortened case)";
  j["start_time_s"] = o.start_time;
  j["broken_bonds_at_start"] = broken0;
  j["bonds_broken_while_timed"] = broken() - broken0;
  j["state_file"] = o.state.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(o.state);
  j["state_made"] = made;
  if (made) j["state_making_seconds"] = making_s;
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, Action& run) {
  auto* cmd = app.add_subcommand(
      "bench",
      "Time a workload (bonded_sheet: the peers' workload; cone: the shortened HSVA case in "
      "mid-breaking) and print JSON on stdout");
  auto o = std::make_shared<BenchOpts>();
  cmd->add_option("--workload", o->workload,
                  "bonded_sheet: a square bonded sheet (--nx x --ny); cone: the shortened HSVA "
                  "1010 case continued from --start-time")
      ->check(CLI::IsMember({"bonded_sheet", "cone"}))
      ->capture_default_str();
  cmd->add_option("--nx", o->nx, "bonded_sheet: particles along x")
      ->check(CLI::Range(3, 100000))
      ->capture_default_str();
  cmd->add_option("--ny", o->ny, "bonded_sheet: particles along y")
      ->check(CLI::Range(3, 100000))
      ->capture_default_str();
  cmd->add_option("--steps", o->steps, "Timed steps")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "OpenMP threads (0: all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_option("--warmup", o->warmup, "Untimed steps before timing")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "bonded_sheet: seed of the initial velocities")
      ->capture_default_str();
  cmd->add_option("--state", o->state,
                  "cone: checkpoint of the mid-breaking state, read if it exists, else made "
                  "(minutes) and written there; without it the state is made each time");
  cmd->add_option("--start-time", o->start_time,
                  "cone: simulated time of the mid-breaking state [s]")
      ->check(number_in(0.0, 8.0))
      ->capture_default_str();
  cmd->callback([o, &run] {
    run = [o] { return o->workload == "cone" ? bench_cone(*o) : bench_sheet(*o); };
  });
}

}  // namespace icedem::cli
