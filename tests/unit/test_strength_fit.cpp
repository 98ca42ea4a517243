// The fit sigma_f = a exp(-D_bar / b) + c and the calibration rule (the paper's Eq. 6).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "icedem/calibration/strength_fit.hpp"

namespace icedem {
namespace {

TEST(StrengthFit, RecoversTheParametersOfExactData) {
  std::vector<double> x, y;
  for (int n = 1; n <= 10; ++n) {
    x.push_back(1.0 / n);
    y.push_back(1.67e6 * std::exp(-x.back() / 0.2) + 0.23e6);  // the paper's Eq. 4
  }
  const StrengthFit f = fit_strength(x, y, 0.6e6);
  EXPECT_NEAR(f.a, 1.67e6, 1.67e6 * 1e-6);
  EXPECT_NEAR(f.b, 0.2, 0.2 * 1e-6);
  EXPECT_NEAR(f.c, 0.23e6, 0.23e6 * 1e-6);
  EXPECT_LT(f.rms_residual, 1.0);
  EXPECT_EQ(f.points, 10);
  EXPECT_DOUBLE_EQ(f.min_ratio, 0.1);
  EXPECT_DOUBLE_EQ(f.max_ratio, 1.0);
}

TEST(StrengthFit, LeastSquaresWithNoise) {
  // alternating +-1 kPa on the exact curve: the fit stays within a few kPa of it
  std::vector<double> x, y;
  for (int n = 1; n <= 10; ++n) {
    x.push_back(1.0 / n);
    y.push_back(1.0e6 * std::exp(-x.back() / 0.3) + 0.4e6 + (n % 2 == 0 ? 1e3 : -1e3));
  }
  const StrengthFit f = fit_strength(x, y, 0.6e6);
  for (double r : {0.1, 0.5, 1.0}) {
    EXPECT_NEAR(f.at(r), 1.0e6 * std::exp(-r / 0.3) + 0.4e6, 3e3) << r;
  }
  EXPECT_NEAR(f.rms_residual, 1e3, 0.2e3);
}

TEST(StrengthFit, NeedsOneOrThreeDifferentRatios) {
  EXPECT_THROW(fit_strength({0.5, 0.5, 1.0}, {1.0, 2.0, 3.0}, 1.0), std::invalid_argument);
  EXPECT_THROW(fit_strength({0.5, 1.0}, {1.0, 2.0}, 1.0), std::invalid_argument);
  EXPECT_THROW(fit_strength({}, {}, 1.0), std::invalid_argument);
}

TEST(StrengthFit, OneRatioIsTheMeanThere) {
  // repeated tests at one D/h (random sheets, several seeds): sigma_f = their mean, a = 0
  const StrengthFit f = fit_strength({1.0, 1.0, 1.0, 1.0}, {1.0e5, 1.2e5, 0.9e5, 1.1e5}, 0.6e6);
  EXPECT_DOUBLE_EQ(f.a, 0.0);
  EXPECT_NEAR(f.c, 1.05e5, 1e-9);
  EXPECT_NEAR(f.at(1.0), 1.05e5, 1e-9);
  EXPECT_EQ(f.min_ratio, 1.0);
  EXPECT_EQ(f.max_ratio, 1.0);
  EXPECT_NEAR(f.rms_residual,
              std::sqrt((0.05 * 0.05 + 0.15 * 0.15 + 0.15 * 0.15 + 0.05 * 0.05) / 4) * 1e5, 1e-6);
  EXPECT_NEAR(f.max_residual, 0.15e5, 1e-6);
  EXPECT_NEAR(f.bond_strength(60.6e3, 1.0), 0.6e6 / 1.05e5 * 60.6e3, 1e-6);
  // and the pooled spread of those tests is their standard deviation
  EXPECT_NEAR(pooled_spread({1.0, 1.0, 1.0, 1.0}, {1.0e5, 1.2e5, 0.9e5, 1.1e5}),
              std::sqrt((0.05 * 0.05 + 0.15 * 0.15 + 0.15 * 0.15 + 0.05 * 0.05) / 3) * 1e5, 1e-6);
  EXPECT_EQ(pooled_spread({0.5, 1.0}, {1.0, 2.0}), 0.0);
}

TEST(StrengthFit, EquationSixWithThePapersFit) {
  // the paper's Eq. 4 at D_bar = 1 is 0.2413 MPa: 0.6 / 0.2413 x 60.6 kPa = 0.151 MPa (the
  // paper used the asymptote 0.23 MPa and printed 0.16 MPa)
  StrengthFit f;
  f.a = 1.67e6;
  f.b = 0.2;
  f.c = 0.23e6;
  f.reference_bond_strength = 0.6e6;
  EXPECT_NEAR(f.at(1.0), 0.24125e6, 10.0);
  EXPECT_NEAR(f.bond_strength(60.6e3, 1.0), 0.1507e6, 0.0001e6);
}

TEST(StrengthFit, JsonRoundTrip) {
  StrengthFit f;
  f.a = 1.5e5;
  f.b = 0.35;
  f.c = 4.2e5;
  f.reference_bond_strength = 0.6e6;
  f.min_ratio = 0.1;
  f.max_ratio = 1.0;
  f.points = 30;
  f.rms_residual = 1234.5;
  f.max_residual = 3000.0;
  f.settings = "square packing";
  const StrengthFit g = parse_strength_fit(strength_fit_json(f), "test");
  EXPECT_EQ(g.a, f.a);
  EXPECT_EQ(g.b, f.b);
  EXPECT_EQ(g.c, f.c);
  EXPECT_EQ(g.reference_bond_strength, f.reference_bond_strength);
  EXPECT_EQ(g.min_ratio, f.min_ratio);
  EXPECT_EQ(g.max_ratio, f.max_ratio);
  EXPECT_EQ(g.points, 30);
  EXPECT_EQ(g.settings, "square packing");
  EXPECT_EQ(g.source, "test");
}

TEST(StrengthFit, BadFitFilesNameTheFileAndTheField) {
  const auto message = [](const std::string& text) {
    try {
      (void)parse_strength_fit(text, "fit.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{not json").find("fit.json: not a fit file (malformed JSON"),
            std::string::npos);
  EXPECT_NE(message(R"({"a_Pa": 1})").find("'b' is missing"), std::string::npos);
  EXPECT_NE(message(R"({"a_Pa": 1, "b": "x"})").find("'b' is missing or not a number"),
            std::string::npos);
  EXPECT_NE(message(R"({"a_Pa": 1, "b": -1, "c_Pa": 1, "reference_bond_strength_Pa": 1,
                        "min_diameter_ratio": 0.1, "max_diameter_ratio": 1, "points": 3,
                        "rms_residual_Pa": 0, "max_residual_Pa": 0})")
                .find("must be positive"),
            std::string::npos);
  // a fit that is no strength somewhere in its range
  EXPECT_NE(message(R"({"a_Pa": -2e6, "b": 0.2, "c_Pa": 1e5, "reference_bond_strength_Pa": 1,
                        "min_diameter_ratio": 0.1, "max_diameter_ratio": 1, "points": 3,
                        "rms_residual_Pa": 0, "max_residual_Pa": 0})")
                .find("not a strength"),
            std::string::npos);
  EXPECT_THROW(read_strength_fit("/nonexistent/fit.json"), std::runtime_error);
}

TEST(StrengthFit, TheBuiltInFitIsTheDefaultSweeps) {
  const StrengthFit& f = builtin_strength_fit();
  EXPECT_EQ(f.reference_bond_strength, 0.6e6);
  EXPECT_EQ(f.points, 30);  // 3 sizes x 10 ratios
  EXPECT_NEAR(f.min_ratio, 0.1, 1e-12);
  EXPECT_NEAR(f.max_ratio, 1.0, 1e-12);
  EXPECT_NE(f.settings.find("square packing"), std::string::npos);
  // it describes the lattice it was fitted to: one layer is the beam-theory chain,
  // 6 pi / 32 x 6 / 5 = 0.707 sigma_b (tests/physics/test_bending.cpp); the form
  // a exp(-D/h / b) + c cannot follow the measured rise and fall and misses that point by its
  // largest residual, 5 % (docs/models.md)
  EXPECT_NEAR(f.at(1.0) / f.reference_bond_strength, 0.707, 0.05);
  EXPECT_NEAR(f.at(1.0) - 0.707 * f.reference_bond_strength, f.max_residual,
              0.002 * f.reference_bond_strength);
}

}  // namespace
}  // namespace icedem
