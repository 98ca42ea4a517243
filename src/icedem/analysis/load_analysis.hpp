// Analysis of a run's ice-load record (physics-notes section 7): peaks by the Rayleigh criterion
// above a floor after an optional zero-phase low-pass, their statistics and distributions, the
// Welch PSD of the detrended load and its dominant frequency; beside them the ISO 19906 loads for
// the scenario's cone and, when given, a measured record's figures.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "icedem/analysis/breaking.hpp"
#include "icedem/analysis/iso19906.hpp"
#include "icedem/analysis/peaks.hpp"
#include "icedem/analysis/psd.hpp"
#include "icedem/io/records.hpp"
#include "icedem/scenario/scenario.hpp"

namespace icedem {

// How the bonds failed, from a run's breaks.csv.
struct FailureSummary {
  std::size_t breaks = 0, in_tension = 0, in_shear = 0;
  // tension breaks whose peak stress is mostly bending stress (the bending part of sigma
  // exceeds the axial part); -1 when the record predates the bending column
  long long bending_dominated = -1;
  // median horizontal distance of the breaks from the analysed structure's axis at the time of
  // each break [m]; NaN when there are none or the structure has no axis
  double median_distance_from_axis = NAN;
};

// Reads breaks.csv. Throws InputError naming the file and line for a malformed file.
FailureSummary summarize_failure(const std::string& breaks_csv, const Scenario& scenario,
                                 const std::string& structure);

struct LoadAnalysis {
  std::string structure;         // whose load
  AnalysisScenario options;      // every choice made
  double sample_rate = 0.0;      // [Hz]
  double record_duration = 0.0;  // analysed part [s]
  // the record analysed: "interval_mean" (forces.csv's NAME_ice_load_mean_N, the mean of every
  // step's load over each output interval) or, for a record without it, "instantaneous"
  std::string record;
  double max_force = 0.0;           // of the analysed record, unfiltered [N]
  double max_step_force = NAN;      // the largest load of any step in the analysed part [N]
  double max_filtered_force = 0.0;  // of the low-passed record the peaks come from [N]
  double floor = 0.0;               // absolute peak floor: floor_fraction x max_filtered_force [N]
  // the window's first and last stretches where the low-pass lacks samples on one side (the
  // record's end; its start when no samples precede the window): left out of the peaks and of
  // max_filtered_force [s]; 0 without a low-pass, and for a record too short to spare both
  // (analysed whole, its ends included)
  double filter_edge_start = 0.0, filter_edge_end = 0.0;
  std::vector<double> time, load, filtered;  // the analysed record and its low-passed version
  std::vector<Peak> peaks;                   // on the (filtered) record
  PeakStatistics stats;
  Spectrum spectrum;
  double dominant_frequency = 0.0;             // [Hz]
  std::optional<ConeLoad> ralston, croasdale;  // for the first cone, when sigma_f is known
  std::string iso_note;                        // why the ISO loads are missing, when they are
  FrequencyBand iec_band{0.0, 0.0};
  nlohmann::json reference;  // the measured figures and the ratios to them; null when none
  std::optional<FailureSummary> failure;  // when the run folder holds a breaks.csv
  // the breaking events and lengths (analysis/breaking.hpp), when the run folder holds a
  // breaks.csv and the structure has a waterline (cone or cylinder); else why not
  std::optional<BreakingLengths> breaking;
  std::string breaking_note;
  // the characteristic lengths (D / (rho_w g))^(1/4) of the modelled sheet (lattice theory; unset
  // where there is none) and of the ice it stands for (E h^3 / (12 (1 - nu^2))) [m]
  std::optional<double> sheet_characteristic_length;
  double ice_characteristic_length = NAN;
};

// The breaking events of a run's breaks.csv (analysis/breaking.hpp) for the analysed structure,
// with the sheet's bond graph rebuilt from the scenario; sets a.breaking (or a.breaking_note) and
// the characteristic lengths. Throws InputError for a record that does not fit the scenario.
void analyze_breaking(LoadAnalysis& a, const std::string& breaks_csv, const Scenario& s);

// Analyses the record with the scenario's [analysis] choices. Throws InputError for a record
// too short to analyse.
LoadAnalysis analyze_load(const LoadRecord& record, const Scenario& scenario);

// Writes peaks.csv, psd.csv, load.csv (the analysed record and its low-passed version),
// breaking.csv (the breaking events, when analysed) and analysis.json into dir and adds the
// headline figures to dir/summary.json (created when missing).
void write_load_analysis(const std::string& dir, const LoadAnalysis& a, const Scenario& s);

// analysis.json of an analysis (without the breaks' parts when it has none).
nlohmann::json load_analysis_json(const LoadAnalysis& a, const Scenario& s);

// The analysis of a run folder's forces.csv alone (peaks, PSD, ISO loads; no breaks, no breaking
// lengths), written nowhere: for studies of the analysis choices. Throws InputError as below.
LoadAnalysis analyze_folder_record(const std::string& dir, const Scenario& scenario);

// The analysis of a run folder: its forces.csv (with the scenario's [analysis] choices) and, when
// present, its breaks.csv; the results are written into the folder (write_load_analysis).
// Throws InputError for a record that is missing, malformed or too short to analyse.
LoadAnalysis analyze_run_folder(const std::string& dir, const Scenario& scenario);

// The scenario a run folder's record is analysed again with (`icedem analyze`): its
// scenario.resolved.toml with `overrides` (analysis.* keys only: the run is done) and, when
// `reference` is not empty, that measured record's figures (analysis.reference). Throws
// InputError, naming `dir_key` for a folder that holds no run or a bending test's results.
Scenario folder_analysis_scenario(const std::string& dir, const std::vector<Override>& overrides,
                                  const std::string& reference, const std::string& dir_key = "DIR");

}  // namespace icedem
