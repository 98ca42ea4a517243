// Student's t distribution and the summary of a sample (analysis/statistics.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "icedem/analysis/statistics.hpp"

namespace icedem {
namespace {

TEST(StudentT, CdfMatchesTheClosedFormsOfOneAndTwoDegreesOfFreedom) {
  for (double t : {-30.0, -3.0, -1.0, -0.2, 0.0, 0.5, 1.0, 2.5, 12.7, 100.0}) {
    // df = 1 is Cauchy's distribution, df = 2 has F(t) = 1/2 + t / (2 sqrt(2 + t^2))
    EXPECT_NEAR(student_t_cdf(t, 1.0), 0.5 + std::atan(t) / std::numbers::pi, 1e-13) << t;
    EXPECT_NEAR(student_t_cdf(t, 2.0), 0.5 + t / (2.0 * std::sqrt(2.0 + t * t)), 1e-13) << t;
  }
}

TEST(StudentT, QuantilesMatchTheTables) {
  // t_{0.975, df} (and t_{0.995, 4}), to the 9 or 10 digits of the printed tables
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.7062047362, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.30265272975, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 3), 3.18244630528, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.77644510520, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.26215716280, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.04227245630, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.995, 4), 4.60409487142, 1e-10);
  // the normal distribution's 1.959964 in the limit
  EXPECT_NEAR(student_t_quantile(0.975, 1e7), 1.95996398454, 1e-6);
  // symmetric, and the inverse of the CDF
  EXPECT_DOUBLE_EQ(student_t_quantile(0.025, 5), -student_t_quantile(0.975, 5));
  EXPECT_EQ(student_t_quantile(0.5, 3), 0.0);
  for (double p : {0.6, 0.9, 0.99, 0.9999}) {
    EXPECT_NEAR(student_t_cdf(student_t_quantile(p, 7.5), 7.5), p, 1e-12) << p;
  }
  EXPECT_THROW((void)student_t_quantile(1.0, 3), std::invalid_argument);
  EXPECT_THROW((void)student_t_quantile(0.9, 0), std::invalid_argument);
}

TEST(SampleSummary, MeanStdAndTheStudentInterval) {
  // 1..5: mean 3, s = sqrt(2.5), half width t_{0.975,4} s / sqrt(5)
  const SampleSummary s = summarize_sample({1, 2, 3, 4, 5, NAN});
  EXPECT_EQ(s.n, 5u);
  EXPECT_EQ(s.missing, 1u);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.std_dev, std::sqrt(2.5));
  EXPECT_NEAR(s.half_width, 2.77644510520 * std::sqrt(2.5) / std::sqrt(5.0), 1e-9);
  EXPECT_NEAR(s.low, 3.0 - s.half_width, 1e-15);
  EXPECT_NEAR(s.high, 3.0 + s.half_width, 1e-15);
  const SampleSummary one = summarize_sample({4.0});
  EXPECT_EQ(one.mean, 4.0);
  EXPECT_TRUE(std::isnan(one.std_dev));
  EXPECT_TRUE(std::isnan(one.half_width));
  EXPECT_TRUE(std::isnan(summarize_sample({}).mean));
}

TEST(SampleSummary, Quantiles) {
  EXPECT_EQ(quantile({3, 1, 2, 4}, 0.5), 2.5);
  EXPECT_EQ(quantile({3, 1, 2, 4}, 0.0), 1.0);
  EXPECT_EQ(quantile({3, 1, 2, 4}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile({0, 10}, 0.25), 2.5);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

}  // namespace
}  // namespace icedem
