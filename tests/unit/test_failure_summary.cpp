// How the bonds failed, read from a constructed breaks.csv: counts by mode, bending-dominated
// tension breaks and the median distance from the moving cone's axis.
#include <gtest/gtest.h>

#include <fstream>

#include "icedem/analysis/load_analysis.hpp"
#include "icedem/io/input_error.hpp"
#include "temp_dir.hpp"

namespace icedem {
namespace {

// a cone starting at x = -1 and moving at 0.5 m/s along +x
Scenario moving_cone() {
  return parse_scenario(R"(
[ice]
length = 1.0
width = 1.0
thickness = 0.032
particle_diameter = 0.032
[bond]
strength = 1e5
[structure]
kind = "cone"
waterline_diameter = 0.4
top_diameter = 0.1
position = [-1.0, 0.0, 0.0]
velocity = 0.5
[run]
duration = 1.0
)",
                        "test.toml");
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const char* kHeader =
    "time_s,step,bond,particle_i,particle_j,mode,x_m,y_m,z_m,sigma_Pa,tau_Pa,bending_sigma_Pa\n";

TEST(FailureSummary, CountsModesBendingAndDistanceFromTheMovingAxis) {
  testing::TempDir tmp;
  const std::string f = tmp.file("breaks.csv");
  // at t = 2 s the axis is at x = 0: the breaks lie 0.3, 0.4 and 0.5 m from it (3-4-5 triangle
  // for the second); the first is pure bending, the second mostly axial, the third in shear
  write(f, std::string(kHeader) +
               "2.0,10,1,1,2,tension,0.3,0.0,0.0,1e5,1e4,1e5\n"
               "2.0,10,2,2,3,tension,0.24,0.32,0.0,1e5,1e4,4e4\n"
               "2.0,10,3,3,4,shear,0.0,-0.5,0.0,5e4,1e5,3e4\n");
  const FailureSummary s = summarize_failure(f, moving_cone(), "");
  EXPECT_EQ(s.breaks, 3u);
  EXPECT_EQ(s.in_tension, 2u);
  EXPECT_EQ(s.in_shear, 1u);
  EXPECT_EQ(s.bending_dominated, 1);
  EXPECT_NEAR(s.median_distance_from_axis, 0.4, 1e-12);
}

TEST(FailureSummary, AnOlderRecordWithoutTheBendingColumnSaysSo) {
  testing::TempDir tmp;
  const std::string f = tmp.file("breaks.csv");
  write(f,
        "time_s,step,bond,particle_i,particle_j,mode,x_m,y_m,z_m,sigma_Pa,tau_Pa\n"
        "0.0,1,1,1,2,tension,-1.0,0.25,0.0,1e5,0\n");
  const FailureSummary s = summarize_failure(f, moving_cone(), "cone");
  EXPECT_EQ(s.breaks, 1u);
  EXPECT_EQ(s.bending_dominated, -1);
  EXPECT_NEAR(s.median_distance_from_axis, 0.25, 1e-12);
}

TEST(FailureSummary, AnEmptyRecordHasNoBreaks) {
  testing::TempDir tmp;
  const std::string f = tmp.file("breaks.csv");
  write(f, "");  // a run stopped before the record's header was flushed
  const FailureSummary s = summarize_failure(f, moving_cone(), "");
  EXPECT_EQ(s.breaks, 0u);
  EXPECT_TRUE(std::isnan(s.median_distance_from_axis));
}

TEST(FailureSummary, AMalformedRowIsNamedByFileAndLine) {
  testing::TempDir tmp;
  const std::string f = tmp.file("breaks.csv");
  write(f, std::string(kHeader) + "2.0,10,1,1,2,tension,0.3,0.0,0.0,1e5,1e4,1e5\n" +
               "2.0,10,1,1,2,tension,0.3,0.0,0.0,1e5,1e4,nan\n");
  const Scenario cone = moving_cone();
  try {
    (void)summarize_failure(f, cone, "");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("breaks.csv"), std::string::npos) << e.what();
  }
  write(f, "time,mode\n");
  EXPECT_THROW((void)summarize_failure(f, cone, ""), InputError);
}

}  // namespace
}  // namespace icedem
