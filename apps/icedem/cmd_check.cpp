// `icedem check SCENARIO`: the scenario validated and printed resolved, with the size of the
// model it builds and its time step; runs nothing.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>

#include "commands.hpp"
#include "icedem/generate/bonding.hpp"
#include "icedem/run/bending_run.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"
#include "icedem/version.hpp"

namespace icedem::cli {

namespace {

// "62 columns x 37 rows x 1 layers" for a lattice; a random sheet has no rows and columns:
// "2102 per layer x 1 layers".
std::string layout(Packing packing, int columns, int rows, int layers, std::size_t particles) {
  if (packing == Packing::random) {
    const std::size_t per_layer = layers > 0 ? particles / static_cast<std::size_t>(layers) : 0;
    return fmt::format("{} per layer x {} layers", per_layer, layers);
  }
  return fmt::format("{} columns x {} rows x {} layers", columns, rows, layers);
}

int check_bending(const Scenario& s) {
  const BendingTest t = make_bending_test(s);
  const BendingResult r = t.result();
  std::cout << resolved_toml(s, icedem::version);
  std::cout << fmt::format(
      "# model: {} particles ({}, {:.4g} m x {:.4g} m section), {} "
      "bonds; span {:.4g} m\n"
      "# packing {}: in-plane area fraction {:.4f}, coordination {:.3f} (2 x bonds within a "
      "layer / particles)\n"
      "# time step {:.4g} s; platen speed {:.4g} m/s; first-mode period {:.3g} s; failure "
      "expected after about {:.3g} s ({:.3g} steps)\n",
      r.particles, layout(s.ice.packing, r.columns, r.rows, r.layers, r.particles), r.width,
      r.thickness, r.bonds, s.bending.span, packing_name(s.ice.packing), r.area_fraction,
      r.coordination, r.dt, r.speed, r.period, t.estimated_failure_time(),
      std::ceil(t.estimated_failure_time() / r.dt));
  std::cout << strength_note(s, t.sim().bonds);
  return 0;
}

// The sheet's mass per unit area and its plate rigidity D_p and characteristic length
// l_c = (D_p / (rho_w g))^(1/4) beside those of the ice it stands for, D = E h^3 / (12 (1 - nu^2)).
std::string plate_lines(const Model& m, const Scenario& s) {
  const ParticleStore& ps = m.sim->particles;
  double mass = 0.0;
  for (std::uint32_t p = m.sheet.first; p < m.sheet.first + m.sheet.count; ++p) mass += ps.m[p];
  const double d = s.ice.particle_diameter;
  const auto [extent_x, extent_y] = sheet_extent(m.sheet, d);
  const bool random = s.ice.packing == Packing::random;
  const double area = extent_x * extent_y;
  const double h = s.ice.thickness, e = s.analysis.elastic_modulus, nu = s.analysis.poisson_ratio;
  const double ice_rigidity = e * h * h * h / (12.0 * (1.0 - nu * nu));
  const double foundation = s.water.density * s.run.gravity;
  const auto length = [foundation](double rigidity) {
    return foundation > 0.0 ? fmt::format("{:.4g} m", std::pow(rigidity / foundation, 0.25))
                            : std::string("infinite (no gravity)");
  };
  std::string out = fmt::format(
      "# mass model {}: {:.4g} kg/m^2 over the sheet's {:.4g} m x {:.4g} m (solid ice of "
      "ice.thickness: {:.4g} kg/m^2)\n",
      s.ice.mass_model == MassModel::solid ? "solid" : "sphere", mass / area, extent_x, extent_y,
      s.ice.density * h);
  const char* which = s.ice.packing == Packing::square ? "square lattice, bending along the rows"
                      : s.ice.packing == Packing::hexagonal ? "hexagonal lattice, isotropic"
                                                            : "random sheet, measured by "
                                                              "bending tests (docs/models.md)";
  if (m.plate_rigidity) {
    out += fmt::format("# plate rigidity of the sheet D_p = {:.4g} N m ({}), l_c = {}\n",
                       *m.plate_rigidity, which, length(*m.plate_rigidity));
  } else {
    out += random ? "# plate rigidity of the sheet: measured only for one random layer of size "
                    "dispersion 0 to 0.2, or two of 0.2, with bond Ks = Kn / 10, contact Kn = "
                    "bond Kn and radius multiplier 1 (tools/isotropy.py, docs/models.md)\n"
                  : fmt::format(
                        "# plate rigidity of the sheet: no lattice theory for {} {} "
                        "layers\n",
                        m.sheet.layers, packing_name(s.ice.packing));
  }
  const WaterLaw& w = m.sim->params().water;
  if (w.plate_added_mass > 0.0 && m.characteristic_length) {
    const double lc = *m.characteristic_length;
    double cells = 0.0;  // the intact sheet is one piece
    for (std::uint32_t p = m.sheet.first; p < m.sheet.first + m.sheet.count; ++p)
      cells += ps.cell_area[p];
    const double share = w.plate_share(cells);
    out += fmt::format(
        "# the water under the plate: rho_w l_c = {:.4g} kg/m^2 of vertical added mass{}, "
        "{:.3g} times the sheet's own",
        s.water.density * lc,
        share < 1.0 ? fmt::format(", of which the intact sheet carries {:.3g}", share) : "",
        share * s.water.density * lc / (mass / area));
    out += w.plate_piece_length > 0.0
               ? fmt::format(
                     "; each piece its own, 0.424 rho_w sqrt(A / pi) per unit area for a "
                     "piece of plan area A, the whole of it from A = {:.3g} m^2\n",
                     w.plate_whole_area())
               : std::string("; every particle the whole of it, broken pieces too\n");
  }
  out += fmt::format(
      "# the ice it stands for (analysis.elastic_modulus {:.4g} Pa, poisson_ratio {:.3g}): "
      "D = E h^3 / (12 (1 - nu^2)) = {:.4g} N m, l_c = {}\n",
      e, nu, ice_rigidity, length(ice_rigidity));
  return out;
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
      "# model: {} particles ({}, {:.4g} m thick), {} bonds, {} "
      "structure(s)\n"
      "# packing {}: in-plane area fraction {:.4f}, coordination {:.3f} (2 x bonds within a "
      "layer / particles), {} bonds within layers; sheet made in {:.3g} s\n"
      "# {}; {:.0f} steps, {:.3g} particle-steps\n",
      m.sim->particles.size(),
      layout(s.ice.packing, m.sheet.columns, m.sheet.rows, m.sheet.layers, m.sheet.count),
      m.modelled_thickness, m.sim->bonds.size(), m.sim->structures.size(),
      packing_name(s.ice.packing), stats.area_fraction, stats.coordination, stats.layer_bonds,
      build_s, s.run.time_step > 0.0 ? fmt::format("time step {:.4g} s (set)", dt) : est.describe(),
      steps, steps * static_cast<double>(m.sim->particles.size()));
  std::cout << strength_note(s, m.sim->bonds);
  std::cout << structure_shift_note(s, "# ");
  std::cout << plate_lines(m, s);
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
