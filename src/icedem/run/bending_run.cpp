#include "icedem/run/bending_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "icedem/io/atomic_file.hpp"
#include "icedem/io/records.hpp"
#include "icedem/io/vtk.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/version.hpp"

namespace icedem {

namespace fs = std::filesystem;

namespace {

double diameter_ratio(const Scenario& s) { return s.ice.particle_diameter / s.ice.thickness; }

}  // namespace

BendingTest make_bending_test(const Scenario& s, int threads) {
  try {
    return BendingTest(bending_spec(s, threads));
  } catch (const std::invalid_argument& e) {
    throw s.error("bending", e.what());
  }
}

nlohmann::ordered_json bending_result_json(const Scenario& s, const BendingResult& r, double wall) {
  const auto num = [](double v) -> nlohmann::ordered_json {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json j;
  j["icedem_version"] = icedem::version;
  j["seed"] = s.run.seed;
  j["specimen"] = {{"length_m", s.ice.length},
                   {"width_m", s.ice.width},
                   {"thickness_m", s.ice.thickness},
                   {"particle_diameter_m", s.ice.particle_diameter},
                   {"diameter_ratio", diameter_ratio(s)},
                   {"packing", packing_name(s.ice.packing)},
                   {"layers", r.layers},
                   {"rows", r.rows},
                   {"columns", r.columns},
                   {"modelled_width_m", r.width},
                   {"modelled_thickness_m", r.thickness},
                   {"span_m", s.bending.span}};
  if (s.bending.inner_span > 0.0) j["specimen"]["inner_span_m"] = s.bending.inner_span;
  j["particles"] = r.particles;
  j["bonds"] = r.bonds;
  j["area_fraction"] = r.area_fraction;
  j["coordination"] = r.coordination;
  j["time_step_s"] = r.dt;
  j["platen_speed_m_per_s"] = r.speed;
  j["first_mode_period_s"] = r.period;
  j["steps"] = r.steps;
  j["simulated_time_s"] = r.time;
  j["wall_time_s"] = wall;
  j["peak_force_N"] = r.peak_force;
  j["platen_displacement_at_peak_m"] = r.platen_at_peak;
  j["deflection_at_peak_m"] = r.deflection_at_peak;
  j["flexural_strength_Pa"] = r.flexural_strength;
  j["bond_strength_Pa"] = s.bond.tensile_strength;
  j["strength_ratio"] = r.flexural_strength / s.bond.tensile_strength;
  j["first_break_force_N"] = num(r.first_break_force);
  j["elastic_slope_N_per_m"] = num(r.slope);
  j["platen_slope_N_per_m"] = num(r.platen_slope);
  j["apparent_modulus_Pa"] = num(r.apparent_modulus);
  j["reaction_balance_at_peak"] = num(r.reaction_balance);
  j["broken_bonds"] = r.broken;
  j["failed"] = r.failed;
  j["stop_reason"] = r.stop_reason;
  if (r.theory_available) {
    const LatticeBeamTheory& t = r.theory;
    j["beam_theory"] = {{"flexural_rigidity_N_m2", t.flexural_rigidity},
                        {"shear_rigidity_N", t.shear_rigidity},
                        {"neutral_axis_above_bottom_layer_m", t.neutral_axis},
                        {"slope_without_shear_N_per_m", t.slope_bending},
                        {"slope_N_per_m", t.slope},
                        {"slope_ratio", num(r.slope / t.slope)},
                        {"first_break_force_N", t.first_break_force},
                        {"first_break_strength_Pa", t.first_break_strength},
                        {"first_break_mode", t.first_break_in_tension ? "tension" : "shear"}};
  } else {
    j["beam_theory"] = nullptr;  // square packing only
  }
  return j;
}

BendingRun run_bending_test(const Scenario& s, const fs::path& out, const BendingRunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  BendingTest test = make_bending_test(s, o.threads);
  // closed however the test ends
  using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;
  File csv_file(std::fopen((out / "bending.csv").c_str(), "wb"), &std::fclose);
  File breaks_file(std::fopen((out / "breaks.csv").c_str(), "wb"), &std::fclose);
  std::FILE* const csv = csv_file.get();
  std::FILE* const breaks = breaks_file.get();
  if (csv == nullptr || breaks == nullptr) {
    throw std::runtime_error(fmt::format("cannot write into '{}'", out.string()));
  }
  std::fputs("time_s,platen_displacement_m,deflection_m,force_N,support_reactions_N,broken_bonds\n",
             csv);
  std::fputs(breaks_csv_header, breaks);
  std::vector<PvdEntry> snaps;
  const auto snapshot = [&] {
    fs::create_directories(out / "snapshots");
    const std::string name = fmt::format("snapshots/snapshot_{:06d}.vtp", snaps.size());
    write_vtp(out / name, test.sim());
    snaps.push_back({test.sim().time(), name});
    write_pvd(out / "snapshots.pvd", snaps);
  };
  const double every = s.output.snapshot_interval > 0.0 ? s.output.snapshot_interval
                                                        : test.estimated_failure_time() / 10.0;
  double next_snap = 0.0;
  std::size_t written = 0, fracture_snaps = 0, rows = 0;
  auto last_progress = t0;
  while (true) {
    const auto& samples = test.samples();
    for (; rows < samples.size(); ++rows) {
      const BendingSample& q = samples[rows];
      fmt::print(csv, "{:.9g},{:.7g},{:.7g},{:.7g},{:.7g},{}\n", q.time, q.platen, q.deflection,
                 q.force, q.reactions, q.broken);
    }
    write_break_rows(breaks, test.sim().breaks, written);
    const bool fractured = test.sim().breaks.size() > written;
    written = test.sim().breaks.size();
    if (o.all_snapshots && !test.done()) {
      // periodic, and each sample in which bonds broke (the fracture, up to 40 of them)
      if (test.sim().time() >= next_snap - 1e-12) {
        snapshot();
        next_snap += every;
      } else if (fractured && fracture_snaps < 40) {
        snapshot();
        ++fracture_snaps;
      }
    }
    if (test.done()) break;
    test.advance();
    const auto now = std::chrono::steady_clock::now();
    if (o.progress &&
        std::chrono::duration<double>(now - last_progress).count() > s.output.progress_interval) {
      last_progress = now;
      o.progress(test.samples().back(), test.estimated_failure_time());
    }
  }
  snapshot();
  csv_file.reset();  // the records are complete before bending.json says the test is done
  breaks_file.reset();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BendingResult r = test.result();
  write_text_atomic(out / "bending.json", bending_result_json(s, r, wall).dump(2) + "\n");
  return {r, wall};
}

std::string bending_result_line(const Scenario& s, const BendingResult& r) {
  std::string theory;
  if (r.theory_available) {
    theory = fmt::format(" (beam theory {:.4g} N/m; first break {:.4g} MPa)", r.theory.slope,
                         r.theory.first_break_strength / 1e6);
  }
  return fmt::format(
      "{}: peak {:.4g} N, sigma_f = {:.4g} MPa = {:.3f} x the bond strength, elastic slope {:.4g} "
      "N/m{}, apparent modulus {:.4g} MPa, {} bonds broken, {}",
      fmt::format("{} layer(s) of {:.4g} m, D/h = {:.3g}", r.layers, s.ice.particle_diameter,
                  diameter_ratio(s)),
      r.peak_force, r.flexural_strength / 1e6, r.flexural_strength / s.bond.tensile_strength,
      r.slope, theory, r.apparent_modulus / 1e6, r.broken, r.stop_reason);
}

std::string bending_progress_line(const BendingSample& q, double t_fail) {
  return fmt::format(
      "t = {:.4g} s of about {:.3g} s to failure: platen {:.4g} mm, force {:.4g} N, {} bonds "
      "broken",
      q.time, t_fail, 1e3 * q.platen, q.force, q.broken);
}

}  // namespace icedem
