// Scenario files: a TOML description of one run (ice sheet, bonds, contacts, water, structures,
// boundaries, run control and output), read with validation into plain values in SI units.
//
// Every key, its unit and its default are listed in docs/scenario-format.md. Numbers are SI;
// a string "value unit" (e.g. "32 mm", "60.6 kPa") is accepted where a unit applies. Bad input
// throws InputError naming the file, the line and the key.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "icedem/build/sheet.hpp"
#include "icedem/core/vec3.hpp"
#include "icedem/io/input_error.hpp"

namespace icedem {

enum class ScenarioKind : std::uint8_t {
  ice_structure,        // a level-ice sheet driven against structures (the default)
  three_point_bending,  // a virtual three-point bending test of a bonded beam ([bending])
};

struct IceScenario {
  double length = 0.0;             // along x, the drive direction [m]
  double width = 0.0;              // along y [m]
  double thickness = 0.0;          // h [m]
  double particle_diameter = 0.0;  // D [m]
  double density = 920.0;          // [kg/m^3]
  Packing packing = Packing::square;
  double size_dispersion = 0.0;  // [-]
  double position_jitter = 0.0;  // [-]
  // sigma_f of the ice: the bond strength is derived from it by the calibration fit [Pa]
  std::optional<double> flexural_strength;
  std::string calibration;  // fit.json of a sweep for that derivation; "": the built-in fit
};

// The three-point bending test: the [ice] section is the specimen (length along the span).
struct BendingScenario {
  double span = 0.0;                   // between the supports [m]; default 6 x thickness
  double support_diameter = 0.0;       // [m]; default the thickness
  double platen_diameter = 0.0;        // [m]; default the thickness
  double platen_speed = 0.0;           // [m/s]; 0: automatic (quasi_static_periods)
  double quasi_static_periods = 20.0;  // first-mode periods to the estimated failure [-]
  double stop_fraction = 0.3;          // stop once the force falls below this x its peak [-]
  double max_deflection = 0.0;         // [m]; 0: the modelled thickness
};

// How the bond strength was derived from ice.flexural_strength (Eq. 6 of the paper).
struct BondDerivation {
  double flexural_strength = 0.0;        // sigma_f of the ice [Pa]
  double diameter_ratio = 0.0;           // D / h [-]
  double fitted_strength = 0.0;          // the fit's sigma_f at that ratio [Pa]
  double reference_bond_strength = 0.0;  // the sweep's bond strength sigma_b0 [Pa]
  std::string fit;                       // where the fit came from
};

struct BondScenario {
  double tensile_strength = 0.0;          // [Pa]
  double shear_strength = 0.0;            // [Pa]
  double normal_stiffness = 0.0;          // Kn [N/m]
  double shear_stiffness = 0.0;           // Ks [N/m]
  double radius_multiplier = 1.0;         // lambda [-]
  double damping_ratio = 0.2;             // bond dashpot [-]
  double gap_tolerance = 0.0;             // pairs closer than this are bonded [m]
  std::optional<BondDerivation> derived;  // set when the strength came from ice.flexural_strength
};

struct ContactScenario {
  double normal_stiffness = 0.0;  // [N/m]
  double shear_stiffness = 0.0;   // [N/m]
  double friction = 0.0;          // [-]
  double restitution = 0.0;       // [-]
};

struct WaterScenario {
  bool enabled = true;
  double density = 1000.0;        // [kg/m^3]
  double level = 0.0;             // [m]
  double drag = 0.4;              // [-]
  double rotational_drag = 0.01;  // [-]
  double added_mass = 0.0;        // added-mass coefficient Ca [-]
  Vec3 current;                   // [m/s]
};

enum class StructureKind : std::uint8_t { cone, cylinder, plane, mesh };

struct StructureScenario {
  std::string name;
  std::string key_prefix;  // "structure" or "structure.NAME": how its keys are addressed
  StructureKind kind = StructureKind::cone;
  Vec3 position;    // start position of the local origin [m]
  double velocity;  // prescribed speed along `direction` [m/s]
  Vec3 direction;   // unit vector of the motion
  // cone
  double waterline_diameter = 0.0, cone_angle_deg = 0.0, top_diameter = 0.0, height = 0.0;
  // cylinder (diameter, bottom and top elevation)
  double diameter = 0.0, bottom_elevation = 0.0, top_elevation = 0.0;
  // plane (normal; `position` is a point on it)
  Vec3 normal;
  // mesh
  std::string file;  // STL path as resolved (relative to the scenario file's folder)
  double scale = 1.0;
};

enum class EdgeBoundary : std::uint8_t { free, roller, held };

struct BoundaryScenario {
  EdgeBoundary x_min = EdgeBoundary::free, x_max = EdgeBoundary::roller;
  EdgeBoundary y_min = EdgeBoundary::roller, y_max = EdgeBoundary::roller;
  double push_velocity = 0.0;  // the x_max edge pushes the ice towards -x at this speed [m/s]
};

struct RunScenario {
  double duration = 0.0;          // simulated time [s]
  double time_step = 0.0;         // [s]; 0: automatic
  double time_step_safety = 0.5;  // fraction of the critical step used by "auto" [-]
  std::uint64_t seed = 1;
  int threads = 0;                        // 0: all cores
  double gravity = 9.81;                  // [m/s^2]
  bool allow_unstable_time_step = false;  // run a set time_step above the stability limit
};

struct OutputScenario {
  double force_interval = 1e-3;      // [s]
  double snapshot_interval = 0.1;    // [s]; 0: none
  double checkpoint_interval = 0.1;  // simulated time between checkpoints [s]; 0: none
  double progress_interval = 2.0;    // wall-clock time between progress lines [s]
};

// How `icedem analyze` (run at the end of `icedem run`) treats the ice-load record.
struct AnalysisScenario {
  std::string structure;            // whose load is analysed; "": the first structure
  double start_time = 0.0;          // the record before it is left out [s]
  double lowpass_frequency = 10.0;  // zero-phase low-pass before peak selection [Hz]; 0: none
  double rayleigh_fraction = 0.5;   // [-]
  double floor_fraction = 0.2;      // peaks below this fraction of the record maximum are dropped
  double psd_segment = 10.0;        // Welch segment length [s]
  std::optional<double> flexural_strength;  // sigma_f of the ice, for the ISO 19906 loads [Pa]
  double elastic_modulus = 60e6;            // E of the ice, for Croasdale's formula [Pa]
  double poisson_ratio = 0.3;               // for Croasdale's formula [-]
  std::string reference;  // a measured record's figures (TOML), as resolved; "": none
};

struct Scenario {
  std::string file;    // the scenario file as given
  std::string source;  // the file the scenario came from first (provenance.scenario, or file)
  std::string title;
  ScenarioKind kind = ScenarioKind::ice_structure;
  IceScenario ice;
  BendingScenario bending;
  BondScenario bond;
  ContactScenario contact;
  ContactScenario wall_contact;
  WaterScenario water;
  std::vector<StructureScenario> structures;
  BoundaryScenario boundary;
  RunScenario run;
  OutputScenario output;
  AnalysisScenario analysis;
  // where each value came from, for errors found later (e.g. while building the model)
  std::map<std::string, std::string> set_by;  // key -> "KEY=VALUE" of its --set
  std::map<std::string, int> line_of;         // key -> its line in `file`
  // An error about `key`, naming its --set or its file and line.
  [[nodiscard]] InputError error(const std::string& key, const std::string& what) const;
};

// One command-line override "KEY=VALUE" (VALUE is read as a TOML value; a bare word is a string).
struct Override {
  std::string key, value;
};
Override parse_override(const std::string& text);  // throws InputError for a malformed one

// Reads, overrides and validates a scenario. Throws InputError.
Scenario load_scenario(const std::string& file, const std::vector<Override>& overrides = {});
Scenario parse_scenario(const std::string& text, const std::string& file,
                        const std::vector<Override>& overrides = {});

// The scenario with every value actually used, as TOML that load_scenario reads back to the same
// values (version and seed recorded in a [provenance] table, ignored on reading).
std::string resolved_toml(const Scenario& s, const std::string& version);

// A command-line value with an optional unit ("60.6 kPa", "1.5e5"): a stress [Pa], positive.
// Throws InputError naming the option.
double parse_stress_option(const std::string& option, const std::string& text);

// Every key a scenario may contain, "section.key" (structure keys as "structure.KEY").
const std::vector<std::string>& scenario_keys();

}  // namespace icedem
