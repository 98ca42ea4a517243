#include "icedem/run/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "icedem/analysis/statistics.hpp"
#include "icedem/io/atomic_file.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/io/output_folder.hpp"
#include "icedem/run/bending_run.hpp"
#include "icedem/run/builtin_files.hpp"
#include "icedem/run/python.hpp"
#include "icedem/scenario/reader.hpp"
#include "icedem/version.hpp"

namespace icedem {

namespace fs = std::filesystem;

namespace {

// The paper's Eq. 4 (bond strength 0.6 MPa), for comparison only.
constexpr double paper_a = 1.67e6, paper_b = 0.2, paper_c = 0.23e6, paper_bond = 0.6e6;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

const std::set<std::string> sweep_outputs{"cases",    "sweep.csv", "sweep.md",
                                          "fit.json", "sweep.png", "sweep.json"};

// D/h of the modelled specimen: 1 / layers (the nominal ratio when h / D is a whole number)
double modelled_ratio(const SweepCase& c) {
  return c.scenario.ice.particle_diameter / c.result.thickness;
}

// A number, or an empty field when there is none (NaN).
std::string field(double v, const char* spec = "{:.7g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : std::string();
}

std::string settings_text(const Scenario& s) {
  return fmt::format(
      "{} packing{}, {}, bond Kn = {:.4g} N/m, Ks = {:.4g} N/m, contact Kn = {:.4g} N/m, friction "
      "{:.3g}, span = {:.3g} x thickness, quasi-static periods {:.3g}{}{}",
      packing_name(s.ice.packing),
      s.ice.size_dispersion > 0.0 ? fmt::format(" (size dispersion {:.3g})", s.ice.size_dispersion)
                                  : "",
      scatter_description(scenario_detail::name_of(s.bond.strength_distribution,
                                                   scenario_detail::strength_distribution_names),
                          s.bond.strength_shape()),
      s.bond.normal_stiffness, s.bond.shear_stiffness, s.contact.normal_stiffness,
      s.contact.friction, s.bending.span / s.ice.thickness, s.bending.quasi_static_periods,
      s.bending.cut ? ", cut from a larger sheet" : "",
      s.bending.kinematic ? ", loaded through its particles" : "");
}

std::string sweep_table(const std::vector<SweepCase>& cases, const StrengthFit& fit, double bond0) {
  std::ostringstream md;
  md << "# Three-point bending sweep\n\n"
     << fmt::format("icedem {}; bond strength {:.4g} MPa; {}.\n\n", icedem::version, bond0 / 1e6,
                    fit.settings)
     << "| size L [m] | D/h | seed | width [m] | layers | particles | peak [N] | sigma_f [MPa] | "
        "sigma_f / sigma_b | fit [MPa] | residual [MPa] | slope / theory | apparent E [MPa] | "
        "broken | wall [s] |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SweepCase& c : cases) {
    const BendingResult& r = c.result;
    const double fitted = fit.at(c.scenario.ice.particle_diameter / r.thickness);
    md << fmt::format(
        "| {:.3g} | {:.3f} | {} | {:.3g} | {} | {} | {:.4g} | {:.4g} | {:.3f} | {:.4g} | {:+.3f} | "
        "{} | {:.4g} | {} | {:.0f} |\n",
        c.size, c.ratio, c.seed, r.width, r.layers, r.particles, r.peak_force,
        r.flexural_strength / 1e6, r.flexural_strength / bond0, fitted / 1e6,
        (r.flexural_strength - fitted) / 1e6,
        r.theory_available ? field(r.slope / r.theory.slope, "{:.3f}") : "-",
        r.apparent_modulus / 1e6, r.broken, c.wall);
  }
  // per D/h over sizes and seeds: the scatter a fit cannot remove
  md << "\n| D/h | tests | sigma_f / sigma_b: mean | standard deviation | coefficient of variation "
        "|\n"
     << "|---|---|---|---|---|\n";
  std::vector<double> ratios;
  for (const SweepCase& c : cases) {
    if (std::find(ratios.begin(), ratios.end(), c.ratio) == ratios.end()) ratios.push_back(c.ratio);
  }
  std::sort(ratios.begin(), ratios.end(), std::greater<>());
  for (double ratio : ratios) {
    std::vector<double> v;
    for (const SweepCase& c : cases) {
      if (c.ratio == ratio && c.result.failed) v.push_back(c.result.flexural_strength / bond0);
    }
    if (v.empty()) continue;
    const SampleSummary st = summarize_sample(v);
    const double sd = v.size() > 1 ? st.std_dev : 0.0;
    md << fmt::format("| {:.3f} | {} | {:.4f} | {:.4f} | {:.1f} % |\n", ratio, v.size(), st.mean,
                      sd, 100.0 * sd / st.mean);
  }
  const double scale = bond0 / paper_bond;  // Eq. 4 is linear in the bond strength
  md << fmt::format(
      "\nFit sigma_f = a exp(-D/h / b) + c over {} tests: a = {:.4g} MPa, b = {:.4g}, c = {:.4g} "
      "MPa; rms residual {:.3g} MPa, largest {:.3g} MPa; pooled spread of the tests at one D/h "
      "{:.3g} MPa.\n"
      "The paper's Eq. 4 (bond strength 0.6 MPa): a = 1.67 MPa, b = 0.2, c = 0.23 MPa{}.\n"
      "Bond strength for ice of 60.6 kPa at D/h = 1 (Eq. 6): {:.4g} MPa with this fit; {:.4g} MPa "
      "with Eq. 4.\n",
      fit.points, fit.a / 1e6, fit.b, fit.c / 1e6, fit.rms_residual / 1e6, fit.max_residual / 1e6,
      fit.spread / 1e6,
      scale != 1.0 ? fmt::format(" (x {:.4g} for this bond strength)", scale) : "",
      fit.bond_strength(60.6e3, 1.0) / 1e6,
      paper_bond / (paper_a * std::exp(-1.0 / paper_b) + paper_c) * 60.6e3 / 1e6);
  return md.str();
}

// One row per test; the fit's columns are empty without a fit, the result's after an error.
std::string sweep_csv(const std::vector<SweepCase>& cases, const StrengthFit* fit, double bond0) {
  std::string csv =
      "size_m,diameter_ratio,seed,modelled_ratio,particle_diameter_m,width_m,layers,rows,particles,"
      "bonds,"
      "peak_force_N,flexural_strength_Pa,strength_ratio,fitted_Pa,residual_Pa,"
      "first_break_force_N,elastic_slope_N_per_m,theory_slope_N_per_m,"
      "theory_first_break_strength_Pa,apparent_modulus_Pa,broken_bonds,failed,time_step_s,steps,"
      "wall_s,error\n";
  for (const SweepCase& c : cases) {
    const BendingResult& r = c.result;
    if (!c.error.empty()) {
      csv += fmt::format("{},{},{},,{},{},,,,,,,,,,,,,,,,,,,\"{}\"\n", c.size, c.ratio, c.seed,
                         c.scenario.ice.particle_diameter, c.scenario.ice.width, c.error);
      continue;
    }
    const double x = modelled_ratio(c);
    const double fitted = fit != nullptr ? fit->at(x) : std::nan("");
    csv += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},"
        "{:.1f},\n",
        c.size, c.ratio, c.seed, x, c.scenario.ice.particle_diameter, r.width, r.layers, r.rows,
        r.particles, r.bonds, field(r.peak_force), field(r.flexural_strength),
        field(r.flexural_strength / bond0, "{:.5g}"), field(fitted),
        field(r.flexural_strength - fitted, "{:.5g}"), field(r.first_break_force), field(r.slope),
        r.theory_available ? field(r.theory.slope) : "",
        r.theory_available ? field(r.theory.first_break_strength) : "",
        field(r.apparent_modulus, "{:.6g}"), r.broken, r.failed ? 1 : 0, field(r.dt, "{:.5g}"),
        r.steps, c.wall);
  }
  return csv;
}

}  // namespace

double default_min_width(Packing packing) { return packing == Packing::random ? 10.0 : 1.0; }

Sweep plan_sweep(const SweepOptions& o) {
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
  if (std::set<double>(o.ratios.begin(), o.ratios.end()).size() == 2 || o.ratios.empty()) {
    throw InputError("", 0, "--ratios",
                     "the fit needs one ratio (its mean, valid there only) or at least three "
                     "different ones");
  }
  Sweep sweep;
  sweep.options = o;
  const std::string base_name =
      o.scenario.empty() ? "three-point-bending.toml (built in)" : o.scenario;
  sweep.base_name = base_name;
  std::string base_text(bending_scenario_text);
  if (!o.scenario.empty()) {
    std::ifstream in(o.scenario, std::ios::binary);
    if (!in) throw InputError(o.scenario, 0, "", "cannot open the scenario file");
    std::ostringstream t;
    t << in.rdbuf();
    base_text = t.str();
  }
  const std::vector<Override> user = parse_overrides(o.sets);
  for (const Override& ov : user) {
    for (const char* key : {"ice.thickness", "ice.width", "ice.particle_diameter", "kind"}) {
      if (ov.key == key) {
        throw InputError("--set " + ov.key + "=" + ov.value, 0, ov.key,
                         "the sweep sets this key for every case (use --sizes and --ratios)");
      }
    }
  }
  if (o.seeds.empty()) throw InputError("", 0, "--seeds", "give at least one seed");
  if (std::set<std::uint64_t>(o.seeds.begin(), o.seeds.end()).size() != o.seeds.size()) {
    throw InputError("", 0, "--seeds", "a seed is given twice: its tests would be the same");
  }
  if (!(o.min_width >= 0.0) || !std::isfinite(o.min_width)) {
    throw InputError(
        "", 0, "--min-width",
        fmt::format("{} is not a width in particle diameters (>= 0; 0: automatic)", o.min_width));
  }
  for (const Override& ov : user) {
    if (ov.key == "run.seed") {
      throw InputError("--set " + ov.key + "=" + ov.value, 0, ov.key,
                       "the sweep sets the seed of every case (use --seeds)");
    }
  }
  // the packing of the cases (the base scenario with the user's overrides)
  const Packing packing = parse_scenario(base_text, base_name, user).ice.packing;
  const double min_width = o.min_width > 0.0 ? o.min_width : default_min_width(packing);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = o.jobs > 0 ? o.jobs : cores;
  // every case is read (and its test built) before anything runs or the folder is touched
  std::vector<SweepCase>& cases = sweep.cases;
  for (double size : o.sizes) {
    for (double ratio : o.ratios) {
      for (std::uint64_t seed : o.seeds) {
        SweepCase c;
        c.size = size;
        c.ratio = ratio;
        c.seed = seed;
        c.name = fmt::format("L{:.3f}_D{:.4f}", size, ratio);
        if (o.seeds.size() > 1) c.name += fmt::format("_s{}", seed);
        std::vector<Override> ov = user;
        ov.push_back({"ice.thickness", fmt::format("{}", size)});
        ov.push_back({"ice.width", fmt::format("{}", std::max(size, min_width * ratio * size))});
        ov.push_back({"ice.particle_diameter", fmt::format("{}", ratio * size)});
        ov.push_back({"run.seed", fmt::format("{}", seed)});
        if (jobs > 1) ov.push_back({"run.threads", "1"});  // one core per case, cases in parallel
        c.scenario = parse_scenario(base_text, base_name, ov);
        if (c.scenario.kind != ScenarioKind::three_point_bending) {
          throw InputError(base_name, 0, "kind", "the sweep needs a three_point_bending scenario");
        }
        (void)make_bending_test(c.scenario);
        if (!cases.empty() && std::fabs(c.scenario.bending.span / size -
                                        cases.front().scenario.bending.span / cases.front().size) >
                                  1e-9 * c.scenario.bending.span / size) {
          throw InputError(
              base_name, 0, "bending.span",
              "a span given as a length does not scale with the specimen: the cases "
              "would not be similar (leave bending.span at its default, 6 x thickness)");
        }
        for (const SweepCase& other : cases) {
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
  }
  sweep.jobs = jobs;
  return sweep;
}

void prepare_sweep_folder(const fs::path& out, bool force) {
  prepare_output_folder(out, force, sweep_outputs, "a previous sweep");
  fs::create_directories(out / "cases");
}

SweepOutcome run_sweep(Sweep& sweep, const fs::path& out,
                       const std::function<void(int, int, double, const SweepCase&)>& finished,
                       const std::function<void(const std::string&)>& note) {
  std::vector<SweepCase>& cases = sweep.cases;
  const int jobs = sweep.jobs;
  const SweepOptions& o = sweep.options;
  SweepOutcome outcome;
  const double bond0 = cases.front().scenario.bond.tensile_strength;
  // the largest tests first, so that the last ones to finish are short
  std::vector<std::size_t> order(cases.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cases[a].ratio < cases[b].ratio; });
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex print;
  const auto t0 = std::chrono::steady_clock::now();
  const auto worker = [&] {
    for (std::size_t k = next++; k < order.size(); k = next++) {
      SweepCase& c = cases[order[k]];
      try {
        const fs::path dir = out / "cases" / c.name;
        fs::create_directories(dir);
        write_text_atomic(dir / "scenario.resolved.toml",
                          resolved_toml(c.scenario, icedem::version));
        const BendingRun r = run_bending_test(c.scenario, dir, {false, -1, {}});
        c.result = r.result;
        c.wall = r.wall;
      } catch (const std::exception& e) {
        c.error = e.what();
      }
      const int n = ++done;
      if (finished) {
        const std::lock_guard<std::mutex> lock(print);
        finished(n, static_cast<int>(cases.size()), seconds_since(t0), c);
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
  for (const SweepCase& c : cases) {
    if (!c.error.empty()) {
      throw std::runtime_error(fmt::format("case {}: {} (the other tests are in {})", c.name,
                                           c.error, (out / "sweep.csv").string()));
    }
  }

  // the fit, over the tests in which the beam failed, at the modelled D/h (1 / layers)
  std::vector<double> x, y;
  for (const SweepCase& c : cases) {
    if (!c.result.failed) {
      if (note)
        note(fmt::format("case {} did not fail ({}); left out of the fit", c.name,
                         c.result.stop_reason));
      continue;
    }
    x.push_back(modelled_ratio(c));
    y.push_back(c.result.flexural_strength);
  }
  StrengthFit& fit = outcome.fit;
  try {
    fit = fit_strength(x, y, bond0);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(
        fmt::format("no fit: {} (the tests are in {})", e.what(), (out / "sweep.csv").string()));
  }
  const Scenario& base = cases.front().scenario;
  fit.settings = settings_text(base);
  fit.packing = packing_name(base.ice.packing);
  fit.size_dispersion = base.ice.size_dispersion;
  fit.strength_distribution = scenario_detail::name_of(
      base.bond.strength_distribution, scenario_detail::strength_distribution_names);
  fit.strength_shape = base.bond.strength_shape();
  fit.spread = pooled_spread(x, y);
  fit.seeds = static_cast<int>(o.seeds.size());
  write_text_atomic(out / "sweep.csv", sweep_csv(cases, &fit, bond0));
  write_text_atomic(out / "fit.json", strength_fit_json(fit));
  outcome.table = sweep_table(cases, fit, bond0);
  write_text_atomic(out / "sweep.md", outcome.table);
  nlohmann::ordered_json info;
  info["icedem_version"] = icedem::version;
  info["scenario"] = sweep.base_name;
  info["set"] = o.sets;
  info["sizes_m"] = o.sizes;
  info["diameter_ratios"] = o.ratios;
  info["jobs"] = jobs;
  info["seeds"] = o.seeds;
  info["min_width_diameters"] =
      o.min_width > 0.0 ? o.min_width : default_min_width(cases.front().scenario.ice.packing);
  info["wall_time_s"] = seconds_since(t0);
  write_text_atomic(out / "sweep.json", info.dump(2) + "\n");
  return outcome;
}

int plot_sweep(const fs::path& out, const std::string& python) {
  return run_script(python, sweep_plot_script, {out.string()});
}

}  // namespace icedem
