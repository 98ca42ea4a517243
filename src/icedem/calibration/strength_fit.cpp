#include "icedem/calibration/strength_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

namespace icedem {

extern const char* const builtin_fit_json;  // generated from data/calibration/fit.json

double StrengthFit::at(double ratio) const { return a * std::exp(-ratio / b) + c; }

double StrengthFit::bond_strength(double ice_flexural_strength, double ratio) const {
  return reference_bond_strength / at(ratio) * ice_flexural_strength;
}

namespace {

struct Linear {
  double a, c, sse;
};

// best a, c for a fixed b, and the sum of squared residuals
Linear solve(const std::vector<double>& x, const std::vector<double>& y, double b) {
  double n = 0, se = 0, see = 0, sy = 0, sey = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double e = std::exp(-x[k] / b);
    n += 1;
    se += e;
    see += e * e;
    sy += y[k];
    sey += e * y[k];
  }
  const double det = n * see - se * se;
  Linear l{};
  l.a = (n * sey - se * sy) / det;
  l.c = (see * sy - se * sey) / det;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double r = l.a * std::exp(-x[k] / b) + l.c - y[k];
    l.sse += r * r;
  }
  return l;
}

}  // namespace

StrengthFit fit_strength(const std::vector<double>& ratio, const std::vector<double>& sigma,
                         double reference_bond_strength, double b_lo, double b_hi) {
  if (ratio.size() != sigma.size() || ratio.size() < 3 ||
      std::set<double>(ratio.begin(), ratio.end()).size() < 3) {
    throw std::invalid_argument("the fit needs at least three different diameter ratios");
  }
  // scan on a log grid, then refine around the best point by golden sections
  const int grid = 400;
  double best_b = b_lo, best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= grid; ++k) {
    const double b = b_lo * std::pow(b_hi / b_lo, static_cast<double>(k) / grid);
    const double sse = solve(ratio, sigma, b).sse;
    if (sse < best) best = sse, best_b = b;
  }
  const double step = std::pow(b_hi / b_lo, 1.0 / grid);
  double lo = std::log(std::max(b_lo, best_b / step)), hi = std::log(std::min(b_hi, best_b * step));
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  const auto sse_at = [&](double log_b) { return solve(ratio, sigma, std::exp(log_b)).sse; };
  for (int it = 0; it < 100; ++it) {
    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (sse_at(m1) < sse_at(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  StrengthFit f;
  f.b = std::exp(0.5 * (lo + hi));
  const Linear l = solve(ratio, sigma, f.b);
  f.a = l.a;
  f.c = l.c;
  f.reference_bond_strength = reference_bond_strength;
  f.points = static_cast<int>(ratio.size());
  f.min_ratio = *std::min_element(ratio.begin(), ratio.end());
  f.max_ratio = *std::max_element(ratio.begin(), ratio.end());
  for (std::size_t k = 0; k < ratio.size(); ++k) {
    const double r = f.at(ratio[k]) - sigma[k];
    f.max_residual = std::max(f.max_residual, std::fabs(r));
  }
  f.rms_residual = std::sqrt(l.sse / static_cast<double>(ratio.size()));
  return f;
}

std::string strength_fit_json(const StrengthFit& f) {
  nlohmann::ordered_json j;
  j["form"] = "sigma_f = a exp(-D_bar / b) + c, D_bar = particle diameter / specimen thickness";
  j["a_Pa"] = f.a;
  j["b"] = f.b;
  j["c_Pa"] = f.c;
  j["reference_bond_strength_Pa"] = f.reference_bond_strength;
  j["min_diameter_ratio"] = f.min_ratio;
  j["max_diameter_ratio"] = f.max_ratio;
  j["points"] = f.points;
  j["rms_residual_Pa"] = f.rms_residual;
  j["max_residual_Pa"] = f.max_residual;
  j["settings"] = f.settings;
  return j.dump(2) + "\n";
}

StrengthFit parse_strength_fit(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(
        fmt::format("{}: not a fit file (malformed JSON: {})", source, e.what()));
  }
  const auto num = [&](const char* key) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_number()) {
      throw std::runtime_error(
          fmt::format("{}: not a fit file: '{}' is missing or not a number", source, key));
    }
    const double v = j[key].get<double>();
    if (!std::isfinite(v))
      throw std::runtime_error(fmt::format("{}: '{}' is not finite", source, key));
    return v;
  };
  StrengthFit f;
  f.a = num("a_Pa");
  f.b = num("b");
  f.c = num("c_Pa");
  f.reference_bond_strength = num("reference_bond_strength_Pa");
  f.min_ratio = num("min_diameter_ratio");
  f.max_ratio = num("max_diameter_ratio");
  f.rms_residual = num("rms_residual_Pa");
  f.max_residual = num("max_residual_Pa");
  f.points = static_cast<int>(num("points"));
  if (!(f.b > 0.0) || !(f.reference_bond_strength > 0.0) || !(f.min_ratio > 0.0) ||
      !(f.max_ratio >= f.min_ratio)) {
    throw std::runtime_error(
        fmt::format("{}: b, the reference bond strength and the ratio range "
                    "must be positive",
                    source));
  }
  for (double r : {f.min_ratio, 0.5 * (f.min_ratio + f.max_ratio), f.max_ratio}) {
    if (!(f.at(r) > 0.0) || !std::isfinite(f.at(r))) {
      throw std::runtime_error(fmt::format(
          "{}: the fit gives sigma_f = {} Pa at D/h = {}: not a strength", source, f.at(r), r));
    }
  }
  if (j.contains("settings") && j["settings"].is_string()) f.settings = j["settings"];
  f.source = source;
  return f;
}

StrengthFit read_strength_fit(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the fit file", file));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_strength_fit(text.str(), file);
}

const StrengthFit& builtin_strength_fit() {
  static const StrengthFit fit = parse_strength_fit(builtin_fit_json, "the built-in fit");
  return fit;
}

}  // namespace icedem
