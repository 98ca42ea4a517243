// The flexural strength of the bonded lattice against the diameter ratio D_bar = D / h, fitted
// as sigma_f = a exp(-D_bar / b) + c (the form of the paper's Eq. 4), and the calibration rule
// of its Eq. 6: sigma_b = sigma_b0 / sigma_f(D_bar) x sigma_f(ice).
#pragma once

#include <string>
#include <vector>

namespace icedem {

struct StrengthFit {
  double a = 0.0;                                 // [Pa]
  double b = 0.0;                                 // [-]
  double c = 0.0;                                 // [Pa]
  double reference_bond_strength = 0.0;           // sigma_b0 of the bending tests [Pa]
  double min_ratio = 0.0, max_ratio = 0.0;        // D_bar range of the tests [-]
  double rms_residual = 0.0, max_residual = 0.0;  // [Pa]
  int points = 0;
  std::string settings;  // what the tests held fixed (packing, stiffnesses), in words
  std::string source;    // where the fit was read from

  [[nodiscard]] double at(double ratio) const;  // sigma_f [Pa]
  // Eq. 6 (linear in the bond strength, which the tests confirm) [Pa]
  [[nodiscard]] double bond_strength(double ice_flexural_strength, double ratio) const;
};

// Least squares over (ratio, sigma_f) points: for each b the best a and c are linear, so b is
// found by a bracketing search of the residual over b in [b_lo, b_hi] (log scale). Throws
// std::invalid_argument for fewer than three points or fewer than three distinct ratios.
StrengthFit fit_strength(const std::vector<double>& ratio, const std::vector<double>& sigma,
                         double reference_bond_strength, double b_lo = 0.01, double b_hi = 10.0);

// The fit written by `icedem calibrate sweep` (fit.json). Throws std::runtime_error naming the
// file and the missing or bad field.
StrengthFit read_strength_fit(const std::string& file);
StrengthFit parse_strength_fit(const std::string& json_text, const std::string& source);
std::string strength_fit_json(const StrengthFit& fit);

// The tool's own fit: the default sweep's fit.json, built into the program.
const StrengthFit& builtin_strength_fit();

}  // namespace icedem
