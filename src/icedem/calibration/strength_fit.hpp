// The flexural strength of the bonded lattice against the diameter ratio D_bar = D / h, fitted
// as sigma_f = a exp(-D_bar / b) + c (the form of the paper's Eq. 4), and the calibration rule
// of its Eq. 6: sigma_b = sigma_b0 / sigma_f(D_bar) x sigma_f(ice).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace icedem {

struct StrengthFit {
  double a = 0.0;                           // [Pa]
  double b = 0.0;                           // [-]
  double c = 0.0;                           // [Pa]
  double reference_bond_strength = 0.0;     // sigma_b0 of the bending tests [Pa]
  double min_ratio = 0.0, max_ratio = 0.0;  // D_bar range of the tests [-]
  // Whether D_bar lies in the tests' range (to a relative 1e-9).
  [[nodiscard]] bool covers(double d_bar) const {
    return d_bar >= min_ratio * (1.0 - 1e-9) && d_bar <= max_ratio * (1.0 + 1e-9);
  }
  double rms_residual = 0.0, max_residual = 0.0;  // [Pa]
  int points = 0;
  // pooled standard deviation of the tests that share a D/h (over sizes and seeds) [Pa]: the
  // scatter of a random packing's strength that no fit can remove (0: one test per ratio)
  double spread = 0.0;
  int seeds = 1;         // seeds per (size, ratio) case
  std::string settings;  // what the tests held fixed (packing, stiffnesses), in words
  // the sheet the fit is for: a scenario may use it only with the same packing and the same
  // bond-strength scatter (which lowers a sheet's strength below that of identical bonds)
  std::string packing;                             // "square", "hexagonal", "random"
  double size_dispersion = 0.0;                    // ice.size_dispersion of the tests
  std::string strength_distribution = "constant";  // "constant", "weibull", "normal"
  double strength_shape = 0.0;                     // Weibull modulus or normal CV; 0: constant
  std::string source;                              // where the fit was read from

  [[nodiscard]] double at(double ratio) const;  // sigma_f [Pa]
  // Eq. 6 (linear in the bond strength, which the tests confirm) [Pa]
  [[nodiscard]] double bond_strength(double ice_flexural_strength, double ratio) const;
};

// Least squares over (ratio, sigma_f) points: for each b the best a and c are linear, so b is
// found by a bracketing search of the residual over b in [b_lo, b_hi] (log scale). With a single
// ratio (several tests at one D/h) the fit is their mean, a = 0: valid at that ratio only.
// Throws std::invalid_argument for no points or two distinct ratios.
StrengthFit fit_strength(const std::vector<double>& ratio, const std::vector<double>& sigma,
                         double reference_bond_strength, double b_lo = 0.01, double b_hi = 10.0);

// The fit written by `icedem calibrate sweep` (fit.json). Throws std::runtime_error naming the
// file and the missing or bad field.
StrengthFit read_strength_fit(const std::string& file);
StrengthFit parse_strength_fit(const std::string& json_text, const std::string& source);
std::string strength_fit_json(const StrengthFit& fit);

// A bond-strength scatter in words, as fits and their errors name it: "identical bond strengths",
// "Weibull bond strengths (modulus 5)", "normal bond strengths (CV 0.2)".
std::string scatter_description(std::string_view distribution, double shape);

// Pooled standard deviation of y within groups of equal x (x equal to 1e-9 relative) [Pa]; 0
// when no group has two points.
double pooled_spread(const std::vector<double>& x, const std::vector<double>& y);

// The tool's own fits, built into the program: the sweeps of data/calibration/ (fit.json, the
// default sweep: square packing; fit-hexagonal.json; fit-random.json, fit-random-weibull5.json and
// fit-random-weibull5-2layers.json, fit-random-weibull5-cantilever.json, see docs/models.md
// for how each was made), in that order.
const std::vector<StrengthFit>& builtin_strength_fits();
// The default sweep's (square packing, identical bonds).
const StrengthFit& builtin_strength_fit();
// The prefix of ice.calibration that names a built-in fit by its file name instead of a file:
// "built-in:fit-random-weibull5-cantilever.json".
inline constexpr std::string_view builtin_fit_prefix = "built-in:";
// The built-in fit made from data/calibration/NAME, or nullptr when none is.
const StrengthFit* find_builtin_fit_file(std::string_view name);

// The built-in fit made for this packing, size dispersion and bond-strength scatter ("constant"
// with shape 0, "weibull" with its modulus, "normal" with its CV) whose bending tests' range of
// D/h holds diameter_ratio; where none does, the first made for these settings (whose range the
// caller then reports); nullptr where none is made for them.
const StrengthFit* find_builtin_fit(std::string_view packing, double size_dispersion,
                                    std::string_view distribution, double shape,
                                    double diameter_ratio);

// The bond strength for an ice flexural strength (`icedem calibrate bond-strength`, the Python
// module's bond_strength): Eq. 6 with a fit.json or with the built-in fit for the packing, size
// dispersion and bond-strength scatter.
struct BondStrengthQuery {
  double flexural_strength = 0.0;  // sigma_f of the ice [Pa]
  double diameter_ratio = 0.0;     // D/h [-]
  std::string fit_file;            // a sweep's fit.json; "": the built-in fit of the settings below
  std::string packing = "square";
  double size_dispersion = 0.0;
  double weibull_modulus = 0.0;  // 0: identical bonds
  // how the inputs are named in errors (the command line's options unless a caller says else)
  std::string ratio_key = "--diameter-ratio", packing_key = "--packing", fit_key = "--fit";
  std::string flexural_key = "--flexural-strength", dispersion_key = "--size-dispersion",
              weibull_key = "--weibull-modulus";
};

// The answer as JSON: bond_strength_Pa, the inputs, the fitted sigma_f at the ratio, the rule and
// the fit used. Throws InputError (naming the query's keys) for a strength that is not a
// positive finite stress, a ratio, dispersion or modulus out of range, a ratio outside the fit's
// tests, settings without a built-in fit, or a fit file that cannot be read.
nlohmann::ordered_json bond_strength_answer(const BondStrengthQuery& q);

}  // namespace icedem
