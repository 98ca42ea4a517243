#include "icedem/calibration/strength_fit.hpp"

#include "icedem/calibration/builtin_fit.hpp"
#include "icedem/io/input_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

namespace icedem {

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
  const std::size_t distinct = std::set<double>(ratio.begin(), ratio.end()).size();
  if (ratio.size() != sigma.size() || ratio.empty() || distinct == 2) {
    throw std::invalid_argument(
        "the fit needs one diameter ratio (its mean) or at least three different ones");
  }
  if (distinct == 1) {  // one D/h: the fit is the tests' mean there, a = 0
    StrengthFit f;
    f.b = 1.0;
    for (double v : sigma) f.c += v / static_cast<double>(sigma.size());
    double sse = 0.0;
    for (double v : sigma) {
      sse += (v - f.c) * (v - f.c);
      f.max_residual = std::max(f.max_residual, std::fabs(v - f.c));
    }
    f.rms_residual = std::sqrt(sse / static_cast<double>(sigma.size()));
    f.reference_bond_strength = reference_bond_strength;
    f.points = static_cast<int>(ratio.size());
    f.min_ratio = f.max_ratio = ratio.front();
    return f;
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
  j["spread_Pa"] = f.spread;
  j["seeds"] = f.seeds;
  j["packing"] = f.packing;
  j["size_dispersion"] = f.size_dispersion;
  j["strength_distribution"] = f.strength_distribution;
  j["strength_shape"] = f.strength_shape;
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
  // written since the sweep took several seeds: older fits have one test per case
  if (j.contains("spread_Pa")) f.spread = num("spread_Pa");
  if (j.contains("seeds")) f.seeds = static_cast<int>(num("seeds"));
  // older fits name their packing only at the start of the settings, and had no scatter
  const auto string_field = [&](const char* key, std::string fallback) {
    if (!j.contains(key)) return fallback;
    if (!j[key].is_string()) {
      throw std::runtime_error(fmt::format("{}: '{}' is not a string", source, key));
    }
    return j[key].get<std::string>();
  };
  f.packing = string_field("packing", f.settings.substr(0, f.settings.find(" packing")));
  f.strength_distribution = string_field("strength_distribution", "constant");
  if (j.contains("strength_shape")) f.strength_shape = num("strength_shape");
  if (j.contains("size_dispersion")) f.size_dispersion = num("size_dispersion");
  if (f.strength_distribution != "constant" && f.strength_distribution != "weibull" &&
      f.strength_distribution != "normal") {
    throw std::runtime_error(
        fmt::format("{}: strength_distribution '{}' is not constant, weibull or normal", source,
                    f.strength_distribution));
  }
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

std::string scatter_description(std::string_view distribution, double shape) {
  if (distribution == "weibull")
    return fmt::format("Weibull bond strengths (modulus {:.4g})", shape);
  if (distribution == "normal") return fmt::format("normal bond strengths (CV {:.4g})", shape);
  return "identical bond strengths";
}

double pooled_spread(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<std::size_t> order(x.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  double ss = 0.0;
  std::size_t dof = 0;
  for (std::size_t k = 0; k < order.size();) {
    std::size_t e = k + 1;
    while (e < order.size() &&
           std::fabs(x[order[e]] - x[order[k]]) <= 1e-9 * std::fabs(x[order[k]])) {
      ++e;
    }
    double mean = 0.0;
    for (std::size_t m = k; m < e; ++m) mean += y[order[m]];
    mean /= static_cast<double>(e - k);
    for (std::size_t m = k; m < e; ++m) ss += (y[order[m]] - mean) * (y[order[m]] - mean);
    dof += e - k - 1;
    k = e;
  }
  return dof > 0 ? std::sqrt(ss / static_cast<double>(dof)) : 0.0;
}

const std::vector<StrengthFit>& builtin_strength_fits() {
  static const std::vector<StrengthFit> fits = [] {
    std::vector<StrengthFit> v;
    for (const BuiltinFitText& t : builtin_fit_texts()) {
      v.push_back(parse_strength_fit(t.json, std::string("the built-in fit ") + t.file));
    }
    return v;
  }();
  return fits;
}

const StrengthFit& builtin_strength_fit() { return builtin_strength_fits().front(); }

const StrengthFit* find_builtin_fit(std::string_view packing, double size_dispersion,
                                    std::string_view distribution, double shape,
                                    double diameter_ratio) {
  const StrengthFit* first = nullptr;
  for (const StrengthFit& f : builtin_strength_fits()) {
    if (f.packing == packing && f.size_dispersion == size_dispersion &&
        f.strength_distribution == distribution &&
        std::fabs(f.strength_shape - shape) <= 1e-9 * std::fabs(shape)) {
      if (f.covers(diameter_ratio)) return &f;
      if (first == nullptr) first = &f;
    }
  }
  return first;
}

const StrengthFit* find_builtin_fit_file(std::string_view name) {
  const std::vector<StrengthFit>& fits = builtin_strength_fits();
  const std::vector<BuiltinFitText>& texts = builtin_fit_texts();
  for (std::size_t k = 0; k < texts.size(); ++k) {
    if (std::filesystem::path(texts[k].file).filename() == name) return &fits[k];
  }
  return nullptr;
}

nlohmann::ordered_json bond_strength_answer(const BondStrengthQuery& q) {
  if (!(q.flexural_strength > 0.0) || !std::isfinite(q.flexural_strength)) {
    throw InputError("", 0, q.flexural_key,
                     fmt::format("must be a positive stress, not {} Pa", q.flexural_strength));
  }
  if (!(q.diameter_ratio > 0.0) || !std::isfinite(q.diameter_ratio)) {
    throw InputError("", 0, q.ratio_key, "must be a positive number D/h");
  }
  if (!(q.size_dispersion >= 0.0 && q.size_dispersion <= 0.5)) {
    throw InputError("", 0, q.dispersion_key,
                     fmt::format("{} is outside [0, 0.5]", q.size_dispersion));
  }
  if (!(q.weibull_modulus >= 0.0) || !std::isfinite(q.weibull_modulus)) {
    throw InputError(
        "", 0, q.weibull_key,
        fmt::format("must be 0 (identical bonds) or a Weibull modulus, not {}", q.weibull_modulus));
  }
  const std::string distribution = q.weibull_modulus > 0.0 ? "weibull" : "constant";
  StrengthFit fit;
  if (q.fit_file.empty()) {
    const StrengthFit* builtin = find_builtin_fit(q.packing, q.size_dispersion, distribution,
                                                  q.weibull_modulus, q.diameter_ratio);
    if (builtin == nullptr) {
      throw InputError("", 0, q.packing_key,
                       fmt::format("no fit is built in for {} packing, size dispersion {:g}, "
                                   "with {}",
                                   q.packing, q.size_dispersion,
                                   scatter_description(distribution, q.weibull_modulus)));
    }
    fit = *builtin;
  } else {
    try {
      fit = read_strength_fit(q.fit_file);
    } catch (const std::runtime_error& e) {
      throw InputError("", 0, q.fit_key, e.what());
    }
  }
  if (!fit.covers(q.diameter_ratio)) {
    throw InputError("", 0, q.ratio_key,
                     fmt::format("{} is outside the range of the fit's bending tests, {:.4g} to "
                                 "{:.4g}",
                                 q.diameter_ratio, fit.min_ratio, fit.max_ratio));
  }
  nlohmann::ordered_json j;
  j["bond_strength_Pa"] = fit.bond_strength(q.flexural_strength, q.diameter_ratio);
  j["flexural_strength_Pa"] = q.flexural_strength;
  j["diameter_ratio"] = q.diameter_ratio;
  j["fitted_flexural_strength_Pa"] = fit.at(q.diameter_ratio);
  j["rule"] = "bond strength = reference bond strength / fitted sigma_f(D/h) x ice sigma_f (Eq. 6)";
  j["fit"] = {{"packing", fit.packing},
              {"size_dispersion", fit.size_dispersion},
              {"strength_distribution", fit.strength_distribution},
              {"strength_shape", fit.strength_shape},
              {"a_Pa", fit.a},
              {"b", fit.b},
              {"c_Pa", fit.c},
              {"reference_bond_strength_Pa", fit.reference_bond_strength},
              {"min_diameter_ratio", fit.min_ratio},
              {"max_diameter_ratio", fit.max_ratio},
              {"rms_residual_Pa", fit.rms_residual},
              {"spread_Pa", fit.spread},
              {"settings", fit.settings},
              {"source", fit.source}};
  return j;
}

}  // namespace icedem
