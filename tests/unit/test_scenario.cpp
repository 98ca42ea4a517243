// Scenario files: values, units, defaults, overrides, the resolved file, and every kind of bad
// input, each with the file, line and key it names.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "icedem/io/input_error.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"
#include "icedem/scenario/schema.hpp"
#include "support.hpp"
#include "temp_dir.hpp"

namespace icedem {
namespace {

const std::string base = std::string("title = \"test\"\n") + testing::kSmallConeToml;

// base with the line holding `key = ...` of `section` replaced (or added) by `line`.
std::string with(const std::string& section, const std::string& line) {
  std::istringstream in(base);
  std::string out, l, current;
  bool done = false;
  const std::string key = line.substr(0, line.find(' '));
  while (std::getline(in, l)) {
    if (!l.empty() && l[0] == '[') {
      if (current == section && !done) {
        out += line + "\n";
        done = true;
      }
      current = l.substr(1, l.find(']') - 1);
    } else if (current == section && l.rfind(key + " ", 0) == 0) {
      if (!done) out += line + "\n";
      done = true;
      continue;
    }
    out += l + "\n";
  }
  if (!done) out += (current == section ? "" : "[" + section + "]\n") + line + "\n";
  return out;
}

struct Expected {
  std::string key;
  int line;
  std::string text;
};

void expect_error(const std::string& scenario, const Expected& e,
                  const std::vector<Override>& overrides = {}) {
  try {
    (void)parse_scenario(scenario, "case.toml", overrides);
    ADD_FAILURE() << "accepted:\n" << scenario;
  } catch (const InputError& err) {
    EXPECT_EQ(err.key(), e.key) << err.what();
    EXPECT_EQ(err.line(), e.line) << err.what();
    EXPECT_NE(std::string(err.what()).find(e.text), std::string::npos) << err.what();
    if (overrides.empty()) {
      EXPECT_EQ(err.file(), "case.toml");
    } else {
      EXPECT_EQ(err.file().rfind("--set ", 0), 0u) << err.what();
    }
  }
}

int line_of(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string l;
  for (int n = 1; std::getline(in, l); ++n) {
    if (l.find(needle) != std::string::npos) return n;
  }
  return 0;
}

TEST(Scenario, ReadsValuesUnitsAndDefaults) {
  const Scenario s = parse_scenario(base, "case.toml");
  EXPECT_EQ(s.title, "test");
  EXPECT_DOUBLE_EQ(s.ice.thickness, 0.032);  // "32 mm"
  EXPECT_DOUBLE_EQ(s.bond.tensile_strength, 160e3);
  EXPECT_DOUBLE_EQ(s.bond.shear_strength, 160e3);
  EXPECT_EQ(s.ice.packing, Packing::square);
  EXPECT_DOUBLE_EQ(s.ice.density, 920.0);
  EXPECT_DOUBLE_EQ(s.contact.normal_stiffness, 2.5e6);  // the paper's Table 2 values
  EXPECT_DOUBLE_EQ(s.contact.friction, 0.2);
  EXPECT_DOUBLE_EQ(s.wall_contact.friction, 0.15);
  EXPECT_DOUBLE_EQ(s.wall_contact.restitution, 0.3);
  EXPECT_DOUBLE_EQ(s.bond.normal_stiffness, s.contact.normal_stiffness);
  EXPECT_DOUBLE_EQ(s.water.density, 1000.0);
  EXPECT_EQ(s.run.time_step, 0.0);  // automatic
  ASSERT_EQ(s.structures.size(), 1u);
  const StructureScenario& c = s.structures[0];
  EXPECT_EQ(c.name, "cone");
  EXPECT_DOUBLE_EQ(c.cone_angle_deg, 60.0);
  EXPECT_DOUBLE_EQ(c.velocity, 0.2);
  EXPECT_DOUBLE_EQ(c.direction.x, 1.0);
  // starts clear of the ice edge at x = 0, at the water level
  EXPECT_LT(c.position.x + 0.1 + 0.032 / std::tan(std::numbers::pi / 3.0), 0.0);
  EXPECT_DOUBLE_EQ(c.position.z, 0.0);
}

TEST(Scenario, AcceptsUnitsOfEachKind) {
  Scenario s = parse_scenario(with("structure", "velocity = \"20 cm/s\""), "c");
  EXPECT_DOUBLE_EQ(s.structures[0].velocity, 0.2);
  s = parse_scenario(with("run", "duration = \"20 ms\""), "c");
  EXPECT_DOUBLE_EQ(s.run.duration, 0.02);
  s = parse_scenario(with("contact", "normal_stiffness = \"2.5 MN/m\""), "c");
  EXPECT_DOUBLE_EQ(s.contact.normal_stiffness, 2.5e6);
  s = parse_scenario(with("ice", "density = \"0.92 g/cm^3\""), "c");
  EXPECT_DOUBLE_EQ(s.ice.density, 920.0);
  s = parse_scenario(with("run", "time_step = 1e-5"), "c");
  EXPECT_DOUBLE_EQ(s.run.time_step, 1e-5);
}

TEST(Scenario, RejectsMalformedToml) {
  const std::string text = with("ice", "length = = 1.0");
  expect_error(text, {"", line_of(text, "length = = 1.0"), "malformed TOML"});
}

TEST(Scenario, RejectsUnknownKeysWithSuggestion) {
  std::string text = with("ice", "thicknes = 0.03");
  expect_error(text, {"ice.thicknes", line_of(text, "thicknes ="), "did you mean 'ice.thickness'"});
  text = base + "[icee]\nlength = 1.0\n";
  expect_error(text, {"icee", line_of(text, "[icee]"), "unknown key"});
  text = with("structure", "diameter = 0.3");  // a cylinder's key on a cone
  expect_error(text, {"structure.diameter", line_of(text, "diameter = 0.3"), "unknown key"});
}

TEST(Scenario, UnknownKeyIsReportedBeforeTheMissingValueItMisspells) {
  std::string text = base;
  text.replace(text.find("thickness = "), 10, "thicknes ");
  expect_error(text, {"ice.thicknes", line_of(text, "thicknes "), "did you mean 'ice.thickness'"});
}

TEST(Scenario, RejectsWrongTypesAndUnits) {
  std::string text = with("ice", "length = \"long\"");
  expect_error(text, {"ice.length", line_of(text, "\"long\""), "a length"});
  text = with("ice", "thickness = \"32 kg\"");
  expect_error(text, {"ice.thickness", line_of(text, "32 kg"), "unit 'kg' is not a length unit"});
  text = with("water", "enabled = 1");
  expect_error(text, {"water.enabled", line_of(text, "enabled = 1"), "true or false"});
  text = with("run", "seed = 1.5");
  expect_error(text, {"run.seed", line_of(text, "seed = 1.5"), "an integer"});
  text = with("ice", "packing = \"triangular\"");
  expect_error(text, {"ice.packing", line_of(text, "triangular"), "square, hexagonal"});
  text = with("water", "current = [0.1, 0.0]");
  expect_error(text, {"water.current", line_of(text, "current ="), "three numbers"});
}

TEST(Scenario, RejectsMissingRequiredValues) {
  std::string text = base;
  text.erase(text.find("thickness = "), std::string("thickness = \"32 mm\"\n").size());
  expect_error(text, {"ice.thickness", 0, "missing required value"});
  text = base;
  text.erase(text.find("strength = "), std::string("strength = \"160 kPa\"\n").size());
  expect_error(text, {"bond.strength", 0, "missing required value"});
  text = base;
  text.erase(text.find("top_diameter"), std::string("top_diameter = 0.08\n").size());
  expect_error(text, {"structure.top_diameter", 0, "missing required value"});
}

TEST(Scenario, RejectsNonPositiveSizes) {
  std::string text = with("ice", "width = -0.4");
  expect_error(text, {"ice.width", line_of(text, "-0.4"), "must be positive"});
  text = with("ice", "particle_diameter = 0.0");
  expect_error(text,
               {"ice.particle_diameter", line_of(text, "diameter = 0.0"), "must be positive"});
  text = with("run", "duration = \"-1 s\"");
  expect_error(text, {"run.duration", line_of(text, "-1 s"), "must be positive"});
  text = with("structure", "lateral_scatter = \"-2 mm\"");
  expect_error(text, {"structure.lateral_scatter", line_of(text, "-2 mm"), "must not be negative"});
}

TEST(Scenario, RejectsNonFiniteNumbers) {
  std::string text = with("ice", "length = inf");
  expect_error(text, {"ice.length", line_of(text, "inf"), "not finite"});
  text = with("contact", "normal_stiffness = nan");
  expect_error(text, {"contact.normal_stiffness", line_of(text, "nan"), "not finite"});
}

TEST(Scenario, RejectsFrictionOutsideZeroToTen) {
  std::string text = with("contact", "friction = 10.5");
  expect_error(text, {"contact.friction", line_of(text, "10.5"), "outside [0, 10]"});
  text = with("wall_contact", "friction = -0.1");
  expect_error(text, {"wall_contact.friction", line_of(text, "-0.1"), "outside [0, 10]"});
  EXPECT_NO_THROW((void)parse_scenario(with("contact", "friction = 0.0"), "c"));
  EXPECT_NO_THROW((void)parse_scenario(with("contact", "friction = 10.0"), "c"));
}

TEST(Scenario, RejectsRestitutionOutsideZeroToOne) {
  std::string text = with("contact", "restitution = 0.0");
  expect_error(text, {"contact.restitution", line_of(text, "restitution = 0.0"), "outside (0, 1]"});
  text = with("wall_contact", "restitution = 1.2");
  expect_error(text, {"wall_contact.restitution", line_of(text, "1.2"), "outside (0, 1]"});
  EXPECT_NO_THROW((void)parse_scenario(with("contact", "restitution = 1.0"), "c"));
}

TEST(Scenario, RejectsAConeThatDoesNotReachTheWater) {
  // the cone's waterline diameter sits at position z; lifted 0.5 m, the whole cone is in the air
  std::string text = with("structure", "position = [-0.2, 0.0, 0.5]");
  expect_error(text, {"structure.position", line_of(text, "position ="),
                      "does not reach the water surface"});
  // too short to reach down from its top to the water
  text = with("structure", "height = 0.01");
  expect_error(text, {"structure.height", line_of(text, "height = 0.01"),
                      "does not reach the water surface"});
  text = with("structure", "top_diameter = 0.3");
  expect_error(text,
               {"structure.top_diameter", line_of(text, "0.3"), "smaller than the waterline"});
}

TEST(Scenario, OverridesReachEveryKey) {
  Scenario s = parse_scenario(
      base, "c",
      {parse_override("ice.thickness=0.04"), parse_override("ice.particle_diameter=0.04"),
       parse_override("ice.packing=hexagonal"),  // a bare word
       parse_override("structure.velocity=0.3"), parse_override("bond.strength=\"60.6 kPa\""),
       parse_override("run.time_step=2e-5")});
  EXPECT_DOUBLE_EQ(s.ice.thickness, 0.04);
  EXPECT_EQ(s.ice.packing, Packing::hexagonal);
  EXPECT_DOUBLE_EQ(s.structures[0].velocity, 0.3);
  EXPECT_DOUBLE_EQ(s.bond.tensile_strength, 60.6e3);
  EXPECT_DOUBLE_EQ(s.run.time_step, 2e-5);

  // named structures: structure.NAME.KEY, and structure.KEY when there is only one
  std::string named = base;
  named.replace(named.find("[structure]"), 11, "[structure.left]");
  named += "[structure.right]\nkind = \"cylinder\"\ndiameter = 0.1\nposition = [-0.1, 0.1, 0.0]\n";
  s = parse_scenario(named, "c", {parse_override("structure.right.diameter=0.2")});
  ASSERT_EQ(s.structures.size(), 2u);
  EXPECT_EQ(s.structures[0].name, "left");
  EXPECT_EQ(s.structures[1].name, "right");
  EXPECT_DOUBLE_EQ(s.structures[1].diameter, 0.2);
  std::string one = base;
  one.replace(one.find("[structure]"), 11, "[structure.cone_a]");
  s = parse_scenario(one, "c", {parse_override("structure.velocity=0.5")});
  EXPECT_DOUBLE_EQ(s.structures[0].velocity, 0.5);
}

TEST(Scenario, BadOverridesNameTheOverride) {
  expect_error(base, {"ice.thicknes", 0, "did you mean 'ice.thickness'"},
               {parse_override("ice.thicknes=0.04")});
  expect_error(base, {"contact.friction", 0, "outside [0, 10]"},
               {parse_override("contact.friction=12")});
  EXPECT_THROW((void)parse_override("ice.thickness"), InputError);
  EXPECT_THROW((void)parse_override("=3"), InputError);
}

TEST(Scenario, ResolvedFileReadsBackToTheSameValues) {
  const Scenario s = parse_scenario(
      with("structure", "velocity = \"0.1 m/s\"") + "[water]\ncurrent = [0.01, 0.0, 0.0]\n", "c");
  const std::string text = resolved_toml(s, "9.9.9");
  EXPECT_NE(text.find("icedem_version = \"9.9.9\""), std::string::npos);
  EXPECT_NE(text.find("seed = 1"), std::string::npos);
  const Scenario back = parse_scenario(text, "resolved.toml");
  EXPECT_EQ(resolved_toml(back, "9.9.9"), text);
  EXPECT_EQ(back.ice.thickness, s.ice.thickness);  // exact: shortest round-trip text
  EXPECT_EQ(back.structures[0].position.x, s.structures[0].position.x);
  EXPECT_EQ(back.water.current.x, 0.01);
}

TEST(Scenario, ResolvedDirectionsAreAFixedPoint) {
  // a normalised direction is written and read back without being normalised again: a resumed
  // or re-run scenario builds the same structure to the last bit
  const std::string text = with("structure", "direction = [1.0, 1.0, 0.0]");
  const Scenario a = parse_scenario(text, "c");
  EXPECT_NEAR(norm(a.structures[0].direction), 1.0, 1e-15);
  const Scenario b = parse_scenario(resolved_toml(a, "0"), "r");
  EXPECT_EQ(b.structures[0].direction.x, a.structures[0].direction.x);
  EXPECT_EQ(b.structures[0].direction.y, a.structures[0].direction.y);
  EXPECT_EQ(resolved_toml(b, "0"), resolved_toml(a, "0"));
}

TEST(Scenario, StructureNamesAreSafeForTablesAndColumns) {
  for (const char* bad : {"a.b", "a b", "a#b", "a]b", "k\u00e4gel", "a,b", ""}) {
    const std::string text = with("structure", std::string("name = \"") + bad + "\"");
    EXPECT_THROW((void)parse_scenario(text, "c"), InputError) << bad;
  }
  EXPECT_NO_THROW((void)parse_scenario(with("structure", "name = \"cone_1-a\""), "c"));
}

TEST(Scenario, DocumentHoldsTheSchemasKeyTables) {
  std::ifstream in(std::string(ICEDEM_SOURCE_DIR) + "/docs/scenario-format.md");
  ASSERT_TRUE(in) << "docs/scenario-format.md is missing";
  // the generated parts: from each <!-- schema:begin NAME --> line to its end marker
  std::string line, generated;
  bool inside = false;
  int blocks = 0;
  while (std::getline(in, line)) {
    if (line.rfind("<!-- schema:begin ", 0) == 0) {
      if (blocks++ > 0) generated += "\n";
      inside = true;
    }
    if (inside) generated += line + "\n";
    if (line.rfind("<!-- schema:end ", 0) == 0) inside = false;
  }
  EXPECT_FALSE(inside) << "a schema:begin marker without its end";
  EXPECT_EQ(generated, scenario_detail::markdown_tables())
      << "regenerate the key tables of docs/scenario-format.md with `icedem schema --markdown`";
  for (const std::string& key : scenario_keys()) {
    // each key appears in the table of its section as `section.key`
    EXPECT_NE(generated.find("| `" + key + "` |"), std::string::npos)
        << key << " is not documented";
  }
  // the keys the issue asks for by name exist
  for (const char* k :
       {"ice.length", "ice.width", "ice.thickness", "ice.particle_diameter", "ice.density",
        "ice.packing", "bond.strength", "contact.normal_stiffness", "contact.shear_stiffness",
        "contact.friction", "contact.restitution", "structure.waterline_diameter",
        "structure.cone_angle_deg", "structure.top_diameter", "structure.velocity", "water.density",
        "water.level", "run.duration", "run.time_step"}) {
    EXPECT_NE(std::find(scenario_keys().begin(), scenario_keys().end(), k), scenario_keys().end())
        << k;
  }
}

TEST(ScenarioModel, BuildsTheFloatingSheetAndTheCone) {
  const Scenario s = parse_scenario(base, "c");
  const Model m = build_model(s, 1);
  const Simulation& sim = *m.sim;
  // 0.6 m / 32 mm = 18.75 -> 18 columns, 0.4 m -> 12 rows
  EXPECT_EQ(m.sheet.columns, 18);
  EXPECT_EQ(m.sheet.rows, 12);
  EXPECT_EQ(sim.particles.size(), 18u * 12u);
  EXPECT_EQ(sim.bonds.size(), 17u * 12u + 18u * 11u);
  EXPECT_GT(sim.dt(), 0.0);
  ASSERT_EQ(sim.structures.size(), 1u);
  EXPECT_DOUBLE_EQ(sim.structures[0].velocity.x, 0.2);
  // floating at the hydrostatic draft: bottom of every sphere at -draft
  const double draft = floating_draft(0.016, 920.0, 1000.0);
  for (std::size_t p = 0; p < sim.particles.size(); ++p) {
    EXPECT_NEAR(sim.particles.x[p].z - 0.016, -draft, 1e-9);
  }
  EXPECT_DOUBLE_EQ(m.drive[0].x, 1.0);
}

TEST(ScenarioModel, LateralScatterShiftsTheStructureAcrossItsDriveByTheSeedsDraw) {
  const Scenario none = parse_scenario(base, "c");
  EXPECT_EQ(none.structures[0].start_shift, Vec3{});
  EXPECT_EQ(structure_shift_note(none, "# "), "");
  // keys written only where they differ from their default: a number at its default is left out
  EXPECT_EQ(resolved_toml(none, "0").find("lateral_scatter"), std::string::npos);
  EXPECT_EQ(resolved_toml(none, "0").find("shaft_height"), std::string::npos);
  const Vec3 start = none.structures[0].position;
  // a random sheet: its particles depend on the seed, and must not depend on the shift's draw
  const auto random = [](int seed, bool scatter) {
    std::vector<Override> ov{parse_override("ice.packing=random"),
                             parse_override("run.seed=" + std::to_string(seed))};
    if (scatter) ov.push_back(parse_override("structure.lateral_scatter=0.01"));
    return parse_scenario(base, "c", ov);
  };
  std::vector<double> drawn;
  for (int seed = 1; seed <= 40; ++seed) {
    const Scenario s = random(seed, true);
    const Vec3 shift = s.structures[0].start_shift;
    // the cone moves along +x: the shift is along y, within +- 0.01 m, and in the position
    EXPECT_EQ(shift.x, 0.0);
    EXPECT_EQ(shift.z, 0.0);
    EXPECT_LE(std::abs(shift.y), 0.01);
    EXPECT_EQ(s.structures[0].position, start + shift);
    EXPECT_EQ(random(seed, true).structures[0].start_shift, shift);  // the same seed, the same draw
    drawn.push_back(shift.y);
    if (seed > 3) continue;
    const Model m = build_model(s, 1);
    EXPECT_EQ(m.sim->structures[0].position, start + shift);
    // the sheet is drawn from its own stream: the same particles as without the shift
    const Model plain = build_model(random(seed, false), 1);
    ASSERT_EQ(m.sim->particles.size(), plain.sim->particles.size());
    for (std::size_t p = 0; p < m.sim->particles.size(); ++p) {
      ASSERT_EQ(m.sim->particles.x[p], plain.sim->particles.x[p]);
    }
    EXPECT_NE(structure_shift_note(s, "# ").find("structure.lateral_scatter = 0.01 m, seed " +
                                                 std::to_string(seed)),
              std::string::npos);
  }
  // 40 draws of u uniform in [-1, 1]: both signs, spread over most of the range
  const auto [lo, hi] = std::minmax_element(drawn.begin(), drawn.end());
  EXPECT_LT(*lo, -0.006);
  EXPECT_GT(*hi, 0.006);
  // the resolved file holds the shifted position and no scatter: read back, it is the same
  // structure, not shifted again; the draw is recorded in [provenance]
  const Scenario s = random(3, true);
  const std::string text = resolved_toml(s, "0");
  EXPECT_EQ(text.find("\nlateral_scatter"), std::string::npos) << text;
  EXPECT_NE(text.find("lateral_scatter = 0.01 m and the seed"), std::string::npos) << text;
  EXPECT_NE(text.find("start_shift = \"cone: (0, "), std::string::npos) << text;
  const Scenario back = parse_scenario(text, "resolved.toml");
  EXPECT_EQ(back.structures[0].position, s.structures[0].position);
  EXPECT_EQ(resolved_toml(back, "0").find("start_shift"), std::string::npos);
  // a structure pushed against by the ice, standing still: across the ice's motion (+x), y again
  const Scenario pushed =
      parse_scenario(with("structure", "velocity = 0.0") + "[boundary]\npush_velocity = 0.1\n", "c",
                     {parse_override("structure.lateral_scatter=0.01")});
  EXPECT_EQ(pushed.structures[0].start_shift.x, 0.0);
  EXPECT_NE(pushed.structures[0].start_shift.y, 0.0);
}

TEST(ScenarioModel, PushedEdgeMovesTheIce) {
  std::string text = with("structure", "velocity = 0.0");
  text += "[boundary]\npush_velocity = 0.1\n";
  const Scenario s = parse_scenario(text, "c");
  const Model m = build_model(s, 1);
  EXPECT_EQ(m.pushed, 12u);  // the far column
  std::size_t moving = 0;
  for (std::size_t p = 0; p < m.sim->particles.size(); ++p) {
    if (m.sim->particles.v[p].x == -0.1) ++moving;
  }
  EXPECT_EQ(moving, 12u);
  EXPECT_DOUBLE_EQ(m.drive[0].x, 1.0);  // the structure moves +x relative to the ice
}

TEST(ScenarioModel, SameScenarioSameModel) {
  const Scenario s = parse_scenario(with("ice", "position_jitter = 0.05"), "c");
  const Model a = build_model(s, 1), b = build_model(s, 2);
  EXPECT_EQ(a.sim->state_hash(), b.sim->state_hash());
  const Scenario s2 = parse_scenario(
      base, "c", {parse_override("run.seed=2"), parse_override("ice.position_jitter=0.05")});
  EXPECT_NE(build_model(s2, 1).sim->state_hash(), a.sim->state_hash());
}

TEST(ScenarioModel, ARodIsALineLoadAcrossTheSheet) {
  std::string text = base;
  text.erase(text.find("[structure]"), text.find("[run]") - text.find("[structure]"));
  text += R"(
[structure]
kind = "rod"
diameter = "32 mm"
axis = [0.0, 2.0, 0.0]
position = [0.016, 0.0, -0.06]
direction = [0.0, 0.0, 1.0]
velocity = "5 mm/s"
)";
  const Scenario s = parse_scenario(text, "rod.toml");
  ASSERT_EQ(s.structures.size(), 1u);
  EXPECT_EQ(s.structures[0].kind, StructureKind::rod);
  EXPECT_EQ(s.structures[0].name, "rod");
  EXPECT_DOUBLE_EQ(s.structures[0].axis.y, 1.0);  // normalised
  const Model m = build_model(s, 1);
  const auto* rod = std::get_if<Rod>(&m.sim->structures[0].shape);
  ASSERT_NE(rod, nullptr);
  EXPECT_DOUBLE_EQ(rod->radius, 0.016);
  EXPECT_DOUBLE_EQ(m.drive[0].z, 1.0);  // its ice load is the force against its rise
  // the resolved file reads back to the same rod
  const Scenario back = parse_scenario(resolved_toml(s, "0"), "rod.toml");
  EXPECT_EQ(back.structures[0].kind, StructureKind::rod);
  EXPECT_EQ(back.structures[0].axis, s.structures[0].axis);
  // a rod has no default position
  std::string nowhere = text;
  nowhere.erase(nowhere.find("position = [0.016"),
                std::string("position = [0.016, 0.0, -0.06]\n").size());
  try {
    (void)parse_scenario(nowhere, "rod.toml");
    ADD_FAILURE() << "a rod without a position was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "structure.position");
  }
}

TEST(ScenarioModel, ACantileverBeamStandsOutOfTheSheetWithItsFlanksCutAway) {
  // a 0.6 m x 0.4 m sheet; a beam 0.3 m long and 0.1 m wide standing out of its x_min edge
  std::string text = with("ice", "cantilever_length = 0.3");
  EXPECT_THROW((void)parse_scenario(text, "c"), InputError);  // a length needs a width
  text.insert(text.find("cantilever_length"), "cantilever_width = 0.1\n");
  const Scenario cut = parse_scenario(text, "c");
  const Model whole = build_model(parse_scenario(base, "c"), 1);
  const Model m = build_model(cut, 1);
  const ParticleStore &all = whole.sim->particles, &ps = m.sim->particles;
  // the kept particles are the whole sheet's outside the flanks, in order, renumbered
  const auto flank = [](const Vec3& x) { return x.x < 0.3 && std::fabs(x.y) > 0.05; };
  std::vector<std::uint32_t> index(all.size(), UINT32_MAX);
  std::uint32_t kept = 0, beam = 0;
  for (std::uint32_t p = 0; p < all.size(); ++p) {
    if (flank(all.x[p])) continue;
    ASSERT_LT(kept, ps.size());
    EXPECT_EQ(ps.x[kept].x, all.x[p].x);
    EXPECT_EQ(ps.x[kept].y, all.x[p].y);
    // floated as a whole: the smaller sheet's hydrostatic shift differs by round-off
    EXPECT_NEAR(ps.x[kept].z, all.x[p].z, 1e-12);
    EXPECT_EQ(ps.m[kept], all.m[p]);
    EXPECT_EQ(ps.id[kept], kept);
    beam += all.x[p].x < 0.3 ? 1 : 0;
    index[p] = kept++;
  }
  EXPECT_EQ(kept, ps.size());
  EXPECT_GT(beam, 0u);
  EXPECT_LT(ps.size(), all.size());
  EXPECT_EQ(m.sheet.count, ps.size());
  EXPECT_EQ(m.sheet.per_layer, ps.size());  // one layer
  // the bonds are the whole sheet's between kept particles, none more
  std::size_t bonds = 0;
  for (std::size_t b = 0; b < whole.sim->bonds.size(); ++b) {
    const std::uint32_t i = index[whole.sim->bonds.i[b]], j = index[whole.sim->bonds.j[b]];
    if (i == UINT32_MAX || j == UINT32_MAX) continue;
    ASSERT_LT(bonds, m.sim->bonds.size());
    EXPECT_EQ(m.sim->bonds.i[bonds], i);
    EXPECT_EQ(m.sim->bonds.j[bonds], j);
    ++bonds;
  }
  EXPECT_EQ(bonds, m.sim->bonds.size());
  // bad beams: longer than the sheet leaves, no narrower than it
  std::string longer = text;
  longer.replace(longer.find("cantilever_length = 0.3"), 23, "cantilever_length = 0.59");
  try {
    (void)parse_scenario(longer, "c");
    ADD_FAILURE() << "a beam as long as the sheet was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "ice.cantilever_length");
    EXPECT_NE(std::string(e.what()).find("leaves no root"), std::string::npos);
  }
  std::string wide = text;
  wide.replace(wide.find("cantilever_width = 0.1"), 22, "cantilever_width = 0.39");
  try {
    (void)parse_scenario(wide, "c");
    ADD_FAILURE() << "a beam as wide as the sheet was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "ice.cantilever_width");
    EXPECT_NE(std::string(e.what()).find("is not narrower than the sheet"), std::string::npos);
  }
}

TEST(ScenarioModel, BuildsEveryKindOfStructure) {
  // a mesh file next to the scenario, named relative to it
  const testing::TempDir tmp;
  const std::filesystem::path& dir = tmp.path();
  std::filesystem::create_directories(dir / "meshes");
  std::ofstream(dir / "meshes" / "wall.stl") << "solid wall\n"
                                                "facet normal 1 0 0\n outer loop\n"
                                                "  vertex 0 -1000 -1000\n  vertex 0 1000 -1000\n"
                                                "  vertex 0 0 1000\n endloop\nendfacet\n"
                                                "endsolid wall\n";
  std::string text = base;
  text.erase(text.find("[structure]"), text.find("[run]") - text.find("[structure]"));
  text += R"(
[structure.pile]
kind = "cylinder"
diameter = 0.1
velocity = 0.1
[structure.wall]
kind = "plane"
normal = [1.0, 0.0, 0.0]
position = [-0.5, 0.0, 0.0]
[structure.panel]
kind = "mesh"
file = "meshes/wall.stl"
scale = 1e-3
position = [-0.4, 0.0, 0.0]
)";
  std::ofstream(dir / "kinds.toml") << text;
  const Scenario s = load_scenario((dir / "kinds.toml").string());
  ASSERT_EQ(s.structures.size(), 3u);
  EXPECT_EQ(s.structures[2].kind, StructureKind::mesh);
  EXPECT_DOUBLE_EQ(s.structures[2].scale, 1e-3);
  // the resolved file keeps the order of the file, not the alphabetical one
  const Scenario back = parse_scenario(resolved_toml(s, "0"), (dir / "kinds.toml").string());
  ASSERT_EQ(back.structures.size(), 3u);
  EXPECT_EQ(back.structures[0].name, "pile");
  EXPECT_EQ(back.structures[2].name, "panel");
  const Model m = build_model(s, 1);
  ASSERT_EQ(m.sim->structures.size(), 3u);
  EXPECT_EQ(m.sim->structures[0].name, "pile");
  EXPECT_DOUBLE_EQ(m.sim->structures[0].position.x, -0.5 * (0.1 + 0.032));
  EXPECT_TRUE(std::holds_alternative<Revolved>(m.sim->structures[0].shape));
  EXPECT_TRUE(std::holds_alternative<Plane>(m.sim->structures[1].shape));
  EXPECT_TRUE(std::holds_alternative<TriangleMesh>(m.sim->structures[2].shape));
  // a missing mesh file is named with its key
  std::string missing = text;
  missing.replace(missing.find("meshes/wall.stl"), 15, "meshes/none.stl");
  std::ofstream(dir / "missing.toml") << missing;
  try {
    (void)load_scenario((dir / "missing.toml").string());
    ADD_FAILURE() << "a missing mesh file was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "structure.panel.file");
    EXPECT_GT(e.line(), 0);
  }
}

}  // namespace
}  // namespace icedem
