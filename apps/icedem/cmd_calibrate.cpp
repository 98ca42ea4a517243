// `icedem calibrate sweep` (the bond-strength calibration of run/sweep.hpp, with its
// plot) and `icedem calibrate bond-strength` (Eq. 6 of the paper with a fit).
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "icedem/calibration/strength_fit.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/run/bending_run.hpp"
#include "icedem/run/python.hpp"
#include "icedem/run/sweep.hpp"
#include "icedem/scenario/scenario.hpp"

namespace icedem::cli {

namespace fs = std::filesystem;

namespace {

struct SweepOpts {
  std::string out = "calibration-sweep", python;
  SweepOptions sweep;
  bool force = false, quiet = false, plot = true;
};

int run_sweep_command(SweepOpts& o) {
  Sweep sweep = plan_sweep(o.sweep);
  const fs::path out = o.out;
  prepare_sweep_folder(out, o.force);
  if (!o.quiet) {
    std::cerr << fmt::format(
        "icedem calibrate sweep: {} bending tests ({} sizes x {} ratios x {} seeds), {} "
        "at a time, into {}\n",
        sweep.cases.size(), o.sweep.sizes.size(), o.sweep.ratios.size(), o.sweep.seeds.size(),
        sweep.jobs, out.string());
  }
  const auto finished = [&o](int n, int total, double elapsed, const SweepCase& c) {
    if (o.quiet) return;
    std::cerr << fmt::format(
        "[{}/{}] {:.0f} s: L = {:.3g} m, {}\n", n, total, elapsed, c.size,
        c.error.empty() ? bending_result_line(c.scenario, c.result) : "failed: " + c.error);
  };
  const SweepOutcome r = run_sweep(sweep, out, finished, [](const std::string& note) {
    std::cerr << "icedem: note: " << note << "\n";
  });
  std::cout << r.table;
  if (o.plot) {
    const std::string python = choose_python(o.python);
    const int rc = plot_sweep(out, python);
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
  std::string flexural, fit, packing = "square";
  double ratio = 0.0, weibull_modulus = 0.0, size_dispersion = 0.0;
};

int bond_strength(const BondOpts& o) {
  BondStrengthQuery q;
  q.flexural_strength = parse_stress_option("--flexural-strength", o.flexural);
  q.diameter_ratio = o.ratio;
  q.fit_file = o.fit;
  q.packing = o.packing;
  q.size_dispersion = o.size_dispersion;
  q.weibull_modulus = o.weibull_modulus;
  std::cout << bond_strength_answer(q).dump(2) << "\n";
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
  sw->add_option("--scenario", o->sweep.scenario,
                 "Base bending scenario (default: the built-in three-point-bending.toml)");
  sw->add_option("--set", o->sweep.sets, "Override a value of every case, KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE");
  sw->add_option("--sizes", o->sweep.sizes, "Specimen sizes L = b = h [m]")
      ->delimiter(',')
      ->check(positive_number())
      ->capture_default_str();
  sw->add_option("--ratios", o->sweep.ratios,
                 "Diameter ratios D/h, numbers or fractions (default 1, 1/2, ..., 1/10)")
      ->delimiter(',')
      ->transform(fraction())
      ->check(positive_number());
  sw->add_option("--seeds", o->sweep.seeds,
                 "run.seed of the tests: each (size, ratio) case once per seed (default 1)")
      ->delimiter(',');
  sw->add_option("--min-width", o->sweep.min_width,
                 "Specimen width b = max(L, this x D) (default: 1 for the lattices, 10 for random "
                 "packing)")
      ->check(non_negative_number());
  sw->add_option("--jobs", o->sweep.jobs, "Tests run at once (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  sw->add_flag("--force", o->force, "Replace the output folder of an earlier sweep");
  sw->add_flag("--quiet", o->quiet, "No progress output");
  sw->add_flag("!--no-plot", o->plot, "Write no plot (no Python needed)");
  sw->add_option("--python", o->python, "Python interpreter with matplotlib for the plot");
  sw->callback([o, &run] { run = [o] { return run_sweep_command(*o); }; });

  auto b = std::make_shared<BondOpts>();
  auto* bs = cal->add_subcommand(
      "bond-strength", "Bond strength for an ice flexural strength (Eq. 6 with the fit), as JSON");
  bs->add_option("--flexural-strength", b->flexural, "Ice flexural strength, e.g. \"60.6 kPa\"")
      ->required();
  bs->add_option("--diameter-ratio", b->ratio, "D/h: particle diameter / ice thickness")
      ->required();
  bs->add_option("--fit", b->fit, "fit.json of a sweep (default: the built-in fit of --packing)");
  bs->add_option("--packing", b->packing, "Packing of the built-in fit")
      ->check(CLI::IsMember({"square", "hexagonal", "random"}))
      ->capture_default_str();
  bs->add_option("--size-dispersion", b->size_dispersion,
                 "Built-in fit for this ice.size_dispersion (default 0)")
      ->check(number_in(0.0, 0.5));
  bs->add_option("--weibull-modulus", b->weibull_modulus,
                 "Built-in fit for Weibull-scattered bond strengths of this modulus (default: "
                 "identical bonds)")
      ->check(non_negative_number());
  bs->callback([b, &run] { run = [b] { return bond_strength(*b); }; });
}

}  // namespace icedem::cli
