// The ensemble's statistics (run/ensemble.hpp) from run folders written here: the completed runs
// only, a run with no peak has no mean peak and one with fewer than two no interval, Student's t
// interval of the mean.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "icedem/run/ensemble.hpp"
#include "temp_dir.hpp"

namespace icedem {
namespace {

void write(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A completed run's folder with these statistics and peaks at 1, 2, ... s.
void completed_run(const std::filesystem::path& dir, double max, double mean_peak,
                   const std::vector<double>& peaks, double breaking) {
  nlohmann::json a = {
      {"max_force_N", max},           {"mean_peak_force_N", mean_peak},
      {"peak_count", peaks.size()},   {"median_peak_interval_s", peaks.size() >= 2 ? 1.0 : 0.0},
      {"dominant_frequency_Hz", 1.5}, {"breaking_length", {{"median_m", breaking}}}};
  write(dir / "analysis.json", a.dump());
  write(dir / "summary.json", R"({"status": "completed", "broken_bonds": 40})");
  std::string csv = "time_s,force_N,interval_s\n";
  for (std::size_t k = 0; k < peaks.size(); ++k) {
    csv += k == 0 ? "1.0," + std::to_string(peaks[k]) + ",\n"
                  : std::to_string(k + 1.0) + "," + std::to_string(peaks[k]) + ",1.0\n";
  }
  write(dir / "peaks.csv", csv);
  write(dir / "breaking.csv",
        "time_s,piece_particles,crack_bonds,crack_bonds_in_front,breaking_length_m\n"
        "1.0,3,2,2," +
            std::to_string(breaking) + "\n2.0,2,1,0,\n");
}

TEST(EnsembleStatistics, ARunWithoutPeaksHasNoMeanPeak) {
  testing::TempDir tmp;
  Ensemble e;
  e.out = tmp.path();
  e.scenario_file = "s.toml";
  for (int seed : {1, 2, 3}) {
    EnsembleRun r;
    r.seed = seed;
    r.name = "run-00" + std::to_string(seed);
    e.runs.push_back(r);
  }
  completed_run(tmp.path() / "run-001", 100.0, 50.0, {40, 60}, 0.2);
  completed_run(tmp.path() / "run-002", 20.0, 0.0, {}, 0.3);  // the analysis writes 0
  completed_run(tmp.path() / "run-003", 110.0, 70.0, {70}, 0.4);
  write_ensemble_statistics(e);
  std::ifstream in(tmp.path() / "ensemble.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& mp = j["statistics"]["mean_peak_force_N"];
  EXPECT_EQ(mp["n"], 2);
  EXPECT_DOUBLE_EQ(mp["mean"].get<double>(), 60.0);  // not (50 + 0 + 70) / 3
  EXPECT_EQ(j["statistics"]["peak_count"]["n"], 3);  // the count itself is 0, not missing
  EXPECT_EQ(j["statistics"]["max_force_N"]["n"], 3);
  EXPECT_EQ(j["statistics"]["median_peak_interval_s"]["n"], 1);
}

TEST(EnsembleStatistics, OverTheCompletedRunsWithStudentsInterval) {
  testing::TempDir tmp;
  Ensemble e;
  e.out = tmp.path();
  e.scenario_file = "s.toml";
  for (int seed : {1, 2, 3, 4}) {
    EnsembleRun r;
    r.seed = seed;
    r.name = "run-00" + std::to_string(seed);
    e.runs.push_back(r);
  }
  completed_run(tmp.path() / "run-001", 100.0, 50.0, {40, 50, 60}, 0.2);
  completed_run(tmp.path() / "run-002", 120.0, 70.0, {70}, 0.4);
  write(tmp.path() / "run-003" / "summary.json",
        R"({"status": "failed", "message": "non-finite"})");
  completed_run(tmp.path() / "run-004", 110.0, 60.0, {55, 65}, 0.3);
  write_ensemble_statistics(e);

  std::ifstream in(tmp.path() / "ensemble.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "completed");  // a failed run is finished
  EXPECT_EQ(j["completed_runs"], 3);
  EXPECT_EQ(j["run_states"][2]["state"], "failed");
  EXPECT_EQ(j["run_states"][2]["message"], "non-finite");
  const nlohmann::json& m = j["statistics"]["max_force_N"];
  EXPECT_EQ(m["n"], 3);
  EXPECT_DOUBLE_EQ(m["mean"].get<double>(), 110.0);
  EXPECT_DOUBLE_EQ(m["std"].get<double>(), 10.0);
  // t_{0.975, 2} = 4.302653 x 10 / sqrt(3)
  EXPECT_NEAR(m["ci95_half_width"].get<double>(), 4.30265272975 * 10.0 / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(m["ci95_low"].get<double>(), 110.0 - 24.8414, 1e-3);
  // run-002 has one peak: no interval
  const nlohmann::json& iv = j["statistics"]["median_peak_interval_s"];
  EXPECT_EQ(iv["n"], 2);
  EXPECT_EQ(iv["std"].get<double>(), 0.0);
  EXPECT_NEAR(j["statistics"]["median_breaking_length_m"]["mean"].get<double>(), 0.3, 1e-12);
  // pooled: the six peaks and three intervals of the completed runs, their three lengths
  EXPECT_EQ(j["pooled"]["peak_force_N"]["count"], 6);
  EXPECT_EQ(j["pooled"]["peak_interval_s"]["count"], 3);
  EXPECT_EQ(j["pooled"]["breaking_length_m"]["count"], 3);
  EXPECT_DOUBLE_EQ(j["pooled"]["peak_force_N"]["median"].get<double>(), 57.5);
  EXPECT_EQ(j["example_run"], "run-001");
  // one run unfinished: the ensemble is incomplete
  std::filesystem::remove_all(tmp.path() / "run-004");
  write_ensemble_statistics(e);
  std::ifstream again(tmp.path() / "ensemble.json");
  EXPECT_EQ(nlohmann::json::parse(again)["status"], "incomplete");
}

}  // namespace
}  // namespace icedem
