// The virtual three-point bending test (`icedem run` of a three_point_bending scenario) and the
// bond-strength calibration built on it: `icedem calibrate sweep` (flexural strength against
// D_bar = D / h for three specimen sizes, fitted as a exp(-D_bar / b) + c) and
// `icedem calibrate bond-strength` (Eq. 6 of the paper with that fit).
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "commands.hpp"
#include "icedem/calibration/bending.hpp"
#include "icedem/calibration/strength_fit.hpp"
#include "icedem/io/atomic_file.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/io/vtk.hpp"
#include "icedem/scenario/build.hpp"
#include "icedem/scenario/scenario.hpp"
#include "icedem/version.hpp"

namespace icedem::cli {

extern const std::string_view sweep_plot_script;      // generated from sweep_plot.py
extern const std::string_view bending_scenario_text;  // scenarios/three-point-bending.toml

namespace fs = std::filesystem;

namespace {

// The paper's Eq. 4 (bond strength 0.6 MPa), for comparison only.
constexpr double paper_a = 1.67e6, paper_b = 0.2, paper_c = 0.23e6, paper_bond = 0.6e6;

BendingTest make_test(const Scenario& s, int threads = -1) {
  try {
    return BendingTest(bending_spec(s, threads));
  } catch (const std::invalid_argument& e) {
    throw s.error("bending", e.what());
  }
}

double diameter_ratio(const Scenario& s) { return s.ice.particle_diameter / s.ice.thickness; }

nlohmann::ordered_json result_json(const Scenario& s, const BendingResult& r, double wall) {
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
                   {"packing", s.ice.packing == Packing::square ? "square" : "hexagonal"},
                   {"layers", r.layers},
                   {"rows", r.rows},
                   {"columns", r.columns},
                   {"modelled_width_m", r.width},
                   {"modelled_thickness_m", r.thickness},
                   {"span_m", s.bending.span}};
  j["particles"] = r.particles;
  j["bonds"] = r.bonds;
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

struct BendingOutputs {
  bool all_snapshots = true;  // false: the last one only
  bool quiet = false;
};

// Runs the test into `out`; returns the result and the wall time.
std::pair<BendingResult, double> run_test(const Scenario& s, const fs::path& out,
                                          const BendingOutputs& o, int threads = -1) {
  const auto t0 = std::chrono::steady_clock::now();
  BendingTest test = make_test(s, threads);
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
    if (!o.quiet &&
        std::chrono::duration<double>(now - last_progress).count() > s.output.progress_interval) {
      last_progress = now;
      const BendingSample& q = test.samples().back();
      std::cerr << fmt::format(
          "t = {:.4g} s of about {:.3g} s to failure: platen {:.4g} mm, force {:.4g} N, {} bonds "
          "broken\n",
          q.time, test.estimated_failure_time(), 1e3 * q.platen, q.force, q.broken);
    }
  }
  snapshot();
  csv_file.reset();  // the records are complete before bending.json says the test is done
  breaks_file.reset();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BendingResult r = test.result();
  write_text_atomic(out / "bending.json", result_json(s, r, wall).dump(2) + "\n");
  return {r, wall};
}

std::string result_line(const Scenario& s, const BendingResult& r) {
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

}  // namespace

void check_bending_spec(const Scenario& s) { (void)make_test(s); }

int run_bending_scenario(const Scenario& s, const std::string& out, bool quiet) {
  const auto [r, wall] = run_test(s, out, {true, quiet});
  std::cout << result_line(s, r)
            << fmt::format("; {:.1f} s; results in {}\n", wall,
                           (fs::path(out) / "bending.json").string());
  if (!r.failed) {
    std::cerr << fmt::format(
        "icedem: note: the beam did not fail ({}): the peak is a lower bound "
        "of its strength\n",
        r.stop_reason);
  }
  return 0;
}

int check_bending_scenario(const Scenario& s) {
  const BendingTest t = make_test(s);
  const BendingResult r = t.result();
  std::cout << resolved_toml(s, icedem::version);
  std::cout << fmt::format(
      "# model: {} particles ({} columns x {} rows x {} layers, {:.4g} m x {:.4g} m section), {} "
      "bonds; span {:.4g} m\n"
      "# time step {:.4g} s; platen speed {:.4g} m/s; first-mode period {:.3g} s; failure "
      "expected after about {:.3g} s ({:.3g} steps)\n",
      r.particles, r.columns, r.rows, r.layers, r.width, r.thickness, r.bonds, s.bending.span, r.dt,
      r.speed, r.period, t.estimated_failure_time(), std::ceil(t.estimated_failure_time() / r.dt));
  return 0;
}

namespace {

// ---------------------------------------------------------------------------------------------
// icedem calibrate sweep

struct SweepOpts {
  std::string out = "calibration-sweep", scenario, python;
  std::vector<std::string> sets;
  std::vector<double> sizes{0.1, 0.2, 0.3};
  std::vector<double> ratios{1.0,     1.0 / 2, 1.0 / 3, 1.0 / 4, 1.0 / 5,
                             1.0 / 6, 1.0 / 7, 1.0 / 8, 1.0 / 9, 1.0 / 10};
  int jobs = 0;
  bool force = false, quiet = false, plot = true;
};

const std::set<std::string> sweep_outputs{"cases",    "sweep.csv", "sweep.md",
                                          "fit.json", "sweep.png", "sweep.json"};

struct Case {
  double size = 0.0, ratio = 0.0;
  std::string name;
  Scenario scenario;
  BendingResult result;
  double wall = 0.0;
  std::string error;
};

// D/h of the modelled specimen: 1 / layers (the nominal ratio when h / D is a whole number)
double modelled_ratio(const Case& c) {
  return c.scenario.ice.particle_diameter / c.result.thickness;
}

// A number, or an empty field when there is none (NaN).
std::string field(double v, const char* spec = "{:.7g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : std::string();
}

std::string settings_text(const Scenario& s) {
  return fmt::format(
      "{} packing, bond Kn = {:.4g} N/m, Ks = {:.4g} N/m, contact Kn = {:.4g} N/m, friction "
      "{:.3g}, span = {:.3g} x thickness, quasi-static periods {:.3g}",
      s.ice.packing == Packing::square ? "square" : "hexagonal", s.bond.normal_stiffness,
      s.bond.shear_stiffness, s.contact.normal_stiffness, s.contact.friction,
      s.bending.span / s.ice.thickness, s.bending.quasi_static_periods);
}

std::string sweep_table(const std::vector<Case>& cases, const StrengthFit& fit, double bond0) {
  std::ostringstream md;
  md << "# Three-point bending sweep\n\n"
     << fmt::format("icedem {}; bond strength {:.4g} MPa; {}.\n\n", icedem::version, bond0 / 1e6,
                    fit.settings)
     << "| size L [m] | D/h | layers | particles | peak [N] | sigma_f [MPa] | sigma_f / sigma_b | "
        "fit [MPa] | residual [MPa] | slope / theory | apparent E [MPa] | broken | wall [s] |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Case& c : cases) {
    const BendingResult& r = c.result;
    const double fitted = fit.at(c.scenario.ice.particle_diameter / r.thickness);
    md << fmt::format(
        "| {:.3g} | {:.3f} | {} | {} | {:.4g} | {:.4g} | {:.3f} | {:.4g} | {:+.3f} | {} | {:.4g} | "
        "{} | {:.0f} |\n",
        c.size, c.ratio, r.layers, r.particles, r.peak_force, r.flexural_strength / 1e6,
        r.flexural_strength / bond0, fitted / 1e6, (r.flexural_strength - fitted) / 1e6,
        r.theory_available ? field(r.slope / r.theory.slope, "{:.3f}") : "-",
        r.apparent_modulus / 1e6, r.broken, c.wall);
  }
  const double scale = bond0 / paper_bond;  // Eq. 4 is linear in the bond strength
  md << fmt::format(
      "\nFit sigma_f = a exp(-D/h / b) + c over {} tests: a = {:.4g} MPa, b = {:.4g}, c = {:.4g} "
      "MPa; rms residual {:.3g} MPa, largest {:.3g} MPa.\n"
      "The paper's Eq. 4 (bond strength 0.6 MPa): a = 1.67 MPa, b = 0.2, c = 0.23 MPa{}.\n"
      "Bond strength for ice of 60.6 kPa at D/h = 1 (Eq. 6): {:.4g} MPa with this fit; {:.4g} MPa "
      "with Eq. 4.\n",
      fit.points, fit.a / 1e6, fit.b, fit.c / 1e6, fit.rms_residual / 1e6, fit.max_residual / 1e6,
      scale != 1.0 ? fmt::format(" (x {:.4g} for this bond strength)", scale) : "",
      fit.bond_strength(60.6e3, 1.0) / 1e6,
      paper_bond / (paper_a * std::exp(-1.0 / paper_b) + paper_c) * 60.6e3 / 1e6);
  return md.str();
}

// One row per test; the fit's columns are empty without a fit, the result's after an error.
std::string sweep_csv(const std::vector<Case>& cases, const StrengthFit* fit, double bond0) {
  std::string csv =
      "size_m,diameter_ratio,modelled_ratio,particle_diameter_m,layers,rows,particles,bonds,"
      "peak_force_N,flexural_strength_Pa,strength_ratio,fitted_Pa,residual_Pa,"
      "first_break_force_N,elastic_slope_N_per_m,theory_slope_N_per_m,"
      "theory_first_break_strength_Pa,apparent_modulus_Pa,broken_bonds,failed,time_step_s,steps,"
      "wall_s,error\n";
  for (const Case& c : cases) {
    const BendingResult& r = c.result;
    if (!c.error.empty()) {
      csv += fmt::format("{},{},,{},,,,,,,,,,,,,,,,,,,,\"{}\"\n", c.size, c.ratio,
                         c.scenario.ice.particle_diameter, c.error);
      continue;
    }
    const double x = modelled_ratio(c);
    const double fitted = fit != nullptr ? fit->at(x) : std::nan("");
    csv +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.1f},\n",
                    c.size, c.ratio, x, c.scenario.ice.particle_diameter, r.layers, r.rows,
                    r.particles, r.bonds, field(r.peak_force), field(r.flexural_strength),
                    field(r.flexural_strength / bond0, "{:.5g}"), field(fitted),
                    field(r.flexural_strength - fitted, "{:.5g}"), field(r.first_break_force),
                    field(r.slope), r.theory_available ? field(r.theory.slope) : "",
                    r.theory_available ? field(r.theory.first_break_strength) : "",
                    field(r.apparent_modulus, "{:.6g}"), r.broken, r.failed ? 1 : 0,
                    field(r.dt, "{:.5g}"), r.steps, c.wall);
  }
  return csv;
}

std::vector<Override> overrides_of(const std::vector<std::string>& sets) {
  std::vector<Override> out;
  for (const std::string& s : sets) out.push_back(parse_override(s));
  return out;
}

int run_sweep(const SweepOpts& o) {
  if (o.sizes.empty()) throw InputError("", 0, "--sizes", "give at least one size");
  for (double v : o.sizes) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InputError("", 0, "--sizes", fmt::format("{} is not a positive size in m", v));
    }
  }
  for (double v : o.ratios) {
    if (!(v > 0.0 && v <= 1.0)) {
      throw InputError("", 0, "--ratios", fmt::format("{} is not a ratio D/h in (0, 1]", v));
    }
  }
  if (std::set<double>(o.ratios.begin(), o.ratios.end()).size() < 3) {
    throw InputError("", 0, "--ratios", "the fit needs at least three different ratios");
  }
  const std::string base_name =
      o.scenario.empty() ? "three-point-bending.toml (built in)" : o.scenario;
  std::string base_text(bending_scenario_text);
  if (!o.scenario.empty()) {
    std::ifstream in(o.scenario, std::ios::binary);
    if (!in) throw InputError(o.scenario, 0, "", "cannot open the scenario file");
    std::ostringstream t;
    t << in.rdbuf();
    base_text = t.str();
  }
  const std::vector<Override> user = overrides_of(o.sets);
  for (const Override& ov : user) {
    for (const char* key : {"ice.thickness", "ice.width", "ice.particle_diameter", "kind"}) {
      if (ov.key == key) {
        throw InputError("--set " + ov.key + "=" + ov.value, 0, ov.key,
                         "the sweep sets this key for every case (use --sizes and --ratios)");
      }
    }
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = o.jobs > 0 ? o.jobs : cores;
  // every case is read (and its test built) before anything runs or the folder is touched
  std::vector<Case> cases;
  for (double size : o.sizes) {
    for (double ratio : o.ratios) {
      Case c;
      c.size = size;
      c.ratio = ratio;
      c.name = fmt::format("L{:.3f}_D{:.4f}", size, ratio);
      std::vector<Override> ov = user;
      ov.push_back({"ice.thickness", fmt::format("{}", size)});
      ov.push_back({"ice.width", fmt::format("{}", size)});
      ov.push_back({"ice.particle_diameter", fmt::format("{}", ratio * size)});
      if (jobs > 1) ov.push_back({"run.threads", "1"});  // one core per case, cases in parallel
      c.scenario = parse_scenario(base_text, base_name, ov);
      if (c.scenario.kind != ScenarioKind::three_point_bending) {
        throw InputError(base_name, 0, "kind", "the sweep needs a three_point_bending scenario");
      }
      check_bending_spec(c.scenario);
      if (!cases.empty() && std::fabs(c.scenario.bending.span / size -
                                      cases.front().scenario.bending.span / cases.front().size) >
                                1e-9 * c.scenario.bending.span / size) {
        throw InputError(base_name, 0, "bending.span",
                         "a span given as a length does not scale with the specimen: the cases "
                         "would not be similar (leave bending.span at its default, 6 x thickness)");
      }
      for (const Case& other : cases) {
        if (other.name == c.name) {
          throw InputError("", 0, "--ratios",
                           fmt::format("two cases would be {} (a size and ratio given twice, or "
                                       "closer than the folder names tell apart)",
                                       c.name));
        }
      }
      cases.push_back(std::move(c));
    }
  }
  const double bond0 = cases.front().scenario.bond.tensile_strength;
  const fs::path out = o.out;
  prepare_output_folder(out, o.force, sweep_outputs, "a previous sweep");
  fs::create_directories(out / "cases");
  if (!o.quiet) {
    std::cerr << fmt::format(
        "icedem calibrate sweep: {} bending tests ({} sizes x {} ratios), {} "
        "at a time, into {}\n",
        cases.size(), o.sizes.size(), o.ratios.size(), jobs, out.string());
  }
  // the largest tests first, so that the last ones to finish are short
  std::vector<std::size_t> order(cases.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cases[a].ratio < cases[b].ratio; });
  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{0};
  std::mutex print;
  const auto t0 = std::chrono::steady_clock::now();
  const auto worker = [&] {
    for (std::size_t k = next++; k < order.size(); k = next++) {
      Case& c = cases[order[k]];
      try {
        const fs::path dir = out / "cases" / c.name;
        fs::create_directories(dir);
        write_text_atomic(dir / "scenario.resolved.toml",
                          resolved_toml(c.scenario, icedem::version));
        std::tie(c.result, c.wall) = run_test(c.scenario, dir, {false, true});
      } catch (const std::exception& e) {
        c.error = e.what();
      }
      const int n = ++finished;
      if (!o.quiet) {
        const std::lock_guard<std::mutex> lock(print);
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::cerr << fmt::format(
            "[{}/{}] {:.0f} s: L = {:.3g} m, {}\n", n, cases.size(), elapsed, c.size,
            c.error.empty() ? result_line(c.scenario, c.result) : "failed: " + c.error);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < std::min<int>(jobs, static_cast<int>(cases.size())); ++k) {
    pool.emplace_back(worker);
  }
  for (std::thread& t : pool) t.join();
  // the table of the tests first: it is kept whatever happens to the fit
  write_text_atomic(out / "sweep.csv", sweep_csv(cases, nullptr, bond0));
  for (const Case& c : cases) {
    if (!c.error.empty()) {
      throw std::runtime_error(fmt::format("case {}: {} (the other tests are in {})", c.name,
                                           c.error, (out / "sweep.csv").string()));
    }
  }

  // the fit, over the tests in which the beam failed, at the modelled D/h (1 / layers)
  std::vector<double> x, y;
  for (const Case& c : cases) {
    if (!c.result.failed) {
      std::cerr << fmt::format("icedem: note: case {} did not fail ({}); left out of the fit\n",
                               c.name, c.result.stop_reason);
      continue;
    }
    x.push_back(modelled_ratio(c));
    y.push_back(c.result.flexural_strength);
  }
  StrengthFit fit;
  try {
    fit = fit_strength(x, y, bond0);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(
        fmt::format("no fit: {} (the tests are in {})", e.what(), (out / "sweep.csv").string()));
  }
  fit.settings = settings_text(cases.front().scenario);
  write_text_atomic(out / "sweep.csv", sweep_csv(cases, &fit, bond0));
  write_text_atomic(out / "fit.json", strength_fit_json(fit));
  const std::string table = sweep_table(cases, fit, bond0);
  write_text_atomic(out / "sweep.md", table);
  nlohmann::ordered_json info;
  info["icedem_version"] = icedem::version;
  info["scenario"] = base_name;
  info["set"] = o.sets;
  info["sizes_m"] = o.sizes;
  info["diameter_ratios"] = o.ratios;
  info["jobs"] = jobs;
  info["seed"] = cases.front().scenario.run.seed;
  info["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_text_atomic(out / "sweep.json", info.dump(2) + "\n");
  std::cout << table;
  if (o.plot) {
    const std::string python = choose_python(o.python);
    const int rc = run_script(python, sweep_plot_script, {out.string()});
    if (rc != 0) {
      std::cerr << fmt::format(
          "icedem: error: the plot script failed ({} exited with {}); the "
          "table, CSV and fit are written\n",
          python, rc);
      return 1;
    }
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// icedem calibrate bond-strength

struct BondOpts {
  std::string flexural, fit;
  double ratio = 0.0;
};

int bond_strength(const BondOpts& o) {
  const double sigma_f = parse_stress_option("--flexural-strength", o.flexural);
  if (!(o.ratio > 0.0) || !std::isfinite(o.ratio)) {
    throw InputError("", 0, "--diameter-ratio", "must be a positive number D/h");
  }
  StrengthFit fit;
  try {
    fit = o.fit.empty() ? builtin_strength_fit() : read_strength_fit(o.fit);
  } catch (const std::runtime_error& e) {
    throw InputError("", 0, "--fit", e.what());
  }
  if (o.ratio < fit.min_ratio * (1.0 - 1e-9) || o.ratio > fit.max_ratio * (1.0 + 1e-9)) {
    throw InputError("", 0, "--diameter-ratio",
                     fmt::format("{} is outside the range of the fit's bending tests, {:.4g} to "
                                 "{:.4g}",
                                 o.ratio, fit.min_ratio, fit.max_ratio));
  }
  nlohmann::ordered_json j;
  j["bond_strength_Pa"] = fit.bond_strength(sigma_f, o.ratio);
  j["flexural_strength_Pa"] = sigma_f;
  j["diameter_ratio"] = o.ratio;
  j["fitted_flexural_strength_Pa"] = fit.at(o.ratio);
  j["rule"] = "bond strength = reference bond strength / fitted sigma_f(D/h) x ice sigma_f (Eq. 6)";
  j["fit"] = {{"a_Pa", fit.a},
              {"b", fit.b},
              {"c_Pa", fit.c},
              {"reference_bond_strength_Pa", fit.reference_bond_strength},
              {"min_diameter_ratio", fit.min_ratio},
              {"max_diameter_ratio", fit.max_ratio},
              {"rms_residual_Pa", fit.rms_residual},
              {"settings", fit.settings},
              {"source", fit.source}};
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

void add_calibrate_command(CLI::App& app, Action& run) {
  auto* cal = app.add_subcommand(
      "calibrate", "Bond-strength calibration from virtual three-point bending tests");
  cal->require_subcommand(1);

  auto o = std::make_shared<SweepOpts>();
  auto* sw = cal->add_subcommand(
      "sweep",
      "Bending tests over D/h for three specimen sizes; fits sigma_f = a exp(-D/h / b) + c");
  sw->add_option("--out", o->out, "Output folder")->capture_default_str();
  sw->add_option("--scenario", o->scenario,
                 "Base bending scenario (default: the built-in three-point-bending.toml)");
  sw->add_option("--set", o->sets, "Override a value of every case, KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE");
  sw->add_option("--sizes", o->sizes, "Specimen sizes L = b = h [m]")
      ->delimiter(',')
      ->capture_default_str();
  sw->add_option("--ratios", o->ratios, "Diameter ratios D/h (default 1, 1/2, ..., 1/10)")
      ->delimiter(',');
  sw->add_option("--jobs", o->jobs, "Tests run at once (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  sw->add_flag("--force", o->force, "Replace the output folder of an earlier sweep");
  sw->add_flag("--quiet", o->quiet, "No progress output");
  sw->add_flag("!--no-plot", o->plot, "Write no plot (no Python needed)");
  sw->add_option("--python", o->python, "Python interpreter with matplotlib for the plot");
  sw->callback([o, &run] { run = [o] { return run_sweep(*o); }; });

  auto b = std::make_shared<BondOpts>();
  auto* bs = cal->add_subcommand(
      "bond-strength", "Bond strength for an ice flexural strength (Eq. 6 with the fit), as JSON");
  bs->add_option("--flexural-strength", b->flexural, "Ice flexural strength, e.g. \"60.6 kPa\"")
      ->required();
  bs->add_option("--diameter-ratio", b->ratio, "D/h: particle diameter / ice thickness")
      ->required();
  bs->add_option("--fit", b->fit, "fit.json of a sweep (default: the built-in fit)");
  bs->callback([b, &run] { run = [b] { return bond_strength(*b); }; });
}

}  // namespace icedem::cli
