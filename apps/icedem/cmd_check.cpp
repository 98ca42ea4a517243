// `icedem check SCENARIO`: the scenario validated and printed resolved, with the size of the
// model it builds and its time step; runs nothing.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "icedem/generate/bonding.hpp"
#include "icedem/run/bending_run.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"
#include "icedem/version.hpp"

namespace icedem::cli {

namespace {

int check_bending(const Scenario& s) {
  const BendingTest t = make_bending_test(s);
  const BendingResult r = t.result();
  std::cout << resolved_toml(s, icedem::version);
  std::cout << fmt::format(
      "# model: {} particles ({} columns x {} rows x {} layers, {:.4g} m x {:.4g} m section), {} "
      "bonds; span {:.4g} m\n"
      "# packing {}: in-plane area fraction {:.4f}, coordination {:.3f} (2 x bonds within a "
      "layer / particles)\n"
      "# time step {:.4g} s; platen speed {:.4g} m/s; first-mode period {:.3g} s; failure "
      "expected after about {:.3g} s ({:.3g} steps)\n",
      r.particles, r.columns, r.rows, r.layers, r.width, r.thickness, r.bonds, s.bending.span,
      packing_name(s.ice.packing), r.area_fraction, r.coordination, r.dt, r.speed, r.period,
      t.estimated_failure_time(), std::ceil(t.estimated_failure_time() / r.dt));
  return 0;
}

int check_scenario(const ScenarioOptions& o) {
  const Scenario s = load_scenario(o.scenario, overrides_of(o));
  if (s.kind == ScenarioKind::three_point_bending) return check_bending(s);
  const auto t0 = std::chrono::steady_clock::now();
  const Model m = build_model(s);
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const SheetStats stats = sheet_stats(m.sheet, m.sim->bonds);
  const TimeStepEstimate& est = m.time_step;
  std::cout << resolved_toml(s, icedem::version);
  std::cerr << thickness_note(m, s);
  const double dt = m.sim->dt();
  const double steps = std::ceil(s.run.duration / dt - 1e-9);
  std::cout << fmt::format(
      "# model: {} particles ({} columns x {} rows x {} layers, {:.4g} m thick), {} bonds, {} "
      "structure(s)\n"
      "# packing {}: in-plane area fraction {:.4f}, coordination {:.3f} (2 x bonds within a "
      "layer / particles), {} bonds within layers; sheet made in {:.3g} s\n"
      "# {}; {:.0f} steps, {:.3g} particle-steps\n",
      m.sim->particles.size(), m.sheet.columns, m.sheet.rows, m.sheet.layers, m.modelled_thickness,
      m.sim->bonds.size(), m.sim->structures.size(), packing_name(s.ice.packing),
      stats.area_fraction, stats.coordination, stats.layer_bonds, build_s,
      s.run.time_step > 0.0 ? fmt::format("time step {:.4g} s (set)", dt) : est.describe(), steps,
      steps * static_cast<double>(m.sim->particles.size()));
  return 0;
}

}  // namespace

void add_check_command(CLI::App& app, Action& run) {
  auto c = std::make_shared<ScenarioOptions>();
  auto* chk =
      app.add_subcommand("check", "Validate a scenario and print it resolved; runs nothing");
  chk->add_option("SCENARIO", c->scenario, "Scenario file (TOML)")->required();
  add_scenario_options(chk, *c);
  chk->callback([c, &run] { run = [c] { return check_scenario(*c); }; });
}

}  // namespace icedem::cli
