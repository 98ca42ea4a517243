// Statistics across the runs of an ensemble: Student's t distribution (its CDF through the
// regularized incomplete beta function, its quantiles by bisection; no table) and the mean,
// standard deviation and confidence interval of a sample.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace icedem {

// I_x(a, b), the regularized incomplete beta function, for a, b > 0 and x in [0, 1] (continued
// fraction by the modified Lentz method). Throws std::invalid_argument outside that domain.
double regularized_incomplete_beta(double a, double b, double x);

// P(T <= t) for Student's t with `df` > 0 degrees of freedom.
double student_t_cdf(double t, double df);

// The t with P(T <= t) = p, for p in (0, 1) and df > 0 (to about 1e-12 relative).
double student_t_quantile(double p, double df);

// A sample's mean, standard deviation (n - 1) and the two-sided confidence interval of its mean,
// mean +- t_{(1 + level) / 2, n - 1} s / sqrt(n). Non-finite values are left out (counted in
// `missing`). Fewer than 2 values: no standard deviation or interval (NaN); none: no mean.
struct SampleSummary {
  std::size_t n = 0, missing = 0;
  double mean = NAN, std_dev = NAN;
  double level = 0.95;
  double half_width = NAN, low = NAN, high = NAN;
};
SampleSummary summarize_sample(const std::vector<double>& values, double level = 0.95);

// The difference of the means of two samples, b - a, with the two-sided confidence interval of
// Welch's t (unequal variances): difference +- t_{(1 + level) / 2, df} sqrt(s_a^2 / n_a +
// s_b^2 / n_b), df by Welch-Satterthwaite. Non-finite values are left out. Fewer than 2 values
// on either side: no interval (NaN); no scatter on either side: half width 0 and df infinite.
struct WelchDifference {
  std::size_t n_a = 0, n_b = 0;
  double difference = NAN, half_width = NAN, df = NAN;
  double level = 0.95;
};
WelchDifference welch_difference(const std::vector<double>& a, const std::vector<double>& b,
                                 double level = 0.95);

// The p-quantile (p in [0, 1]) of the values by linear interpolation between order statistics
// (the "type 7" rule of R and numpy's default); NaN for no values.
double quantile(std::vector<double> values, double p);

}  // namespace icedem
