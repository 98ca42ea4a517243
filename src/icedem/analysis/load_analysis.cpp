#include "icedem/analysis/load_analysis.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "icedem/analysis/statistics.hpp"
#include "icedem/io/atomic_file.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/scenario/model.hpp"

namespace icedem {

namespace fs = std::filesystem;

namespace {

// The figures of a measured record: [measured] max_force_N and mean_peak_force_N, optional
// [paper_dem] with the same keys.
nlohmann::json compare_with_reference(const std::string& file, const LoadAnalysis& a) {
  toml::table t;
  try {
    t = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<int>(e.source().begin.line), "",
                     fmt::format("malformed TOML: {}", e.description()));
  }
  // every figure is a finite number, of 0 or more (a force, a frequency, an interval)
  const auto refuse = [&](const toml::node& n, const std::string& key, const std::string& what) {
    throw InputError(file, static_cast<int>(n.source().begin.line), key, what);
  };
  const auto checked = [&](const toml::node& n, const std::string& key) {
    const std::optional<double> v = n.value<double>();
    if (!v) refuse(n, key, "expected a number");
    if (!std::isfinite(*v)) refuse(n, key, "value is not finite");
    if (*v < 0.0) refuse(n, key, fmt::format("must not be negative, found {}", *v));
    return *v;
  };
  const auto figure = [&](const char* section, const char* key) -> std::optional<double> {
    const toml::node* n = t[section][key].node();
    if (n == nullptr) return std::nullopt;
    return checked(*n, fmt::format("{}.{}", section, key));
  };
  const auto measured_max = figure("measured", "max_force_N");
  const auto measured_mean = figure("measured", "mean_peak_force_N");
  if (!measured_max || !measured_mean) {
    throw InputError(file, 0, "measured",
                     "a reference needs [measured] max_force_N and mean_peak_force_N");
  }
  for (const auto& [key, v] : {std::pair{"measured.max_force_N", *measured_max},
                               {"measured.mean_peak_force_N", *measured_mean}}) {
    if (!(v > 0.0))
      refuse(*t.at_path(key).node(), key, "must be positive (the ratio divides by it)");
  }
  nlohmann::json j;
  j["file"] = fs::path(file).filename().string();
  j["max_force_N"] = *measured_max;
  j["mean_peak_force_N"] = *measured_mean;
  j["max_force_ratio"] = a.max_force / *measured_max;
  j["mean_peak_force_ratio"] = a.stats.mean / *measured_mean;
  if (const auto f = figure("measured", "psd_peak_frequency_Hz")) j["psd_peak_frequency_Hz"] = *f;
  for (const char* range : {"peak_force_range_N", "peak_interval_range_s"}) {
    if (const toml::array* r = t["measured"][range].as_array(); r != nullptr && r->size() == 2) {
      const std::string key = fmt::format("measured.{}", range);
      const double lo = checked(*r->get(0), key), hi = checked(*r->get(1), key);
      if (lo > hi) refuse(*r, key, fmt::format("[{}, {}] is not a range (low, high)", lo, hi));
      j[range] = {lo, hi};
      const bool forces = std::string_view(range) == "peak_force_range_N";
      std::size_t inside = 0, total = 0;
      if (forces) {
        for (const Peak& p : a.peaks) inside += p.force >= lo && p.force <= hi ? 1 : 0;
        total = a.peaks.size();
      } else {
        for (double dt : a.stats.intervals) inside += dt >= lo && dt <= hi ? 1 : 0;
        total = a.stats.intervals.size();
      }
      j[forces ? "peaks_in_range_fraction" : "intervals_in_range_fraction"] =
          total > 0 ? static_cast<double>(inside) / static_cast<double>(total) : 0.0;
    }
  }
  if (const auto m = figure("paper_dem", "max_force_N")) j["paper_dem_max_force_N"] = *m;
  if (const auto m = figure("paper_dem", "mean_peak_force_N"))
    j["paper_dem_mean_peak_force_N"] = *m;
  return j;
}

}  // namespace

FailureSummary summarize_failure(const std::string& breaks_csv, const Scenario& s,
                                 const std::string& structure) {
  const BreakRecord r = read_break_record(breaks_csv);
  FailureSummary out;
  // the axis of the structure analysed, as it moves
  const StructureScenario* axis = nullptr;
  for (const StructureScenario& st : s.structures) {
    const bool revolved = st.kind == StructureKind::cone || st.kind == StructureKind::cylinder;
    if (revolved && (structure.empty() || st.name == structure)) {
      axis = &st;
      break;
    }
  }
  if (r.has_bending) out.bending_dominated = 0;
  std::vector<double> distance;
  for (std::size_t k = 0; k < r.size(); ++k) {
    ++out.breaks;
    if (!r.tension[k]) {
      ++out.in_shear;
    } else {
      ++out.in_tension;
      if (r.has_bending && r.bending[k] > r.sigma[k] - r.bending[k]) ++out.bending_dominated;
    }
    if (axis != nullptr) {
      const Vec3 centre = axis->position + (axis->velocity * r.time[k]) * axis->direction;
      distance.push_back(std::hypot(r.x[k] - centre.x, r.y[k] - centre.y));
    }
  }
  if (!distance.empty()) out.median_distance_from_axis = median(distance);
  return out;
}

namespace {

// The record against the run that wrote it (its summary.json, where there is one): its rows at
// the run's output interval (output.force_interval in whole steps of its time step), none missing,
// and, for a run that completed, up to the run's end (not cut at a line end).
void check_record_against_run(const LoadRecord& r, const fs::path& dir, const Scenario& s) {
  nlohmann::json summary;
  try {
    std::ifstream in(dir / "summary.json");
    if (!in) return;
    summary = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return;  // a summary being written; the record's own checks stand
  }
  if (!summary.is_object()) return;
  const auto number = [&](const char* key) {
    return summary.contains(key) && summary[key].is_number() ? summary[key].get<double>() : NAN;
  };
  const double dt = number("time_step_s");
  if (dt > 0.0 && std::isfinite(dt)) {
    const double every = dt * static_cast<double>(std::max<long long>(
                                  1, std::llround(s.output.force_interval / dt)));
    for (std::size_t k = 1; k < r.time.size(); ++k) {
      if (r.time[k] - r.time[k - 1] > 1.25 * every) {
        throw InputError(r.file, static_cast<int>(k) + 2, "",
                         fmt::format("time {:.9g} s is {:.6g} s after the row before, where the "
                                     "run wrote a row every {:.6g} s: rows are missing",
                                     r.time[k], r.time[k] - r.time[k - 1], every));
      }
    }
  }
  const double end = number("simulated_time_s");
  const bool completed = summary.contains("status") && summary["status"] == "completed";
  if (completed && std::isfinite(end) && !r.time.empty() && r.time.back() < end - 1e-6) {
    throw InputError(r.file, static_cast<int>(r.time.size()) + 1, "",
                     fmt::format("the record ends at t = {:.9g} s, but the run completed at "
                                 "{:.9g} s (summary.json): it was cut",
                                 r.time.back(), end));
  }
}

}  // namespace

LoadAnalysis analyze_folder_record(const std::string& dir, const Scenario& s) {
  const LoadRecord r =
      read_load_record((fs::path(dir) / "forces.csv").string(), s.analysis.structure);
  check_record_against_run(r, dir, s);
  return analyze_load(r, s);
}

LoadAnalysis analyze_run_folder(const std::string& dir, const Scenario& s) {
  LoadAnalysis a = analyze_folder_record(dir, s);
  const fs::path breaks = fs::path(dir) / "breaks.csv";
  if (fs::exists(breaks)) {
    a.failure = summarize_failure(breaks.string(), s, a.structure);
    analyze_breaking(a, breaks.string(), s);
  }
  write_load_analysis(dir, a, s);
  return a;
}

void analyze_breaking(LoadAnalysis& a, const std::string& breaks_csv, const Scenario& s) {
  const double h = s.ice.thickness, e = s.analysis.elastic_modulus, nu = s.analysis.poisson_ratio;
  const double foundation = s.water.density * s.run.gravity;
  if (foundation > 0.0) {
    a.ice_characteristic_length =
        std::pow(e * h * h * h / (12.0 * (1.0 - nu * nu)) / foundation, 0.25);
  }
  std::size_t k = 0;
  while (k < s.structures.size() && s.structures[k].name != a.structure) ++k;
  if (k == s.structures.size()) {
    a.breaking_note = "the analysed structure is not in the scenario";
    return;
  }
  const StructureScenario& st = s.structures[k];
  double radius = 0.0;
  if (st.kind == StructureKind::cone) {
    radius = 0.5 * st.waterline_diameter;
  } else if (st.kind == StructureKind::cylinder) {
    radius = 0.5 * st.diameter;
  } else {
    a.breaking_note = "the structure has no waterline circle (a cone or a cylinder has)";
    return;
  }
  const BreakRecord r = read_break_record(breaks_csv);
  const Model m = build_model(s);  // the bond graph of the sheet (the same for the same scenario)
  a.sheet_characteristic_length = m.characteristic_length;
  WaterlineGeometry g;
  g.position = st.position;
  g.velocity = st.velocity * st.direction;
  g.drive = m.drive[k];
  g.radius = radius;
  a.breaking =
      breaking_lengths(m.sim->particles.size(), m.sim->bonds.i, m.sim->bonds.j, r, g, breaks_csv);
}

LoadAnalysis analyze_load(const LoadRecord& record, const Scenario& s) {
  LoadAnalysis a;
  a.structure = record.structure;
  a.options = s.analysis;
  const AnalysisScenario& o = s.analysis;
  // the interval means keep every step's impulse: a load that varies faster than the output
  // interval is averaged, not sampled (aliased)
  a.record = record.has_interval() ? "interval_mean" : "instantaneous";
  const std::vector<double>& load = record.has_interval() ? record.interval_mean : record.load;
  std::vector<double> t, f, step_max;
  std::vector<double> lead_in;  // the load before the analysed window, for the low-pass only
  for (std::size_t k = 0; k < record.time.size(); ++k) {
    if (record.time[k] + 1e-12 < o.start_time) {
      lead_in.push_back(load[k]);
      continue;
    }
    t.push_back(record.time[k]);
    f.push_back(load[k]);
    if (record.has_interval()) step_max.push_back(record.interval_max[k]);
  }
  // the row written at the end of a run may fall between two output intervals: the analysis
  // needs an even sampling, so a last sample closer than half an interval is left out
  if (t.size() >= 3 && t[t.size() - 1] - t[t.size() - 2] < 0.5 * (t[1] - t[0])) {
    t.pop_back();
    f.pop_back();
    if (!step_max.empty()) step_max.pop_back();
  }
  if (t.size() < 16) {
    throw InputError("", 0, "analysis.start_time",
                     fmt::format("the record holds {} samples after t = {} s: too few to analyse",
                                 t.size(), o.start_time));
  }
  a.record_duration = t.back() - t.front();
  a.sample_rate = static_cast<double>(t.size() - 1) / a.record_duration;
  a.max_force = *std::max_element(f.begin(), f.end());
  if (!step_max.empty()) a.max_step_force = *std::max_element(step_max.begin(), step_max.end());
  if (o.lowpass_frequency > 0.0 && !(o.lowpass_frequency < 0.5 * a.sample_rate)) {
    throw s.error("analysis.lowpass_frequency",
                  fmt::format("{:g} Hz is not below the record's Nyquist frequency, {:g} Hz (half "
                              "its {:g} samples per second): give a lower one, or 0 for no "
                              "low-pass",
                              o.lowpass_frequency, 0.5 * a.sample_rate, a.sample_rate));
  }
  std::vector<double> filtered = f;
  std::size_t head = 0, tail = 0;  // samples at the window's ends left out of the peaks
  if (o.lowpass_frequency > 0.0) {
    // The low-pass runs over the whole record, so that the window's start has the samples
    // before analysis.start_time as its lead-in. Where the filter has no samples on one side
    // (the record's end; its start, when the window starts there), the zero-phase filter's
    // output follows the raw samples (the odd reflection pins the end value) and rings after a
    // jump there, so the peaks and the filtered maximum come from the samples at least two
    // settling times (2 fs / cutoff samples) inside the record: the Butterworth's ringing decays
    // as exp(-zeta omega_c t), to 1.2 % after one settling time and to 1.4e-4 after two.
    std::vector<double> whole = lead_in;
    whole.insert(whole.end(), f.begin(), f.end());
    const std::vector<double> y = lowpass_zero_phase(whole, a.sample_rate, o.lowpass_frequency);
    filtered.assign(y.begin() + static_cast<std::ptrdiff_t>(lead_in.size()), y.end());
    const std::size_t edge = 2 * lowpass_settling_samples(a.sample_rate, o.lowpass_frequency);
    head = lead_in.size() >= edge ? 0 : edge - lead_in.size();
    tail = edge;
    // a record too short to spare both ends (under four settling times, e.g. a test run) is
    // analysed whole, its ends included, and analysis.json says so (both stretches 0)
    if (head + tail + 3 > f.size()) head = tail = 0;
  }
  a.filter_edge_start = t[head] - t.front();
  a.filter_edge_end = t.back() - t[t.size() - 1 - tail];
  const auto from = static_cast<std::ptrdiff_t>(head);
  const auto to = static_cast<std::ptrdiff_t>(t.size() - tail);
  // the floor is a fraction of the maximum of the record the peaks are taken from
  a.max_filtered_force = *std::max_element(filtered.begin() + from, filtered.begin() + to);
  a.floor = o.floor_fraction * a.max_filtered_force;
  a.peaks = select_peaks(std::vector<double>(t.begin() + from, t.begin() + to),
                         std::vector<double>(filtered.begin() + from, filtered.begin() + to),
                         a.floor, o.rayleigh_fraction);
  for (Peak& p : a.peaks) p.index += head;  // an index into the analysed window
  a.time = t;
  a.load = f;
  a.filtered = std::move(filtered);
  a.stats = peak_statistics(a.peaks);
  WelchOptions w;
  w.segment_duration = o.psd_segment;
  try {
    a.spectrum = welch_psd(f, a.sample_rate, w);
  } catch (const std::invalid_argument& e) {
    throw s.error("analysis.psd_segment", e.what());
  }
  a.dominant_frequency = a.spectrum.dominant_frequency();
  // finite loads whose squares overflow (1e308 N) give an infinite or NaN spectrum
  const auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (!finite(a.spectrum.density) || !finite(a.filtered) || !std::isfinite(a.dominant_frequency)) {
    const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
    throw InputError(record.file, 0, "",
                     fmt::format("loads from {:.6g} N to {:.6g} N are too large to analyse (their "
                                 "spectrum overflows)",
                                 *lo, *hi));
  }

  // the ISO 19906 anchors for the first cone (or the analysed structure, when it is a cone)
  const StructureScenario* cone = nullptr;
  for (const StructureScenario& st : s.structures) {
    if (st.kind == StructureKind::cone && (cone == nullptr || st.name == record.structure)) {
      cone = &st;
    }
  }
  if (cone == nullptr) {
    a.iso_note = "no cone in the scenario";
  } else {
    a.iec_band =
        iec_load_frequency(std::fabs(cone->velocity) + s.boundary.push_velocity, s.ice.thickness);
    if (!o.flexural_strength) {
      a.iso_note = "analysis.flexural_strength not given";
    } else {
      ConeIceCase c;
      c.thickness = s.ice.thickness;
      c.flexural_strength = *o.flexural_strength;
      c.elastic_modulus = o.elastic_modulus;
      c.poisson_ratio = o.poisson_ratio;
      c.waterline_diameter = cone->waterline_diameter;
      c.top_diameter = cone->top_diameter;
      c.cone_angle_deg = cone->cone_angle_deg;
      c.friction = s.wall_contact.friction;
      c.ice_density = s.ice.density;
      c.water_density = s.water.density;
      c.gravity = s.run.gravity;
      try {
        a.ralston = ralston_cone_load(c);
        a.croasdale = croasdale_cone_load(c);
      } catch (const std::invalid_argument& e) {
        a.iso_note = e.what();
      }
    }
  }
  if (!o.reference.empty()) a.reference = compare_with_reference(o.reference, a);
  return a;
}

nlohmann::json load_analysis_json(const LoadAnalysis& a, const Scenario& s) {
  nlohmann::json j;
  const AnalysisScenario& o = a.options;
  j["structure"] = a.structure;
  j["scenario"] = s.title;
  j["choices"] = {{"start_time_s", o.start_time},
                  {"lowpass_frequency_Hz", o.lowpass_frequency},
                  {"lowpass", "2nd-order Butterworth, forwards and backwards (zero phase)"},
                  {"rayleigh_fraction", o.rayleigh_fraction},
                  {"floor_fraction", o.floor_fraction},
                  {"floor_N", a.floor},
                  {"psd", "Welch, Hann windows, 50 % overlap, linear detrend per segment"},
                  {"psd_segment_s", a.spectrum.segment_duration},
                  {"psd_segments", a.spectrum.segments}};
  j["sample_rate_Hz"] = a.sample_rate;
  j["record_duration_s"] = a.record_duration;
  j["load_record"] = a.record;
  j["load_record_definition"] =
      a.record == "interval_mean"
          ? "forces.csv's " + a.structure +
                "_ice_load_mean_N: the impulse of every step over each output interval / the "
                "interval; max_force_N, the peaks and the PSD all come from it"
          : std::string(
                "forces.csv's instantaneous load (a record without interval means); "
                "max_force_N, the peaks and the PSD all come from it");
  j["max_force_N"] = a.max_force;
  if (std::isfinite(a.max_step_force)) j["max_step_force_N"] = a.max_step_force;
  j["max_filtered_force_N"] = a.max_filtered_force;
  // the ends of the window where the low-pass has no samples on one side: no peak and no
  // filtered maximum is taken there
  j["filter_edges_left_out_s"] = {a.filter_edge_start, a.filter_edge_end};
  j["mean_peak_force_N"] = a.stats.mean;
  j["peak_force_std_N"] = a.stats.std_dev;
  j["peak_count"] = a.stats.count;
  j["median_peak_interval_s"] = a.stats.median_interval;
  j["dominant_frequency_Hz"] = std::isfinite(a.dominant_frequency) ? a.dominant_frequency : 0.0;
  j["iec_load_frequency_band_Hz"] = {a.iec_band.low, a.iec_band.high};
  if (a.ralston) {
    j["iso19906_ralston_N"] = a.ralston->total;
    j["iso19906_ralston_breaking_N"] = a.ralston->breaking;
    j["iso19906_croasdale_N"] = a.croasdale->total;
    j["iso19906_croasdale_breaking_N"] = a.croasdale->breaking;
  } else {
    j["iso19906_ralston_N"] = nullptr;
    j["iso19906_croasdale_N"] = nullptr;
    j["iso19906_note"] = a.iso_note;
  }
  if (!a.reference.is_null()) j["reference"] = a.reference;
  if (a.failure) {
    const FailureSummary& f = *a.failure;
    nlohmann::json b;
    b["broken_bonds"] = f.breaks;
    b["in_tension"] = f.in_tension;
    b["in_shear"] = f.in_shear;
    if (f.bending_dominated >= 0) {
      b["bending_dominated"] = f.bending_dominated;
      // no breaks: no fraction (null)
      b["bending_failure_fraction"] =
          f.breaks > 0 ? nlohmann::json(static_cast<double>(f.bending_dominated) /
                                        static_cast<double>(f.breaks))
                       : nlohmann::json(nullptr);
      b["definition"] =
          "bending-dominated: a tension break whose bending stress |Ms| Rb / I exceeds the "
          "axial stress Fn / A";
    }
    if (std::isfinite(f.median_distance_from_axis)) {
      b["median_distance_from_axis_m"] = f.median_distance_from_axis;
    }
    j["failure"] = b;
  }
  if (a.breaking) {
    const BreakingLengths& b = *a.breaking;
    nlohmann::json bl;
    bl["definition"] =
        "a breaking event is a bond break that frees a piece of at least min_piece particles from "
        "the intact sheet (the part with more than half of the particles); its crack is every "
        "broken bond between the piece and the sheet by then; its breaking length is the largest "
        "distance along the drive from the structure's waterline surface to a break of the crack "
        "in front of the structure (docs/models.md)";
    bl["min_piece"] = b.min_piece;
    bl["events"] = b.events.size();
    bl["events_with_length"] = b.lengths.size();
    bl["smaller_pieces"] = b.small_pieces;
    bl["file"] = "breaking.csv";
    const auto num = [](double v) {
      return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    bl["median_m"] = num(b.median);
    bl["mean_m"] = num(summarize_sample(b.lengths).mean);
    bl["p10_m"] = num(quantile(b.lengths, 0.1));
    bl["p25_m"] = num(quantile(b.lengths, 0.25));
    bl["p75_m"] = num(quantile(b.lengths, 0.75));
    bl["p90_m"] = num(quantile(b.lengths, 0.9));
    bl["sheet_characteristic_length_m"] = a.sheet_characteristic_length
                                              ? nlohmann::json(*a.sheet_characteristic_length)
                                              : nlohmann::json(nullptr);
    bl["ice_characteristic_length_m"] = num(a.ice_characteristic_length);
    if (a.sheet_characteristic_length) {
      bl["median_over_sheet_characteristic_length"] =
          num(b.median / *a.sheet_characteristic_length);
    }
    bl["median_over_ice_characteristic_length"] = num(b.median / a.ice_characteristic_length);
    j["breaking_length"] = bl;
  } else if (!a.breaking_note.empty()) {
    j["breaking_length"] = {{"note", a.breaking_note}};
  }
  return j;
}

void write_load_analysis(const std::string& dir, const LoadAnalysis& a, const Scenario& s) {
  const fs::path out = dir;
  // every file through the atomic writer: a run stopped while they are written leaves the
  // previous complete file or none, never a part of one
  fmt::memory_buffer b;
  const auto write = [&](const char* name) {
    write_file_atomic(out / name, std::string_view(b.data(), b.size()));
    b.clear();
  };
  const auto add = [&b]<class... T>(fmt::format_string<T...> f, T&&... args) {
    fmt::format_to(std::back_inserter(b), f, std::forward<T>(args)...);
  };
  add("time_s,force_N,interval_s\n");
  for (std::size_t k = 0; k < a.peaks.size(); ++k) {
    if (k == 0) {
      add("{:.6f},{:.7g},\n", a.peaks[k].time, a.peaks[k].force);
    } else {
      add("{:.6f},{:.7g},{:.6f}\n", a.peaks[k].time, a.peaks[k].force,
          a.peaks[k].time - a.peaks[k - 1].time);
    }
  }
  write("peaks.csv");
  add("time_s,ice_load_N,filtered_N\n");
  for (std::size_t k = 0; k < a.time.size(); ++k) {
    add("{:.6f},{:.7g},{:.7g}\n", a.time[k], a.load[k], a.filtered[k]);
  }
  write("load.csv");
  add("frequency_Hz,psd_N2_per_Hz\n");
  for (std::size_t k = 0; k < a.spectrum.frequency.size(); ++k) {
    add("{:.6g},{:.7g}\n", a.spectrum.frequency[k], a.spectrum.density[k]);
  }
  write("psd.csv");
  if (a.breaking) {
    add("time_s,piece_particles,crack_bonds,crack_bonds_in_front,breaking_length_m\n");
    for (const BreakingEvent& e : a.breaking->events) {
      add("{:.6f},{},{},{},{}\n", e.time, e.piece, e.crack, e.in_front,
          std::isfinite(e.length) ? fmt::format("{:.6g}", e.length) : std::string());
    }
    write("breaking.csv");
  }
  const nlohmann::json j = load_analysis_json(a, s);
  write_text_atomic(out / "analysis.json", j.dump(2) + "\n");

  // the headline figures join the run's summary
  nlohmann::json summary = nlohmann::json::object();
  if (std::ifstream in(out / "summary.json"); in) {
    try {
      summary = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception&) {
      summary = nlohmann::json::object();
    }
  }
  for (const char* key : {"max_force_N", "mean_peak_force_N", "peak_force_std_N", "peak_count",
                          "median_peak_interval_s", "dominant_frequency_Hz", "iso19906_ralston_N",
                          "iso19906_croasdale_N"}) {
    summary[key] = j[key];
  }
  if (j.contains("breaking_length") && j["breaking_length"].contains("median_m")) {
    summary["median_breaking_length_m"] = j["breaking_length"]["median_m"];
  }
  if (j.contains("failure") && j["failure"].contains("bending_failure_fraction")) {
    summary["bending_failure_fraction"] = j["failure"]["bending_failure_fraction"];
  }
  summary["analysis"] = "analysis.json";
  write_text_atomic(out / "summary.json", summary.dump(2) + "\n");
}

namespace {

// A TOML basic string holding s.
std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

}  // namespace

Scenario folder_analysis_scenario(const std::string& dir, const std::vector<Override>& overrides,
                                  const std::string& reference, const std::string& dir_key) {
  const std::filesystem::path resolved = std::filesystem::path(dir) / "scenario.resolved.toml";
  if (!std::filesystem::exists(resolved)) {
    throw InputError("", 0, dir_key,
                     fmt::format("'{}' holds no run (no {})", dir, resolved.filename().string()));
  }
  std::vector<Override> all;
  for (const Override& ov : overrides) {
    if (ov.key.rfind("analysis.", 0) != 0) {
      throw InputError("--set " + ov.key + "=" + ov.value, 0, ov.key,
                       "icedem analyze changes only analysis.* keys (the run is done)");
    }
    all.push_back(ov);
  }
  if (!reference.empty()) {
    all.push_back({"analysis.reference",
                   toml_string(std::filesystem::absolute(reference).lexically_normal().string())});
  }
  Scenario s = load_scenario(resolved.string(), all);
  if (s.kind != ScenarioKind::ice_structure) {
    throw InputError("", 0, dir_key,
                     fmt::format("'{}' holds a three-point bending test (its results are in "
                                 "bending.json); icedem analyze reads ice-load records",
                                 dir));
  }
  return s;
}

}  // namespace icedem
