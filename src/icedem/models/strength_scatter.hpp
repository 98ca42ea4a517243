// Bond strength scatter: one random factor per bond that scales its tensile and shear strength
// (docs/models.md, "Bond strength scatter"). The factor has mean 1, so the mean bond strength is
// the scenario's. Each factor is drawn by inverting the distribution's CDF at a uniform that is a
// counter-based hash of (seed, the stable ids of the bond's two particles): the same seed gives
// the same strengths whatever the thread count or the order in which bonds were created.
#pragma once

#include <cstdint>
#include <vector>

#include "icedem/core/bonds.hpp"

namespace icedem {

enum class StrengthDistribution : std::uint8_t {
  constant,  // every factor is exactly 1
  weibull,   // F(f) = 1 - exp(-(f / s)^m), s = 1 / Gamma(1 + 1/m)
  normal,    // N(1, cv^2) truncated at zero, divided by its mean (see normal_truncated_mean)
};

struct StrengthScatter {
  StrengthDistribution distribution = StrengthDistribution::constant;
  double weibull_modulus = 0.0;  // m in [min_weibull_modulus, max_weibull_modulus] (weibull)
  double cv = 0.0;               // coefficient of variation of the untruncated normal (normal)
  std::uint64_t seed = 1;        // run.seed

  [[nodiscard]] bool scattered() const { return distribution != StrengthDistribution::constant; }
};

// The largest coefficient of variation accepted for the normal distribution.
inline constexpr double max_strength_cv = 0.5;
// The Weibull moduli accepted. At m = 1 (the exponential law, a coefficient of variation of 1)
// the factors of a sheet still average 1; below it the law's tail holds most of its mean (at
// m = 0.001 every drawn factor is 0 in double precision). At m = 1000 the factors are within
// 0.2 % of 1: a larger modulus is "constant".
inline constexpr double min_weibull_modulus = 1.0;
inline constexpr double max_weibull_modulus = 1000.0;

// The uniform in (0, 1) of the bond between the particles with stable ids a and b (either order).
[[nodiscard]] double strength_uniform(std::uint64_t seed, std::uint32_t a, std::uint32_t b);

// The strength factor at the uniform u in (0, 1) (inverse CDF); always > 0.
[[nodiscard]] double strength_factor(const StrengthScatter& d, double u);

// The CDF of the strength factor at f (for tests and checks).
[[nodiscard]] double strength_factor_cdf(const StrengthScatter& d, double f);

// The Weibull scale s = 1 / Gamma(1 + 1/m) that gives the mean 1.
[[nodiscard]] double weibull_scale(double m);

// The mean of N(1, cv^2) truncated to (0, inf): 1 + cv phi(1/cv) / Phi(1/cv).
[[nodiscard]] double normal_truncated_mean(double cv);

// The standard normal CDF and its inverse (p in (0, 1); accurate to a few ulp).
[[nodiscard]] double normal_cdf(double z);
[[nodiscard]] double normal_quantile(double p);

// Sets bonds.strength: one factor per bond from the stable ids of its particles (`ids`, indexed
// by particle). "constant" sets every factor to exactly 1.
void draw_bond_strengths(const StrengthScatter& d, const std::vector<std::uint32_t>& ids,
                         BondStore& bonds);

// The realised factors of a bond store (all bonds, intact or not).
struct StrengthSummary {
  std::size_t count = 0;
  double mean = 0.0, min = 0.0, max = 0.0;
};
[[nodiscard]] StrengthSummary summarize_strengths(const BondStore& bonds);

}  // namespace icedem
