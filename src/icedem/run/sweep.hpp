// The bond-strength calibration sweep (`icedem calibrate sweep`): virtual three-point bending
// tests over D/h for several specimen sizes, run in parallel (one thread each), and the fit
// sigma_f = a exp(-D/h / b) + c over them (strength_fit.hpp), written as sweep.csv, fit.json,
// sweep.md and sweep.json into a folder (a subfolder per test under cases/).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "icedem/calibration/bending.hpp"
#include "icedem/calibration/strength_fit.hpp"
#include "icedem/scenario/scenario.hpp"

namespace icedem {

struct SweepOptions {
  std::string scenario;                      // base bending scenario file; "": the built-in one
  std::vector<std::string> sets;             // KEY=VALUE overrides of every case
  std::vector<double> sizes{0.1, 0.2, 0.3};  // L = b = h [m]
  std::vector<double> ratios{1.0,     1.0 / 2, 1.0 / 3, 1.0 / 4, 1.0 / 5,
                             1.0 / 6, 1.0 / 7, 1.0 / 8, 1.0 / 9, 1.0 / 10};
  int jobs = 0;  // tests at once; 0: the number of cores
  // run.seed of each test: several seeds repeat every (size, ratio) case with another random
  // packing or strength draw (for lattices without strength scatter the repeats are identical)
  std::vector<std::uint64_t> seeds{1};
  // specimen width b = max(L, min_width x D); 0: automatic, 1 for the lattices (a square
  // section) and 10 for random packing (a random specimen one or two particles wide is a chain
  // of particles, not a sample of the packing)
  double min_width = 0.0;
};

// The automatic min_width for a packing.
double default_min_width(Packing packing);

struct SweepCase {
  double size = 0.0, ratio = 0.0;
  std::uint64_t seed = 1;
  std::string name;  // its folder under cases/
  Scenario scenario;
  BendingResult result;
  double wall = 0.0;
  std::string error;  // why the test failed to run, if it did
};

struct Sweep {
  SweepOptions options;
  std::string base_name;  // where the base scenario came from
  int jobs = 1;
  std::vector<SweepCase> cases;
};

// Reads every case (and builds its test) before anything runs. Throws InputError naming the
// option or key for a sweep that cannot be run.
Sweep plan_sweep(const SweepOptions& o);

struct SweepOutcome {
  StrengthFit fit;
  std::string table;  // sweep.md
};

// Makes `out` ready for a sweep's results: an earlier sweep's folder is replaced only with
// `force` (prepare_output_folder). Throws InputError naming --out.
void prepare_sweep_folder(const std::filesystem::path& out, bool force);

// Runs the tests into `out` (prepared by prepare_sweep_folder); `finished(done, total,
// elapsed_s, case)` is called as each test ends (from the worker threads, one at a time), and
// `note(text)` for each test left out of the fit (before the fit is made). Throws
// std::runtime_error when a test or the fit fails (sweep.csv is written first).
SweepOutcome run_sweep(Sweep& sweep, const std::filesystem::path& out,
                       const std::function<void(int, int, double, const SweepCase&)>& finished,
                       const std::function<void(const std::string&)>& note);

// Draws sweep.png from a sweep folder's results with the built-in sweep_plot.py; returns the
// script's exit status.
int plot_sweep(const std::filesystem::path& out, const std::string& python);

}  // namespace icedem
