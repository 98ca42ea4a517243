// Builds the simulation a scenario describes: the floating, bonded ice sheet with its edge
// conditions, the water, and the structures at their start positions.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "icedem/calibration/bending.hpp"
#include "icedem/engine/simulation.hpp"
#include "icedem/engine/timestep.hpp"
#include "icedem/generate/sheet.hpp"
#include "icedem/scenario/scenario.hpp"

namespace icedem {

struct Model {
  std::unique_ptr<Simulation> sim;
  SheetInfo sheet;
  // per structure: unit vector of its motion relative to the ice; the ice load is the force on
  // the structure against it, -F . drive [N]
  std::vector<Vec3> drive;
  std::size_t pushed = 0;           // particles of the pushing edge (boundary.push_velocity > 0)
  double modelled_thickness = 0.0;  // layers x particle diameter [m]
  TimeStepEstimate time_step;       // the automatic choice (used unless run.time_step is set)
  // the sheet's plate rigidity per unit width by the lattice theory, or measured for one random
  // layer (lattice_plate_rigidity) [N m], and its characteristic length (D_p / (rho_w g))^(1/4)
  // [m]; unset where neither is at hand
  std::optional<double> plate_rigidity, characteristic_length;
};

// The model is prepared (Simulation::prepare) with its time step set. The same scenario always
// gives the same model. `threads` < 0 keeps run.threads. Geometry that
// cannot be built (e.g. a mesh that fails to load) and a set time step above the stability limit
// (unless allowed) throw InputError naming the key.
Model build_model(const Scenario& s, int threads = -1);

// One line per shifted structure, each starting with `prefix`: "cone starts shifted across the
// drive by (0, 0.0031, 0) m (structure.lateral_scatter = 0.016 m, seed 3)"; "" if none is.
std::string structure_shift_note(const Scenario& s, std::string_view prefix);

// "note: the sheet is N layer(s) of D m particles, ..." when the modelled thickness (whole layers)
// differs from ice.thickness by more than 1 %; "" otherwise.
std::string thickness_note(const Model& m, const Scenario& s);

// The bond strength scatter a scenario describes (bond.strength_distribution and run.seed).
StrengthScatter strength_scatter(const Scenario& s);

// "constant" or e.g. "weibull (m = 5)": the distribution of the bond strengths and its parameter.
std::string strength_distribution_text(const Scenario& s);

// "# bond strengths: ..." for `icedem check`: the distribution and the realised mean, min and max
// of the drawn tensile and shear strengths.
std::string strength_note(const Scenario& s, const BondStore& bonds);

// The three-point bending test a scenario of kind three_point_bending describes.
BendingSpec bending_spec(const Scenario& s, int threads = -1);

}  // namespace icedem
