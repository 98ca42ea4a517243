// `icedem demo`: a small self-contained run until scenario files exist: a bonded ice sheet
// floating in still water is broken by a narrow upward-breaking cone moving at 0.2 m/s; the cone's
// load history, the bond breaks and a summary are written to the output folder.
#include <fmt/format.h>
#include <fmt/os.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "icedem/build/bonding.hpp"
#include "icedem/build/sheet.hpp"
#include "icedem/core/simulation.hpp"
#include "icedem/core/timestep.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/models/damping.hpp"
#include "icedem/version.hpp"

namespace icedem::cli {

namespace {

struct DemoOpts {
  std::string out = "demo-out";
  double duration = 2.0;
  double time_step = 0.0;  // 0: automatic
  int threads = 0;
  bool force = false, quiet = false;
};

int run_demo(const DemoOpts& o) {
  namespace fs = std::filesystem;
  if (fs::exists(o.out) && !o.force) {
    throw InputError("", 0, "--out",
                     fmt::format("output folder '{}' exists; use --force to overwrite it", o.out));
  }
  fs::create_directories(o.out);

  constexpr double d = 0.032, e_particle = 0.3, e_wall = 0.3;
  SimulationParams prm;
  prm.contact = {2.5e6, 2.5e5, 0.2, damping_ratio_from_restitution(e_particle)};
  prm.bond = {2.5e6, 2.5e5, 0.16e6, 0.16e6, 0.2};
  prm.threads = o.threads;
  prm.water_enabled = true;  // fresh water, surface at z = 0
  Simulation sim(prm);
  SheetSpec sheet;
  sheet.length = 2.0;
  sheet.width = 1.2;
  sheet.thickness = d;
  sheet.diameter = d;
  sheet.origin = {0.0, -0.6 + 0.5 * d, 0.0};
  const SheetInfo info = make_sheet(sheet, sim.particles);
  bond_touching_pairs(sim.particles, sim.bonds, 1e-6 * d);
  // floating at its hydrostatic draft (26.5 mm of 32 mm for 920 in 1000 kg/m^3): starts at rest
  float_sheet(sim.particles, info.first, info.count, prm.water);
  // tank-like boundaries (physics-notes section 4): far edge held in x, side edges held in y,
  // vertical motion free everywhere
  apply_edge(sim.particles, info, d, Edge::x_max, EdgeCondition::roller);
  apply_edge(sim.particles, info, d, Edge::y_min, EdgeCondition::roller);
  apply_edge(sim.particles, info, d, Edge::y_max, EdgeCondition::roller);
  Structure cone{"cone",
                 Revolved::cone(0.61, 60.0, 0.25, 0.45, 0.0),
                 {-0.33, 0.0, 0.0},
                 {0.2, 0.0, 0.0},
                 {2.5e6, 2.5e5, 0.15, damping_ratio_from_restitution(e_wall)},
                 {},
                 {},
                 0,
                 {}};
  const std::size_t ic = sim.add_structure(std::move(cone));
  if (o.time_step > 0.0) sim.set_dt(o.time_step);
  sim.prepare();
  if (!o.quiet) {
    const TimeStepEstimate est = auto_time_step(sim);
    if (o.time_step > 0.0) {
      std::cerr << fmt::format("time step {:.4g} s (set; the automatic choice would be {:.4g} s)\n",
                               sim.dt(), est.dt);
    } else {
      std::cerr << est.describe() << "\n";
    }
  }

  auto forces = fmt::output_file((fs::path(o.out) / "forces.csv").string());
  forces.print("time_s,cone_Fx_N,cone_Fy_N,cone_Fz_N,cone_Mx_Nm,cone_My_Nm,cone_Mz_Nm,contacts\n");
  const auto steps = static_cast<std::uint64_t>(std::ceil(o.duration / sim.dt()));
  const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(1e-3 / sim.dt()));
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  double fmax = 0.0;
  for (std::uint64_t s = 0; s < steps; ++s) {
    sim.step();
    const Structure& c = sim.structures[ic];
    fmax = std::max(fmax, -c.force.x);  // ice load: the force against the motion (+x)
    if (sim.step_count() % every == 0) {
      forces.print("{:.6f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{}\n", sim.time(), c.force.x,
                   c.force.y, c.force.z, c.moment.x, c.moment.y, c.moment.z, c.contacts);
    }
    const auto now = std::chrono::steady_clock::now();
    if (!o.quiet && (now - last > std::chrono::seconds(2) || s + 1 == steps)) {
      last = now;
      const double el = std::chrono::duration<double>(now - t0).count();
      const double frac = static_cast<double>(s + 1) / static_cast<double>(steps);
      std::cerr << fmt::format(
                       "\rt = {:.3f} s ({:.0f} %), ETA {:.0f} s, ice load {:.1f} N, "
                       "bonds broken {}   ",
                       sim.time(), 100.0 * frac, el / frac - el, -c.force.x, sim.breaks.size())
                << std::flush;
    }
  }
  if (!o.quiet) std::cerr << "\n";
  forces.close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  auto br = fmt::output_file((fs::path(o.out) / "breaks.csv").string());
  br.print("time_s,step,bond,particle_i,particle_j,mode,x_m,y_m,z_m,sigma_Pa,tau_Pa\n");
  for (const BondBreak& b : sim.breaks) {
    br.print("{:.6f},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", b.time, b.step, b.bond,
             b.particle_i, b.particle_j, b.mode == BreakMode::tension ? "tension" : "shear",
             b.location.x, b.location.y, b.location.z, b.sigma, b.tau);
  }
  br.close();
  nlohmann::json j;
  j["version"] = icedem::version;
  j["case"] = "demo: floating bonded sheet broken by a 60 degree cone moving at 0.2 m/s";
  j["particles"] = sim.particles.size();
  j["bonds"] = sim.bonds.size();
  j["broken_bonds"] = sim.breaks.size();
  j["steps"] = sim.step_count();
  j["time_step_s"] = sim.dt();
  j["duration_s"] = sim.time();
  j["max_ice_load_N"] = fmax;  // largest force against the cone's motion
  j["wall_time_s"] = wall;
  j["particle_steps_per_s"] = static_cast<double>(sim.particles.size() * sim.step_count()) / wall;
  std::ofstream(fs::path(o.out) / "summary.json") << j.dump(2) << "\n";
  if (!o.quiet) {
    std::cout << fmt::format(
        "demo: {} particles, {} bonds, {} broken; max ice load on the cone {:.1f} N; "
        "results in {}\n",
        sim.particles.size(), sim.bonds.size(), sim.breaks.size(), fmax, o.out);
  }
  return 0;
}

}  // namespace

void add_demo_command(CLI::App& app, Action& run) {
  auto* cmd = app.add_subcommand("demo", "Small demonstration run: a cone breaking a bonded sheet");
  auto o = std::make_shared<DemoOpts>();
  cmd->add_option("--out", o->out, "Output folder")->capture_default_str();
  cmd->add_option("--time-step", o->time_step, "Time step [s] (default: automatic, printed)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--duration", o->duration, "Simulated time [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "OpenMP threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--force", o->force, "Overwrite an existing output folder");
  cmd->add_flag("--quiet", o->quiet, "No progress output");
  cmd->callback([o, &run] { run = [o] { return run_demo(*o); }; });
}

}  // namespace icedem::cli
