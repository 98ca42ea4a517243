// Scenario files of the three-point bending kind, and ice.flexural_strength: the bond strength
// derived by the calibration fit (the paper's Eq. 6) and recorded in the resolved file.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <tuple>

#include "icedem/calibration/strength_fit.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"
#include "temp_dir.hpp"

namespace icedem {
namespace {

const std::string bending = R"(kind = "three_point_bending"
[ice]
width = 0.1
thickness = 0.1
particle_diameter = 0.05
[bond]
strength = "0.6 MPa"
)";

TEST(BendingScenario, DefaultsScaleWithTheThickness) {
  const Scenario s = parse_scenario(bending, "b.toml");
  EXPECT_EQ(s.kind, ScenarioKind::three_point_bending);
  EXPECT_DOUBLE_EQ(s.bending.span, 0.6);
  EXPECT_DOUBLE_EQ(s.ice.length, 0.7);  // span + thickness
  EXPECT_DOUBLE_EQ(s.bending.support_diameter, 0.1);
  EXPECT_DOUBLE_EQ(s.bending.platen_diameter, 0.1);
  EXPECT_EQ(s.bending.platen_speed, 0.0);  // automatic
  EXPECT_EQ(s.run.gravity, 0.0);
  EXPECT_EQ(s.run.duration, 0.0);           // no limit: stops after failure
  EXPECT_EQ(s.wall_contact.friction, 0.0);  // rollers
  EXPECT_FALSE(s.water.enabled);
  EXPECT_TRUE(s.structures.empty());
  const BendingSpec spec = bending_spec(s, 1);
  EXPECT_DOUBLE_EQ(spec.span, 0.6);
  EXPECT_EQ(spec.sim.threads, 1);
  EXPECT_EQ(spec.sim.bond.sigma_c, 0.6e6);
}

TEST(BendingScenario, ResolvedFileReadsBackToTheSameValues) {
  const Scenario s = parse_scenario(bending + "[bending]\nplaten_speed = \"2 mm/s\"\n", "b.toml");
  EXPECT_DOUBLE_EQ(s.bending.platen_speed, 2e-3);
  const std::string text = resolved_toml(s, "1.0");
  EXPECT_NE(text.find("kind = \"three_point_bending\""), std::string::npos);
  EXPECT_EQ(text.find("[water]"), std::string::npos);
  EXPECT_EQ(text.find("[analysis]"), std::string::npos);
  const Scenario back = parse_scenario(text, "resolved.toml");
  EXPECT_EQ(resolved_toml(back, "1.0"), text);
  EXPECT_EQ(back.kind, ScenarioKind::three_point_bending);
  EXPECT_EQ(back.bending.platen_speed, 2e-3);
}

TEST(BendingScenario, SectionsOfTheIceRunAreUnknownKeys) {
  try {
    (void)parse_scenario(bending + "[water]\ndensity = 1000.0\n", "b.toml");
    ADD_FAILURE() << "accepted [water]";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "water");  // the whole section
    EXPECT_EQ(e.line(), 8);
  }
  try {
    (void)parse_scenario(bending + "[bending]\nspan = 0.05\nstop_fraktion = 0.5\n", "b.toml");
    ADD_FAILURE() << "accepted a misspelt key";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "bending.stop_fraktion");
    EXPECT_NE(std::string(e.what()).find("did you mean 'bending.stop_fraction'"),
              std::string::npos);
  }
}

TEST(BendingScenario, RejectsASpanThatLeavesNoSupport) {
  std::string fixed = bending;
  fixed.insert(fixed.find("width"), "length = 0.7\n");
  try {
    (void)parse_scenario(fixed + "[bending]\nspan = 0.69\n", "b.toml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "bending.span");
    EXPECT_EQ(e.line(), 10);
    EXPECT_NE(std::string(e.what()).find("no particle over the supports"), std::string::npos);
  }
  EXPECT_THROW((void)parse_scenario(bending + "[bending]\nstop_fraction = 1.0\n", "b.toml"),
               InputError);
  // a set time step with the automatic sampling interval is fine
  EXPECT_NO_THROW((void)parse_scenario(bending + "[run]\ntime_step = 1e-6\n", "b.toml"));
  EXPECT_THROW((void)parse_scenario(bending + "[bending]\nplaten_speed = -1.0\n", "b.toml"),
               InputError);
}

// --- ice.flexural_strength ---------------------------------------------------------------------

const std::string sheet = R"([ice]
length = 0.6
width = 0.4
thickness = "32 mm"
particle_diameter = "32 mm"
flexural_strength = "60.6 kPa"
[structure]
kind = "cone"
waterline_diameter = 0.2
top_diameter = 0.08
velocity = 0.2
[run]
duration = 0.01
)";

TEST(FlexuralStrength, DerivesTheBondStrengthWithTheBuiltInFit) {
  const Scenario s = parse_scenario(sheet, "s.toml");
  const StrengthFit& fit = builtin_strength_fit();
  const double expected = fit.reference_bond_strength / fit.at(1.0) * 60.6e3;
  EXPECT_DOUBLE_EQ(s.bond.tensile_strength, expected);
  EXPECT_DOUBLE_EQ(s.bond.shear_strength, expected);
  ASSERT_TRUE(s.bond.derived.has_value());
  EXPECT_DOUBLE_EQ(s.bond.derived->diameter_ratio, 1.0);
  // the ISO 19906 loads use the same ice strength unless told otherwise
  ASSERT_TRUE(s.analysis.flexural_strength.has_value());
  EXPECT_EQ(*s.analysis.flexural_strength, 60.6e3);
  // the resolved file holds the derived strength and says where it came from
  const std::string text = resolved_toml(s, "1.0");
  EXPECT_NE(text.find("bond_strength_from = \"ice.flexural_strength = 60600 Pa at D / h = 1"),
            std::string::npos)
      << text;
  const Scenario back = parse_scenario(text, "resolved.toml");
  EXPECT_EQ(back.bond.tensile_strength, expected);
  EXPECT_FALSE(back.bond.derived.has_value());
}

TEST(FlexuralStrength, TakesTheBuiltInFitOfTheSheetsPackingAndScatter) {
  // the faithful sheet: random packing, size dispersion 0.2, Weibull bonds of modulus 5
  const auto derived = [](const std::string& extra_ice, const std::string& bond) {
    std::string text = sheet;
    text.insert(text.find("[structure]"), extra_ice);
    return parse_scenario(text + bond, "s.toml").bond.tensile_strength;
  };
  for (const auto& [packing, dispersion, dist, shape] :
       {std::tuple{"random", 0.2, "weibull", 5.0}, std::tuple{"random", 0.2, "constant", 0.0},
        std::tuple{"hexagonal", 0.0, "constant", 0.0}}) {
    const StrengthFit* fit = find_builtin_fit(packing, dispersion, dist, shape, 1.0);
    ASSERT_NE(fit, nullptr) << packing << " " << dist;
    EXPECT_EQ(fit->packing, packing);
    const std::string ice =
        fmt::format("packing = \"{}\"\nsize_dispersion = {}\n", packing, dispersion);
    const std::string bond =
        shape > 0.0 ? fmt::format("[bond]\nstrength_distribution = \"{}\"\nweibull_modulus = {}\n",
                                  dist, shape)
                    : "";
    EXPECT_DOUBLE_EQ(derived(ice, bond), fit->reference_bond_strength / fit->at(1.0) * 60.6e3)
        << packing << " " << dist;
  }
  // the built-in fits: the square one first, each for its own sheet (the in-situ cantilevers' fit
  // of the random Weibull sheet last: that sheet's default stays its three-point fit)
  ASSERT_EQ(builtin_strength_fits().size(), 6u);
  const StrengthFit* cantilever = find_builtin_fit_file("fit-random-weibull5-cantilever.json");
  ASSERT_NE(cantilever, nullptr);
  EXPECT_EQ(cantilever, &builtin_strength_fits().back());
  EXPECT_NE(find_builtin_fit("random", 0.2, "weibull", 5.0, 1.0), cantilever);
  EXPECT_EQ(find_builtin_fit_file("no-such-fit.json"), nullptr);
  EXPECT_EQ(&builtin_strength_fits().front(), &builtin_strength_fit());
  EXPECT_EQ(find_builtin_fit("square", 0.0, "constant", 0.0, 1.0), &builtin_strength_fit());
  EXPECT_EQ(find_builtin_fit("random", 0.0, "constant", 0.0, 1.0), nullptr);
  EXPECT_EQ(find_builtin_fit("random", 0.2, "weibull", 4.0, 1.0), nullptr);
}

TEST(FlexuralStrength, ABuiltInFitIsNamedByItsFile) {
  // ice.calibration = "built-in:FILE": the fit of data/calibration/FILE built into icedem, with
  // no file beside the scenario
  std::string text = sheet;
  text.insert(text.find("[structure]"),
              "packing = \"random\"\nsize_dispersion = 0.2\n"
              "calibration = \"built-in:fit-random-weibull5-cantilever.json\"\n");
  text += "[bond]\nstrength_distribution = \"weibull\"\nweibull_modulus = 5\n";
  const Scenario s = parse_scenario(text, "elsewhere/s.toml");
  const StrengthFit* fit = find_builtin_fit_file("fit-random-weibull5-cantilever.json");
  ASSERT_NE(fit, nullptr);
  EXPECT_DOUBLE_EQ(s.bond.tensile_strength, fit->reference_bond_strength / fit->at(1.0) * 60.6e3);
  ASSERT_TRUE(s.bond.derived.has_value());
  EXPECT_NE(s.bond.derived->fit.find("fit-random-weibull5-cantilever.json"), std::string::npos);
  std::string unknown = text;
  unknown.replace(unknown.find("fit-random-weibull5-cantilever.json"), 35, "nothing.json");
  try {
    (void)parse_scenario(unknown, "s.toml");
    ADD_FAILURE() << "an unknown built-in fit was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "ice.calibration");
    EXPECT_NE(std::string(e.what()).find("no fit named 'nothing.json' is built in"),
              std::string::npos);
  }
}

TEST(FlexuralStrength, TwoRandomLayersTakeTheFitOfTheirOwnDiameterRatio) {
  // the faithful sheet's settings at D/h = 1/2: the fit of the two-layer sweep, not the D = h one
  const StrengthFit* one = find_builtin_fit("random", 0.2, "weibull", 5.0, 1.0);
  const StrengthFit* two = find_builtin_fit("random", 0.2, "weibull", 5.0, 0.5);
  ASSERT_NE(one, nullptr);
  ASSERT_NE(two, nullptr);
  EXPECT_NE(one, two);
  EXPECT_EQ(two->min_ratio, 0.5);
  EXPECT_EQ(two->max_ratio, 0.5);
  EXPECT_NE(two->source.find("fit-random-weibull5-2layers.json"), std::string::npos) << two->source;
  // a ratio no fit was made at: the first one for these settings, whose range the error names
  EXPECT_EQ(find_builtin_fit("random", 0.2, "weibull", 5.0, 1.0 / 3.0), one);
  std::string text = sheet;
  text.replace(text.find("thickness = \"32 mm\""), 19, "thickness = \"64 mm\"");
  text.insert(text.find("[structure]"), "packing = \"random\"\nsize_dispersion = 0.2\n");
  text += "[bond]\nstrength_distribution = \"weibull\"\nweibull_modulus = 5\n";
  const Scenario s = parse_scenario(text, "s.toml");
  EXPECT_DOUBLE_EQ(s.bond.tensile_strength, two->reference_bond_strength / two->at(0.5) * 60.6e3);
  // three layers: refused, naming both fits' ranges
  text.replace(text.find("thickness = \"64 mm\""), 19, "thickness = \"96 mm\"");
  try {
    (void)parse_scenario(text, "s.toml");
    ADD_FAILURE() << "D/h = 1/3 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "ice.flexural_strength");
    const std::string what = e.what();
    EXPECT_NE(what.find("D / h = 0.3333 is outside"), std::string::npos) << what;
    EXPECT_NE(what.find("built in as well: 0.5 to 0.5"), std::string::npos) << what;
  }
}

TEST(FlexuralStrength, UsesTheFitOfASweepGivenAsIceCalibration) {
  const testing::TempDir dir;
  StrengthFit f;
  f.a = 1.67e6;
  f.b = 0.2;
  f.c = 0.23e6;
  f.reference_bond_strength = 0.6e6;
  f.min_ratio = 0.1;
  f.max_ratio = 1.0;
  f.points = 30;
  std::ofstream(dir.path() / "fit.json") << strength_fit_json(f);
  const std::string text =
      std::string(sheet).insert(sheet.find("[structure]"), "calibration = \"fit.json\"\n");
  std::ofstream((dir.path() / "s.toml").string()) << text;
  const Scenario s = load_scenario((dir.path() / "s.toml").string());
  // the paper's own fit: 0.6 MPa / 0.2413 MPa x 60.6 kPa = 0.1507 MPa
  EXPECT_NEAR(s.bond.tensile_strength, 0.1507e6, 0.0001e6);
}

TEST(FlexuralStrength, ErrorsNameTheKey) {
  const auto expect = [](const std::string& text, const std::string& key, const std::string& what) {
    try {
      (void)parse_scenario(text, "s.toml");
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_EQ(e.file(), "s.toml");
      EXPECT_GT(e.line(), 0) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect(sheet + "[bond]\nstrength = \"160 kPa\"\n", "bond.strength", "not both");
  // D / h = 0.032 / 0.5 is outside the bending tests' range
  std::string thick = sheet;
  thick.replace(thick.find("thickness = \"32 mm\""), 19, "thickness = \"0.5 m\"");
  expect(thick, "ice.flexural_strength", "outside the range");
  std::string missing = sheet;
  missing.insert(missing.find("[structure]"), "calibration = \"no-such-fit.json\"\n");
  expect(missing, "ice.calibration", "cannot open the fit file");
  std::string alone = sheet;
  alone.erase(alone.find("flexural_strength"),
              alone.find("[structure]") - alone.find("flexural_strength"));
  alone.insert(alone.find("[structure]"), "calibration = \"fit.json\"\n[bond]\nstrength = 1e5\n");
  expect(alone, "ice.calibration", "which is not given");
  // a fit of another packing, another size dispersion or another strength scatter
  const testing::TempDir dir;
  const std::string square_fit = (dir.path() / "square.json").string();
  std::ofstream(square_fit) << strength_fit_json(builtin_strength_fit());
  std::string hexagonal = sheet;
  hexagonal.insert(hexagonal.find("[structure]"),
                   "packing = \"hexagonal\"\ncalibration = \"" + square_fit + "\"\n");
  expect(hexagonal, "ice.flexural_strength", "this sheet has hexagonal packing");
  std::string scattered = sheet;
  scattered.insert(scattered.find("[structure]"), "calibration = \"" + square_fit + "\"\n");
  scattered += "[bond]\nstrength_distribution = \"weibull\"\nweibull_modulus = 5\n";
  expect(scattered, "ice.calibration", "was made with identical bond strengths");
  std::string dispersed = sheet;
  dispersed.insert(dispersed.find("[structure]"),
                   "size_dispersion = 0.2\ncalibration = \"" + square_fit + "\"\n");
  expect(dispersed, "ice.calibration", "ice.size_dispersion = 0");
  // no fit is built in for a random sheet of equal discs
  std::string equal = sheet;
  equal.insert(equal.find("[structure]"), "packing = \"random\"\n");
  expect(equal, "ice.flexural_strength", "no calibration fit is built in");
  std::string negative = sheet;
  negative.replace(negative.find("\"60.6 kPa\""), 10, "-5.0");
  expect(negative, "ice.flexural_strength", "must be positive");
  std::string shaft = sheet;
  shaft.insert(shaft.find("velocity = 0.2"), "shaft_height = -0.1\n");
  expect(shaft, "structure.shaft_height", "must not be negative");
  expect(
      "kind = \"three_point_bending\"\n[ice]\nwidth = 0.1\nthickness = 0.1\n"
      "particle_diameter = 0.05\n[bending]\norientation_deg = 30\n[bond]\nstrength = 6e5\n",
      "bending.orientation_deg", "set bending.cut = true");
}

}  // namespace
}  // namespace icedem
