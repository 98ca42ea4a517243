// A three_point_bending scenario run into a results folder (the driver beside the ice run's):
// bending.csv (force against platen displacement and deflection), breaks.csv, VTK snapshots of
// the fracture and bending.json (peak force, flexural strength, slopes, beam theory).
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "icedem/calibration/bending.hpp"
#include "icedem/scenario/scenario.hpp"

namespace icedem {

// The test a scenario describes. Throws InputError (key "bending") for a specimen or set-up that
// cannot be built.
BendingTest make_bending_test(const Scenario& s, int threads = -1);

struct BendingRunOptions {
  bool all_snapshots = true;  // false: the final one only
  int threads = -1;           // < 0: the scenario's run.threads
  // called about every output.progress_interval of wall-clock time (may be empty)
  std::function<void(const BendingSample& latest, double expected_failure_time)> progress;
};

struct BendingRun {
  BendingResult result;
  double wall = 0.0;  // [s]
};

// Runs the test into `out` (an existing folder). Throws InputError for a bad set-up.
BendingRun run_bending_test(const Scenario& s, const std::filesystem::path& out,
                            const BendingRunOptions& o);

// bending.json of a test.
nlohmann::ordered_json bending_result_json(const Scenario& s, const BendingResult& r, double wall);

// One line saying what the test gave (peak, sigma_f, slope against theory, ...).
std::string bending_result_line(const Scenario& s, const BendingResult& r);

// A progress line: time, the expected time to failure, platen displacement, force, breaks.
std::string bending_progress_line(const BendingSample& latest, double expected_failure_time);

}  // namespace icedem
