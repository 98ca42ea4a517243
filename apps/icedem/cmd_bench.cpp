// `icedem bench`: times the bonded-sheet workload and prints one JSON object.

#include <fmt/format.h>
#include <chrono>
#include <iostream>

#include <nlohmann/json.hpp>
#include <thread>

#include "commands.hpp"
#include "icedem/core/parallel.hpp"
#include "icedem/generate/bench_sheet.hpp"
#include "icedem/run/ice_run.hpp"
#include "icedem/version.hpp"

namespace icedem::cli {

void add_bench_command(CLI::App& app, Action& run) {
  auto* cmd = app.add_subcommand(
      "bench", "Time the bonded-sheet workload (the peers' workload) and print JSON on stdout");
  struct Opts {
    int nx = 200, ny = 200, steps = 1000, threads = 0, warmup = 20;
    std::uint64_t seed = 12345;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--nx", o->nx, "Particles along x")
      ->check(CLI::Range(3, 100000))
      ->capture_default_str();
  cmd->add_option("--ny", o->ny, "Particles along y")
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
  cmd->add_option("--seed", o->seed, "Seed of the initial velocities")->capture_default_str();
  cmd->callback([o, &run] {
    run = [o] {
      BenchSheetSpec spec{o->nx, o->ny, o->seed, o->threads};
      auto sim = make_bench_sheet(spec);
      for (int s = 0; s < o->warmup; ++s) sim->step();
      const auto builds0 = sim->neighbors.builds();
      sim->profile = true;  // 14 clock reads a step: well under 0.1 % of a step of this sheet
      const auto t0 = std::chrono::steady_clock::now();
      for (int s = 0; s < o->steps; ++s) sim->step();
      const auto t1 = std::chrono::steady_clock::now();
      const double sec = std::chrono::duration<double>(t1 - t0).count();
      const double n = static_cast<double>(sim->particles.size());
      nlohmann::ordered_json j;
      j["version"] = icedem::version;
      j["workload"] = "bonded_sheet";
      j["particles"] = sim->particles.size();
      j["bonds"] = sim->bonds.size();
      j["intact_bonds"] = sim->bonds.intact_count();
      j["contact_pairs"] = sim->neighbors.size();
      j["steps"] = o->steps;
      j["warmup_steps"] = o->warmup;
      j["threads"] = team_size(o->threads);
      j["cores"] = std::thread::hardware_concurrency();
      j["time_step_s"] = sim->dt();
      j["neighbor_rebuilds"] = sim->neighbors.builds() - builds0;
      j["seconds"] = sec;
      j["particle_steps_per_s"] = n * o->steps / sec;
      j["state_hash"] = fmt::format("{:016x}", sim->state_hash());
      j["profile"] = stage_profile_json(sim->stage_times, sim->particles.size());
      j["memory"] = memory_json(*sim);
      std::cout << j.dump() << "\n";
      return 0;
    };
  });
}

}  // namespace icedem::cli
