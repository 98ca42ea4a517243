// Virtual three-point bending test (physics-notes section 6): a bonded-particle beam built by the
// sheet generator rests on two roller supports (frictionless rods across the beam) and is loaded
// at mid-span by a rigid loading platen (a rod) moving down at a quasi-static rate. The test
// records force against platen displacement and beam deflection, stops after failure and reports
// the peak force, the flexural strength sigma_f = 3 F S / (2 b h^2), the elastic slope and the
// effective Young's modulus, beside the lattice's beam theory.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "icedem/engine/simulation.hpp"
#include "icedem/generate/sheet.hpp"
#include "icedem/models/strength_scatter.hpp"

namespace icedem {

// Beam theory of a square-packed bonded beam of `layers` layers and `rows` rows of particles of
// diameter d on span S, loaded at mid-span (an odd number of columns, one under the load).
//  Axial stiffness per bond: Kn in tension, Kn + Kc in compression (the contact spring acting in
//  parallel with the bond once the pair overlaps), so the neutral axis moves towards the
//  compressed side. EI = rows d sum_k K_k (z_k - z0)^2 + layers rows k_b d, with the bond's
//  bending stiffness k_b = Kn Rb^2 / 4. Shear: the shear flow of the layers' axial forces
//  (Euler-Bernoulli), carried by the vertical bonds between layers and, through each particle's
//  moment balance, by the horizontal bonds; kappa G A = V^2 d / (2 U) from the complementary
//  energy U per column of that distribution (one layer: kappa G A = rows Ks d; many layers: the
//  continuum (5/6) G A with G = Ks / (2 d)). Slope: 1 / (S^3 / (48 EI) + S / (4 kappa G A)).
//  First failure: the bottom bond beside the loaded column, at M = F (S - d) / 4, or the bond
//  whose shear stress reaches tau_c first.
struct LatticeBeamTheory {
  double neutral_axis = 0.0;          // height of the neutral axis above the bottom layer [m]
  double flexural_rigidity = 0.0;     // EI [N m^2]
  double shear_rigidity = 0.0;        // kappa G A [N]
  double slope_bending = 0.0;         // 48 EI / S^3 [N/m]
  double slope = 0.0;                 // with the shear term [N/m]
  double first_break_force = 0.0;     // centre load at which the first bond fails [N]
  double first_break_strength = 0.0;  // 3 F S / (2 b h^2) at that load, b = rows d, h = layers d
  bool first_break_in_tension = true;
};

LatticeBeamTheory lattice_beam_theory(int layers, int rows, double diameter, double span,
                                      const ParallelBondLaw& bond, double contact_kn,
                                      double radius_multiplier);

// Plate bending rigidity per unit width [N m] of a sheet of `layers` layers of particles of
// diameter d. Square packing, bending along the rows: the beam theory's EI above for one row,
// divided by D (k_b = Kn Rb^2 / 4 for one layer). Hexagonal packing, one layer: the isotropic
// (2 / sqrt 3)(9/8 k_b + 3/8 k_t), k_t = Ks Rb^2 / 2 (docs/models.md). Random packing, one layer
// of size dispersion 0 to 0.2 or two layers of 0.2, with the measurement's stiffness ratios (bond
// Ks = Kn / 10, contact Kn = bond Kn, radius multiplier 1): no theory, but measured
// (random_over_square_rigidity times the square lattice's rigidity of as many layers).
// Otherwise nullopt.
std::optional<double> lattice_plate_rigidity(Packing packing, int layers, double size_dispersion,
                                             double d, const ParallelBondLaw& bond,
                                             double contact_kn, double radius_multiplier);

// The bending rigidity of beams cut from random sheets over that of square beams of the same
// bonds and layers, measured by tools/isotropy.py (docs/models.md, "Isotropy"; Table 2's
// stiffnesses, h = 32.03 mm): one layer (15 seeds at each of 0, 45 and 90 degrees) at size
// dispersion 0 and 0.2 and linear between, nullopt outside [0, 0.2]; two layers of D = h / 2
// (8 seeds at each angle) at size dispersion 0.2 only; nullopt for other layer counts. Both
// rigidities are linear in the stiffnesses and the same function of D, so the ratio carries to
// other bonds and diameters with Table 2's stiffness ratios.
std::optional<double> random_over_square_rigidity(double size_dispersion, int layers = 1);

// A beam sawn from a sheet: a sheet of beam's packing (and seed) large enough for the beam's
// rectangle (beam.length x beam.width, centred on the origin) in any orientation is made and
// bonded, turned so that its x axis lies at -orientation_deg from the beam's, and the particles
// whose centres lie in the rectangle are put into the empty stores ps and bonds with the bonds
// between them (bonds cut by the saw are left out). Returns the beam's sheet description (no
// lattice rows or columns; lo and hi the rectangle shrunk by D/2).
SheetInfo cut_specimen(const SheetSpec& beam, double orientation_deg, double gap_tolerance,
                       double radius_multiplier, ParticleStore& ps, BondStore& bonds);

struct BendingSpec {
  SheetSpec beam;     // length along x (the span), width along y, thickness; centred by the test
  double span = 0.0;  // S, between the supports' axes [m]
  double support_diameter = 0.0;  // [m]
  double platen_diameter = 0.0;   // [m]
  double platen_speed = 0.0;      // [m/s]; 0: automatic, from quasi_static_periods
  // automatic speed: the estimated failure deflection is reached after this many periods of the
  // beam's first bending mode
  double quasi_static_periods = 20.0;
  double stop_fraction = 0.3;   // after the peak, stop once the force falls below this x peak
  double max_deflection = 0.0;  // stop when the platen has moved this far [m]; 0: the thickness
  double max_time = 0.0;        // stop at this simulated time [s]; 0: no limit
  SimulationParams sim;         // bond and contact laws, gravity, threads (no water)
  LinearContactLaw support_contact;  // supports and platen
  double gap_tolerance = 0.0;        // bonds between pairs closer than this [m]
  double radius_multiplier = 1.0;    // lambda [-]
  StrengthScatter strength_scatter;  // per-bond strength factors (default: all 1)
  // cut: the beam is sawn from a larger sheet of the same packing, its axis at orientation_deg
  // from the sheet's x axis: it holds the particles (with their bonds) whose centres lie in the
  // beam's rectangle, length x width. Otherwise the generator makes the beam itself, along x.
  bool cut = false;
  double orientation_deg = 0.0;  // [deg], cut only
  // kinematic: no rods; the particles whose centres lie within D/2 of mid-span move down at the
  // platen's speed and those over the supports are held vertically (free to rotate and to slide
  // along the beam), the load being what their bonds and contacts resist. With a size
  // dispersion the rods would touch only the largest spheres (a point load on one grain); this
  // loads the whole section as a platen on a milled face does.
  bool kinematic = false;
  // four-point bending (kinematic only): the load is shared by the particles within D/2 of
  // x = +-inner_span / 2 (the inner span between the two loading lines), so that the moment is
  // constant between them, where no particle is held: only the column nearest mid-span is held
  // along the beam (against a rigid drift). sigma_f = 3 F (S - S_i) / (2 b h^2). 0: three-point
  double inner_span = 0.0;  // [m]
  double time_step = 0.0;   // [s]; 0: automatic
  double time_step_safety = 0.5;
  bool allow_unstable_time_step = false;  // a set time step above the stability limit
  double sample_interval = 0.0;           // [s]; 0: the estimated time to failure / 1000
};

struct BendingSample {
  double time = 0.0;         // [s]
  double platen = 0.0;       // platen displacement, down positive [m]
  double deflection = 0.0;   // mid-span deflection of the beam relative to its supports [m]
  double force = 0.0;        // load on the platen [N]
  double reactions = 0.0;    // sum of the supports' loads [N]
  std::uint64_t broken = 0;  // bonds broken so far
};

struct BendingResult {
  int layers = 0, rows = 0, columns = 0;
  std::size_t particles = 0, bonds = 0, broken = 0;
  double area_fraction = 0.0, coordination = 0.0;  // of the beam's layers (see SheetStats)
  double width = 0.0, thickness = 0.0;  // modelled section b = rows x row pitch, h = layers x D
  double dt = 0.0, speed = 0.0, time = 0.0;
  std::uint64_t steps = 0;
  double period = 0.0;  // estimated period of the first bending mode [s]
  double peak_force = 0.0, platen_at_peak = 0.0, deflection_at_peak = 0.0, time_at_peak = 0.0;
  double flexural_strength = 0.0;  // 3 F_peak S / (2 b h^2) [Pa]
  double first_break_force = 0.0;  // load just before the first bond broke [N] (NaN: none broke)
  double slope = 0.0;              // elastic slope, force against beam deflection [N/m] (NaN: none)
  double platen_slope = 0.0;       // elastic slope, force against platen displacement [N/m]
  double apparent_modulus = 0.0;   // slope S^3 / (48 I), I = b h^3 / 12 (as a laboratory reports)
  double reaction_balance = 0.0;   // (supports - platen) / platen at the peak (quasi-static: ~0)
  bool failed = false;             // the force fell below stop_fraction of its peak
  std::string stop_reason;
  bool theory_available = false;  // square packing
  LatticeBeamTheory theory;
};

class BendingTest {
 public:
  explicit BendingTest(const BendingSpec& spec);  // throws std::invalid_argument for a bad spec

  [[nodiscard]] Simulation& sim() { return sim_; }
  [[nodiscard]] const Simulation& sim() const { return sim_; }
  [[nodiscard]] bool done() const { return done_; }
  // Runs to the next sample (or the stop) and records it.
  void advance();
  [[nodiscard]] const std::vector<BendingSample>& samples() const { return samples_; }
  [[nodiscard]] double estimated_failure_time() const { return t_fail_; }
  [[nodiscard]] BendingResult result() const;

 private:
  [[nodiscard]] double mean_z_displacement(const std::vector<std::uint32_t>& set) const;
  void record();

  BendingSpec spec_;
  Simulation sim_;
  SheetInfo info_;
  double h_ = 0.0, b_ = 0.0;   // modelled thickness and width
  double platen_start_ = 0.0;  // the platen rod's axis at the start [m] (rods only)
  double speed_ = 0.0, period_ = 0.0, t_fail_ = 0.0, interval_ = 0.0, max_deflection_ = 0.0;
  std::uint64_t steps_per_sample_ = 1;
  std::vector<std::uint32_t> mid_, supports_;  // particles of the mid-span and support sections
  std::vector<BendingSample> samples_;
  std::size_t peak_ = 0;
  bool done_ = false;
  std::string stop_reason_;
  LatticeBeamTheory theory_;
  bool square_ = true;
  bool rows_known_ = true;  // a lattice beam made along its rows: the rows of info_ are the beam's
};

}  // namespace icedem
