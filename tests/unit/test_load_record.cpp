// forces.csv keeps the impulse: every row carries the mean of the ice load over its output
// interval and the interval's maximum (run/ice_run.hpp LoadInterval), and the analysis reads the
// interval mean.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "icedem/analysis/load_analysis.hpp"
#include "icedem/analysis/psd.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/io/records.hpp"
#include "icedem/run/ice_run.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"
#include "temp_dir.hpp"

namespace icedem {
namespace {

const std::string tiny_cone = std::string(ICEDEM_SOURCE_DIR) + "/tests/data/tiny-cone.toml";

TEST(LoadInterval, AnAlternatingLoadIsAveragedExactly) {
  // a load switching between 10 N and 30 N every step, far faster than the interval: every
  // instant the row could sample says 10 or 30, the interval's mean is 20 exactly
  LoadInterval l;
  for (int k = 0; k < 10; ++k) l.add(k % 2 == 0 ? 10.0 : 30.0);
  EXPECT_EQ(l.steps, 10u);
  EXPECT_EQ(l.mean(30.0), 20.0);
  EXPECT_EQ(l.max(30.0), 30.0);
}

TEST(LoadInterval, ASineOfWholePeriodsInsideTheIntervalAveragesToItsOffset) {
  // 5 N + 100 N sin(2 pi t / T), T = a quarter of the interval, 16 steps per period
  LoadInterval l;
  const int steps = 64;
  for (int k = 1; k <= steps; ++k) {
    l.add(5.0 + 100.0 * std::sin(2.0 * std::numbers::pi * k / 16.0));
  }
  EXPECT_NEAR(l.mean(0.0), 5.0, 1e-12);
  EXPECT_NEAR(l.max(0.0), 105.0, 1e-12);
}

TEST(LoadInterval, AnIntervalWithoutStepsIsItsInstant) {
  const LoadInterval l;
  EXPECT_EQ(l.mean(7.5), 7.5);
  EXPECT_EQ(l.max(7.5), 7.5);
}

TEST(LoadRecord, TheRunsImpulseIsTheSumOfTheRows) {
  testing::TempDir tmp;
  // the force interval is not a whole number of steps of the last, shorter interval
  const std::vector<Override> ov{{"run.duration", "0.0805"},
                                 {"output.force_interval", "0.002"},
                                 {"output.snapshot_interval", "0"},
                                 {"output.checkpoint_interval", "0"}};
  // the impulse of every step, stepped here without the run
  double impulse = 0.0, scale = 0.0, largest = 0.0;
  {
    const Scenario s = load_scenario(tiny_cone, ov);
    Model m = build_model(s);
    const double dt = m.sim->dt();
    const auto steps = static_cast<std::uint64_t>(std::ceil(s.run.duration / dt - 1e-9));
    while (m.sim->step_count() < steps) {
      m.sim->step();
      const double f = ice_load(*m.sim, m, 0);
      impulse += f * dt;
      scale += std::fabs(f) * dt;
      largest = std::max(largest, f);
    }
  }
  ASSERT_GT(scale, 0.0) << "the cone never touched the ice: the test proves nothing";
  IceRun run = IceRun::start(load_scenario(tiny_cone, ov), tmp.path() / "run", false);
  ASSERT_EQ(run.run().status, RunStatus::completed);
  const LoadRecord r = read_load_record((tmp.path() / "run" / "forces.csv").string(), "");
  ASSERT_TRUE(r.has_interval());
  ASSERT_GT(r.time.size(), 10u);
  // the times hold 6 decimals (each off by up to 5e-7 s) and the means 7 significant digits:
  // the sum of the rows can miss the impulse by this much at most
  double rows = 0.0, row_max = 0.0, bound = 0.0;
  for (std::size_t k = 1; k < r.time.size(); ++k) {
    rows += r.interval_mean[k] * (r.time[k] - r.time[k - 1]);
    bound += std::fabs(r.interval_mean[k]) * (1e-6 + 5e-7 * (r.time[k] - r.time[k - 1]));
    row_max = std::max(row_max, r.interval_max[k]);
    EXPECT_LE(r.interval_mean[k], r.interval_max[k] * (1 + 1e-6) + 1e-9);
  }
  EXPECT_NEAR(rows, impulse, bound);
  EXPECT_LT(bound, 1e-3 * scale);  // and that is a tight test
  EXPECT_NEAR(row_max, largest, 1e-6 * largest);
  EXPECT_NEAR(row_max, run.max_load()[0], 1e-6 * largest);
}

TEST(LoadAnalysis, ReadsTheIntervalMeanAndSaysSo) {
  // the instants oscillate between 0 and 200 N, the interval means are a slow sine around 50 N
  LoadRecord r;
  r.structure = "cone";
  for (int k = 0; k < 400; ++k) {
    r.time.push_back(0.01 * k);
    r.load.push_back(k % 2 == 0 ? 0.0 : 200.0);
    r.interval_mean.push_back(50.0 + 10.0 * std::sin(2.0 * std::numbers::pi * 0.01 * k));
    r.interval_max.push_back(250.0);
  }
  Scenario s = load_scenario(tiny_cone, {{"analysis.lowpass_frequency", "0"}});
  const LoadAnalysis a = analyze_load(r, s);
  EXPECT_EQ(a.record, "interval_mean");
  EXPECT_NEAR(a.max_force, 60.0, 1e-3);
  EXPECT_EQ(a.max_step_force, 250.0);
  EXPECT_EQ(a.load, r.interval_mean);
  // a record without interval means is analysed as it is, and says so
  r.interval_mean.clear();
  r.interval_max.clear();
  const LoadAnalysis b = analyze_load(r, s);
  EXPECT_EQ(b.record, "instantaneous");
  EXPECT_EQ(b.max_force, 200.0);
}

// 1 kHz interval means of 50 N + 40 N sin(2 pi t), t in [0, 3) s: maxima of 90 N at 0.25 + k s,
// minima of 10 N between them, so each maximum is a peak of its own (Rayleigh fraction 0.5)
LoadRecord slow_sine_record() {
  LoadRecord r;
  r.structure = "cone";
  for (int k = 0; k < 3000; ++k) {
    const double t = 0.001 * k;
    r.time.push_back(t);
    r.interval_mean.push_back(50.0 + 40.0 * std::sin(2.0 * std::numbers::pi * t));
    r.load.push_back(r.interval_mean.back());
    r.interval_max.push_back(r.interval_mean.back());
  }
  return r;
}

std::vector<Override> low_pass_10_hz(const std::string& start_time) {
  return {{"analysis.lowpass_frequency", "10"},
          {"analysis.start_time", start_time},
          {"analysis.floor_fraction", "0.2"},
          {"analysis.rayleigh_fraction", "0.5"}};
}

TEST(LoadAnalysis, ASpikeInTheRecordsLastSampleIsNeitherAPeakNorTheFilteredMaximum) {
  // The zero-phase filter has no samples after the record's end, and its odd reflection pins the
  // filtered end to the raw last sample: a 500 N sample there came through as a 500 N
  // "maximum" of the 10 Hz record, and the filter rings before it. The stretch of two settling
  // times (2 fs / cutoff = 200 samples, 0.2 s) at the end is left out of the peaks and of the
  // filtered maximum (with one settling time, the ringing made a "peak" of 25 N at 2.894 s).
  LoadRecord r = slow_sine_record();
  r.interval_mean.back() = 500.0;
  const Scenario s = load_scenario(tiny_cone, low_pass_10_hz("0.5"));
  const LoadAnalysis a = analyze_load(r, s);
  EXPECT_GT(a.filtered.back(), 400.0);  // the end is still the raw sample's, as written
  EXPECT_EQ(a.max_force, 500.0);        // and the unfiltered maximum is the record's
  // the sine's 90 N through |H|^2 = 1 / (1 + (1 Hz / 10 Hz)^4)
  EXPECT_NEAR(a.max_filtered_force, 50.0 + 40.0 / (1.0 + 1e-4), 0.01);
  EXPECT_NEAR(a.floor, 0.2 * a.max_filtered_force, 1e-12);
  EXPECT_NEAR(a.filter_edge_end, 0.2, 1e-9);
  EXPECT_EQ(a.filter_edge_start, 0.0);  // 500 samples precede the window, 200 are needed
  ASSERT_EQ(a.peaks.size(), 2u);        // at 1.25 and 2.25 s (0.25 s is before the window)
  for (const Peak& p : a.peaks) {
    EXPECT_NEAR(p.force, 90.0, 0.02) << p.time;
    EXPECT_EQ(a.time[p.index], p.time);  // an index into the analysed window
  }
}

TEST(LoadAnalysis, TheLowPassHasTheSamplesBeforeTheWindowAsItsLeadIn) {
  // a 500 N sample at the window's first instant: with the record before the window as the
  // filter's lead-in it is smoothed as any sample inside the record is
  LoadRecord r = slow_sine_record();
  r.interval_mean[500] = 500.0;  // t = 0.5 s, the window's start
  const Scenario s = load_scenario(tiny_cone, low_pass_10_hz("0.5"));
  const LoadAnalysis a = analyze_load(r, s);
  const std::vector<double> whole = lowpass_zero_phase(r.interval_mean, 1000.0, 10.0);
  ASSERT_EQ(a.filtered.size(), whole.size() - 500);
  for (std::size_t k = 0; k < a.filtered.size(); ++k) {
    EXPECT_NEAR(a.filtered[k], whole[k + 500], 1e-9) << k;
  }
  EXPECT_LT(a.filtered.front(), 150.0);  // the window's own padding kept it at 500 N
  EXPECT_EQ(a.filter_edge_start, 0.0);
  // a window that starts with the record has no lead-in: its first 0.2 s are left out too, and a
  // 500 N first sample is neither a peak nor the filtered maximum
  LoadRecord first = slow_sine_record();
  first.interval_mean.front() = 500.0;
  const LoadAnalysis b = analyze_load(first, load_scenario(tiny_cone, low_pass_10_hz("0")));
  EXPECT_NEAR(b.filter_edge_start, 0.2, 1e-9);
  EXPECT_NEAR(b.filter_edge_end, 0.2, 1e-9);
  EXPECT_GT(b.filtered.front(), 400.0);
  EXPECT_NEAR(b.max_filtered_force, 50.0 + 40.0 / (1.0 + 1e-4), 0.01);
  ASSERT_EQ(b.peaks.size(), 3u);  // at 0.25, 1.25 and 2.25 s
  for (const Peak& p : b.peaks) {
    EXPECT_NEAR(p.force, 90.0, 0.02) << p.time;
    EXPECT_EQ(b.time[p.index], p.time);  // an index into the analysed window, past its head
  }
  // a record too short to spare 0.2 s at both ends (0.3 s) is analysed whole, and says so
  LoadRecord short_record = slow_sine_record();
  short_record.time.resize(301);
  short_record.interval_mean.resize(301);
  short_record.load.resize(301);
  short_record.interval_max.resize(301);
  const LoadAnalysis d = analyze_load(short_record, load_scenario(tiny_cone, low_pass_10_hz("0")));
  EXPECT_EQ(d.filter_edge_start, 0.0);
  EXPECT_EQ(d.filter_edge_end, 0.0);
  EXPECT_EQ(d.max_filtered_force, *std::max_element(d.filtered.begin(), d.filtered.end()));
  ASSERT_EQ(d.peaks.size(), 1u);              // the sine's maximum at 0.25 s
  EXPECT_NEAR(d.peaks[0].time, 0.25, 0.005);  // 2 ms early: the end 0.05 s away pulls the filter
  // without a low-pass nothing is left out
  const LoadAnalysis c = analyze_load(
      r, load_scenario(tiny_cone,
                       {{"analysis.lowpass_frequency", "0"}, {"analysis.start_time", "0"}}));
  EXPECT_EQ(c.filter_edge_start, 0.0);
  EXPECT_EQ(c.filter_edge_end, 0.0);
  EXPECT_EQ(c.max_filtered_force, 500.0);
}

}  // namespace
}  // namespace icedem

namespace icedem {
namespace {

// The text of a file in `dir`, written for a reader test.
std::string write_file(const std::filesystem::path& dir, const std::string& name,
                       const std::string& text) {
  const std::filesystem::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

// Expects reader(file) to throw InputError whose text holds `what`.
template <class Read>
void expect_refused(Read&& reader, const std::string& file, const std::string& what) {
  try {
    (void)reader(file);
    ADD_FAILURE() << file << " was read; expected an error with '" << what << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), file);
  }
}

const std::string forces_header = forces_csv_header({"cone"});
std::string forces_row(double t, double load) {
  StructureLoadSample s;
  s.ice_load = s.interval_mean = s.interval_max = load;
  return forces_csv_row(t, 6, {s}, 0);
}

TEST(LoadRecord, AWholeRecordIsReadAndADamagedOneIsRefusedWithItsLine) {
  testing::TempDir tmp;
  const auto read = [](const std::string& f) { return read_load_record(f, ""); };
  std::string whole = forces_header;
  for (int k = 0; k <= 10; ++k) whole += forces_row(0.001 * k, 10.0 * k);
  whole += forces_row(0.0105, 99.0);  // the run's end between two intervals
  const LoadRecord r = read(write_file(tmp.path(), "whole.csv", whole));
  ASSERT_EQ(r.time.size(), 12u);
  EXPECT_EQ(r.load[10], 100.0);
  EXPECT_EQ(r.time.back(), 0.0105);

  std::string rows = forces_header;
  for (int k = 0; k <= 10; ++k) rows += forces_row(0.001 * k, 1.0);
  expect_refused(read, write_file(tmp.path(), "cut.csv", rows.substr(0, rows.size() - 4)),
                 ":12: the row is cut short (no line end)");
  expect_refused(read, write_file(tmp.path(), "header.csv", forces_header.substr(0, 20)),
                 ":1: the header is cut short");
  expect_refused(read, write_file(tmp.path(), "repeated.csv", rows + forces_row(0.01, 1.0)),
                 ":13: time 0.010000 s does not follow 0.01 s of the row before");
  expect_refused(read,
                 write_file(tmp.path(), "backwards.csv",
                            forces_header + forces_row(0.0, 1.0) + forces_row(0.001, 1.0) +
                                forces_row(0.0005, 1.0)),
                 ":4: time 0.000500 s does not follow");
  expect_refused(read,
                 write_file(tmp.path(), "missing.csv",
                            forces_header + forces_row(0.0, 1.0) + forces_row(0.001, 1.0) +
                                forces_row(0.003, 1.0)),
                 ":4: time 0.003000 s is 0.002 s after the row before, where the rows are 0.001 s "
                 "apart: rows are missing");
  expect_refused(read, write_file(tmp.path(), "empty-line.csv", forces_header + "\n"),
                 ":2: an empty line where a row should be");
  expect_refused(read, write_file(tmp.path(), "empty.csv", ""), "empty: not a forces.csv");
}

TEST(BreakRecord, RowsAreCompleteAndInTimeOrder) {
  testing::TempDir tmp;
  const auto row = [](double t, std::uint32_t bond) {
    return fmt::format("{:.6f},1,{},0,1,tension,0,0,0,1,0,0\n", t, bond);
  };
  const std::string head = breaks_csv_header;
  // two breaks in one step share its time
  const BreakRecord r = read_break_record(
      write_file(tmp.path(), "ok.csv", head + row(0.01, 3) + row(0.01, 5) + row(0.02, 1)));
  EXPECT_EQ(r.size(), 3u);
  EXPECT_EQ(read_break_record(write_file(tmp.path(), "none.csv", "")).size(), 0u);
  expect_refused(read_break_record,
                 write_file(tmp.path(), "order.csv", head + row(0.02, 3) + row(0.01, 5)),
                 ":3: time 0.010000 s is before 0.02 s of the row before");
  const std::string cut = head + row(0.01, 3);
  expect_refused(read_break_record,
                 write_file(tmp.path(), "cut.csv", cut.substr(0, cut.size() - 1)),
                 ":2: the row is cut short");
  expect_refused(
      read_break_record,
      write_file(tmp.path(), "inf.csv", head + row(0.01, 3) + "inf,1,2,0,1,shear,0,0,0,1,0,0\n"),
      ":3: 'inf' is not a finite number");
}

TEST(LoadAnalysis, LoadsWhoseSpectrumOverflowsAndALowPassAboveNyquistAreRefused) {
  const Scenario s = load_scenario(tiny_cone, {{"analysis.lowpass_frequency", "0"}});
  LoadRecord r = slow_sine_record();
  r.file = "forces.csv";
  r.interval_mean[1500] = 1e308;  // finite, but its square is not
  try {
    (void)analyze_load(r, s);
    ADD_FAILURE() << "a load of 1e308 N was analysed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "forces.csv");
    EXPECT_NE(std::string(e.what()).find("1e+308 N are too large to analyse"), std::string::npos)
        << e.what();
  }
  // 1 kHz samples: the Nyquist frequency is 500 Hz
  const Scenario high = load_scenario(tiny_cone, {{"analysis.lowpass_frequency", "500"}});
  try {
    (void)analyze_load(slow_sine_record(), high);
    ADD_FAILURE() << "a low-pass at the Nyquist frequency was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "analysis.lowpass_frequency");
    EXPECT_NE(std::string(e.what()).find("is not below the record's Nyquist frequency, 500 Hz"),
              std::string::npos)
        << e.what();
  }
  const Scenario below = load_scenario(tiny_cone, {{"analysis.lowpass_frequency", "499"}});
  EXPECT_GT(analyze_load(slow_sine_record(), below).peaks.size(), 0u);
}

}  // namespace
}  // namespace icedem
