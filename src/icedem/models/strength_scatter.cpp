#include "icedem/models/strength_scatter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace icedem {

namespace {

// splitmix64's finaliser (Steele, Lea & Flood 2014): a bijection of 64-bit words that mixes well.
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// keeps the strength stream apart from other uses of the seed (the sheet's dispersion)
constexpr std::uint64_t kStream = 0x626f6e642d737472ull;  // "bond-str"

}  // namespace

double strength_uniform(std::uint64_t seed, std::uint32_t a, std::uint32_t b) {
  const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
  const std::uint64_t h = mix64(mix64(seed ^ kStream) ^ ((hi << 32) | lo));
  // the upper 53 bits, centred in their interval: strictly inside (0, 1)
  return (static_cast<double>(h >> 11) + 0.5) * 0x1p-53;
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z * std::numbers::sqrt2 * 0.5); }

// Acklam's rational approximation (relative error 1.15e-9), refined by one Halley step on erfc.
double normal_quantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x = 0.0;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - p_low) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double e = normal_cdf(x) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double weibull_scale(double m) { return std::exp(-std::lgamma(1.0 + 1.0 / m)); }

double normal_truncated_mean(double cv) {
  const double a = 1.0 / cv;
  const double phi = std::exp(-0.5 * a * a) / std::sqrt(2.0 * std::numbers::pi);
  return 1.0 + cv * phi / normal_cdf(a);
}

double strength_factor(const StrengthScatter& d, double u) {
  switch (d.distribution) {
    case StrengthDistribution::weibull: {
      // F^-1(u) = s (-ln(1 - u))^(1/m), in logarithms so that a small m does not overflow
      const double m = d.weibull_modulus;
      return std::exp(std::log(-std::log1p(-u)) / m - std::lgamma(1.0 + 1.0 / m));
    }
    case StrengthDistribution::normal: {
      // X ~ N(1, cv^2) conditioned on X > 0: P(X > x) = u Phi(1/cv) (the same law as redrawing
      // until positive), then divided by the mean of that law
      const double cv = d.cv;
      const double x = 1.0 - cv * normal_quantile(u * normal_cdf(1.0 / cv));
      return std::max(x, 1e-12) / normal_truncated_mean(cv);
    }
    case StrengthDistribution::constant:
      break;
  }
  return 1.0;
}

double strength_factor_cdf(const StrengthScatter& d, double f) {
  switch (d.distribution) {
    case StrengthDistribution::weibull:
      if (!(f > 0.0)) return 0.0;
      return -std::expm1(-std::pow(f / weibull_scale(d.weibull_modulus), d.weibull_modulus));
    case StrengthDistribution::normal: {
      if (!(f > 0.0)) return 0.0;
      const double cv = d.cv, below = normal_cdf(-1.0 / cv);
      const double x = f * normal_truncated_mean(cv);
      return (normal_cdf((x - 1.0) / cv) - below) / (1.0 - below);
    }
    case StrengthDistribution::constant:
      break;
  }
  return f < 1.0 ? 0.0 : 1.0;
}

void draw_bond_strengths(const StrengthScatter& d, const std::vector<std::uint32_t>& ids,
                         BondStore& bonds) {
  const std::size_t nb = bonds.size();
  bonds.strength.assign(nb, 1.0);
  if (!d.scattered()) return;
  for (std::size_t b = 0; b < nb; ++b) {
    bonds.strength[b] =
        strength_factor(d, strength_uniform(d.seed, ids[bonds.i[b]], ids[bonds.j[b]]));
  }
}

StrengthSummary summarize_strengths(const BondStore& bonds) {
  StrengthSummary s;
  s.count = bonds.strength.size();
  if (s.count == 0) return s;
  s.min = s.max = bonds.strength.front();
  double sum = 0.0;
  for (double f : bonds.strength) {
    sum += f;
    s.min = std::min(s.min, f);
    s.max = std::max(s.max, f);
  }
  s.mean = sum / static_cast<double>(s.count);
  return s;
}

}  // namespace icedem
