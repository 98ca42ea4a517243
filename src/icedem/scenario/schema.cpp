// The schema table (see schema.hpp), first part: the top level, the sheet, the bending test,
// contacts, bonds and water. Defaults are stated here and in schema_run.cpp only.
#include "icedem/scenario/schema.hpp"

namespace icedem::scenario_detail {

// The keys of the sheet and its bonds and contacts, and of the water.
std::vector<Key> sheet_keys() {
  using V = BendingVariant;
  const auto thickness = [](const Target& t) -> std::optional<Value> { return t.s->ice.thickness; };
  return {
      // top level
      {.name = "title",
       .def = constant(std::string()),
       .doc = "free text, copied to the summary",
       .to = top(&Scenario::title),
       .write = Key::unless_default},
      {.name = "kind",
       .def = constant(std::string("ice_structure")),
       .doc = "`\"ice_structure\"`: a level-ice sheet driven against structures; "
              "`\"three_point_bending\"`: a virtual three-point bending test of a bonded beam "
              "(see [the bending test](#three-point-bending-scenarios))",
       .to = top(&Scenario::kind),
       .write = Key::unless_default},
      // [ice]
      {.name = "ice.length",
       .dim = Dim::length,
       .def = required(),
       .range = positive,
       .doc = "extent along x (the drive direction)",
       .to = in(&Scenario::ice, &IceScenario::length),
       .bending = V{constant(0.0, "`bending.span` + `ice.thickness`"), non_negative,
                    "the specimen's length along the span"}},
      {.name = "ice.width",
       .dim = Dim::length,
       .def = required(),
       .range = positive,
       .doc = "extent along y",
       .to = in(&Scenario::ice, &IceScenario::width)},
      {.name = "ice.thickness",
       .dim = Dim::length,
       .def = required(),
       .range = positive,
       .doc = "ice thickness h; the sheet has round(h/D) layers (at least one)",
       .to = in(&Scenario::ice, &IceScenario::thickness)},
      {.name = "ice.particle_diameter",
       .dim = Dim::length,
       .def = required(),
       .range = positive,
       .doc = "particle diameter D (at most 1.5 h); the sheet may hold at most 5e7 particles",
       .to = in(&Scenario::ice, &IceScenario::particle_diameter)},
      {.name = "ice.density",
       .dim = Dim::density,
       .def = constant(920.0),
       .range = positive,
       .doc = "density of the particles",
       .to = in(&Scenario::ice, &IceScenario::density),
       .paper = true},
      {.name = "ice.packing",
       .def = constant(std::string("square")),
       .doc = "in-plane packing: `\"square\"`, `\"hexagonal\"` (rows D sqrt(3)/2 apart, every "
              "other row shifted by D/2) or `\"random\"` (a dense isotropic random layer made "
              "from `run.seed`, the same in every layer, bonded along its regular "
              "triangulation; at least 2 D long and wide; see docs/models.md)",
       .to = in(&Scenario::ice, &IceScenario::packing)},
      {.name = "ice.mass_model",
       .def = constant(std::string("sphere")),
       .doc = "`\"sphere\"`: each particle is a sphere of `ice.density` (a one-layer sheet of "
              "D = h weighs 52 % (square) or 60 % (hexagonal) of solid ice and floats deeper); "
              "`\"solid\"`: each particle stands for its cell of the sheet times the layer "
              "thickness, a prism that weighs and floats as solid ice (buoyancy linear in the "
              "immersion; contacts stay those of the spheres; see docs/models.md)",
       .to = in(&Scenario::ice, &IceScenario::mass_model),
       .read_by = sheet_runs,
       .write = Key::unless_default},
      {.name = "ice.size_dispersion",
       .def = constant(0.0),
       .range = half_open(0.0, 0.5),
       .doc = "s: each radius is D/2 (1 + s u), u uniform in [-1, 1]",
       .to = in(&Scenario::ice, &IceScenario::size_dispersion)},
      {.name = "ice.position_jitter",
       .def = constant(0.0),
       .range = half_open(0.0, 0.25),
       .doc = "j: each centre moves in x and y by j D u, u uniform in [-1, 1]",
       .to = in(&Scenario::ice, &IceScenario::position_jitter)},
      {.name = "ice.cantilever_length",
       .dim = Dim::length,
       .def = constant(0.0),
       .range = non_negative,
       .doc = "L: an in-situ cantilever beam of this length and `cantilever_width` along x from "
              "the x_min edge: the particles whose centres lie at x < L outside the beam's "
              "width are left out, so the beam stands out of the sheet into open water with "
              "its root attached (as a beam sawn on three sides, its flanks cut away); 0: "
              "none. Less than `ice.length` (`scenarios/benchmarks/`, docs/models.md)",
       .to = in(&Scenario::ice, &IceScenario::cantilever_length),
       .read_by = sheet_runs,
       .write = Key::unless_default},
      {.name = "ice.cantilever_width",
       .dim = Dim::length,
       .def = constant(0.0),
       .range = non_negative,
       .doc = "b: the cantilever beam's width, centred on y = 0; required (and less than "
              "`ice.width`) with `cantilever_length`",
       .to = in(&Scenario::ice, &IceScenario::cantilever_width),
       .read_by = sheet_runs,
       .write = Key::unless_default},
      {.name = "ice.flexural_strength",
       .dim = Dim::pressure,
       .def = none(),
       .range = positive,
       .doc = "sigma_f of the ice: the bond strength is derived from it (then give no "
              "`bond.strength`), sigma_b = sigma_b0 / sigma_f,fit(D/h) x sigma_f (the paper's "
              "Eq. 6 with the calibration fit, see docs/models.md); D/h must lie in the fit's "
              "range. The derivation is recorded in `[provenance]` of the resolved file; "
              "`analysis.flexural_strength` defaults to it",
       .to = in(&Scenario::ice, &IceScenario::flexural_strength),
       .read_by = sheet_runs,
       .write = Key::never},  // written instead: the bond strengths derived from it
      {.name = "ice.calibration",
       .def = constant(std::string()),
       .doc = "a `fit.json` written by `icedem calibrate sweep` (relative to the scenario file) "
              "for `ice.flexural_strength` (an error without it), or `\"built-in:FILE\"`, a fit "
              "built into icedem named by its file in `data/calibration/` (e.g. "
              "`\"built-in:fit-random-weibull5-cantilever.json\"`, the in-situ cantilevers' fit "
              "of the faithful sheet); `\"\"`: the fit built into "
              "icedem for the sheet (`data/calibration/`: square packing, the default sweep; "
              "hexagonal; random with size dispersion 0.2, identical or Weibull (m = 5) bond "
              "strengths). The fit must have been made for the sheet's packing, size dispersion "
              "and bond-strength scatter; tensile and shear strength are both set to the derived "
              "value",
       .to = in(&Scenario::ice, &IceScenario::calibration),
       .read_by = sheet_runs,
       .write = Key::never},  // written instead: the bond strengths derived with it
      // [bending]
      {.name = "bending.span",
       .dim = Dim::length,
       .def =
           rule("6 x `ice.thickness`",
                [](const Target& t) -> std::optional<Value> { return 6.0 * t.s->ice.thickness; }),
       .range = positive,
       .doc = "S, between the supports' axes",
       .to = in(&Scenario::bending, &BendingScenario::span),
       .read_by = bending_tests},
      {.name = "bending.support_diameter",
       .dim = Dim::length,
       .def = rule("`ice.thickness`", thickness),
       .range = positive,
       .doc = "diameter of the roller supports",
       .to = in(&Scenario::bending, &BendingScenario::support_diameter),
       .read_by = bending_tests},
      {.name = "bending.platen_diameter",
       .dim = Dim::length,
       .def = rule("`ice.thickness`", thickness),
       .range = positive,
       .doc = "diameter of the loading platen (a rod)",
       .to = in(&Scenario::bending, &BendingScenario::platen_diameter),
       .read_by = bending_tests},
      {.name = "bending.platen_speed",
       .dim = Dim::velocity,
       .def = constant(0.0),
       .range = positive,
       .doc = "platen speed; `\"auto\"`: the failure deflection expected from the lattice's beam "
              "theory is reached after `quasi_static_periods` periods of the beam's first bending "
              "mode (the platen accelerates over the first half period)",
       .to = in(&Scenario::bending, &BendingScenario::platen_speed),
       .read_by = bending_tests,
       .auto_word = true},
      {.name = "bending.quasi_static_periods",
       .def = constant(20.0),
       .range = closed(1.0, 1e4),
       .doc = "halving the rate changes sigma_f by well under 1 % (tests/physics/test_bending.cpp)",
       .to = in(&Scenario::bending, &BendingScenario::quasi_static_periods),
       .read_by = bending_tests},
      {.name = "bending.stop_fraction",
       .def = constant(0.3),
       .range = open_open(0.0, 1.0),
       .doc = "the test stops once the force has fallen below this fraction of its peak",
       .to = in(&Scenario::bending, &BendingScenario::stop_fraction),
       .read_by = bending_tests},
      {.name = "bending.max_deflection",
       .dim = Dim::length,
       .def = constant(0.0, "the modelled thickness"),
       .range = non_negative,
       .doc = "the test stops when the platen has moved this far",
       .to = in(&Scenario::bending, &BendingScenario::max_deflection),
       .read_by = bending_tests},
      {.name = "bending.cut",
       .def = constant(false),
       .doc = "saw the beam from a larger sheet of the same packing and seed (the particles whose "
              "centres lie in its rectangle, with their bonds), as a specimen is cut from an ice "
              "sheet; `false`: the generator makes the beam along its own rows",
       .to = in(&Scenario::bending, &BendingScenario::cut),
       .read_by = bending_tests,
       .write = Key::unless_default},
      {.name = "bending.orientation_deg",
       .dim = Dim::angle,
       .def = constant(0.0),
       .range = closed(-180.0, 180.0),
       .doc = "angle of a cut beam's axis from the sheet's x axis (the lattice rows of square and "
              "hexagonal packing run along x); measures the sheet's anisotropy",
       .to = in(&Scenario::bending, &BendingScenario::orientation_deg),
       .read_by = bending_tests,
       .write = Key::unless_default},
      {.name = "bending.kinematic",
       .def = constant(false),
       .doc = "load the beam through its particles, not rods: those within D/2 of mid-span move "
              "down at the platen speed, those over the supports are held vertically (the load "
              "is what they resist). With `ice.size_dispersion` the rods touch only the largest "
              "spheres of a layer; this loads the whole section, as a platen on a milled face",
       .to = in(&Scenario::bending, &BendingScenario::kinematic),
       .read_by = bending_tests,
       .write = Key::unless_default},
      {.name = "bending.inner_span",
       .dim = Dim::length,
       .def = constant(0.0),
       .range = non_negative,
       .doc = "S_i: four-point bending (with `bending.kinematic`): the particles within D/2 of "
              "x = +-S_i/2 move down, so that the moment is constant between them, where nothing "
              "is held but the column nearest mid-span (along the beam); sigma_f = 3 F (S - S_i) "
              "/ (2 b h^2), F the total load; at most S - 2 D. 0: three-point",
       .to = in(&Scenario::bending, &BendingScenario::inner_span),
       .read_by = bending_tests,
       .write = Key::unless_default},
      // [contact]
      {.name = "contact.normal_stiffness",
       .dim = Dim::stiffness,
       .def = constant(2.5e6),
       .range = positive,
       .doc = "Kn",
       .to = in(&Scenario::contact, &ContactScenario::normal_stiffness),
       .paper = true},
      {.name = "contact.shear_stiffness",
       .dim = Dim::stiffness,
       .def = constant(2.5e5),
       .range = non_negative,
       .doc = "Ks",
       .to = in(&Scenario::contact, &ContactScenario::shear_stiffness),
       .paper = true},
      {.name = "contact.friction",
       .def = constant(0.2),
       .range = closed(0.0, 10.0),
       .doc = "Coulomb coefficient",
       .to = in(&Scenario::contact, &ContactScenario::friction),
       .paper = true},
      {.name = "contact.restitution",
       .def = constant(0.3),
       .range = open_closed(0.0, 1.0),
       .doc = "coefficient of restitution, turned into a damping ratio exactly for the "
              "no-tension dashpot (docs/models.md)",
       .to = in(&Scenario::contact, &ContactScenario::restitution),
       .paper = true},
      // [wall_contact]
      {.name = "wall_contact.normal_stiffness",
       .dim = Dim::stiffness,
       .def = rule(
           "`contact.normal_stiffness`",
           [](const Target& t) -> std::optional<Value> { return t.s->contact.normal_stiffness; }),
       .range = positive,
       .doc = "Kn",
       .to = in(&Scenario::wall_contact, &ContactScenario::normal_stiffness)},
      {.name = "wall_contact.shear_stiffness",
       .dim = Dim::stiffness,
       .def = rule(
           "`contact.shear_stiffness`",
           [](const Target& t) -> std::optional<Value> { return t.s->contact.shear_stiffness; }),
       .range = non_negative,
       .doc = "Ks",
       .to = in(&Scenario::wall_contact, &ContactScenario::shear_stiffness)},
      {.name = "wall_contact.friction",
       .def = constant(0.15),
       .range = closed(0.0, 10.0),
       .doc = "Coulomb coefficient",
       .to = in(&Scenario::wall_contact, &ContactScenario::friction),
       .bending = V{constant(0.0), std::nullopt,
                    "Coulomb coefficient of the supports and the platen (rollers)"},
       .paper = true},
      {.name = "wall_contact.restitution",
       .def =
           rule("`contact.restitution`",
                [](const Target& t) -> std::optional<Value> { return t.s->contact.restitution; }),
       .range = open_closed(0.0, 1.0),
       .doc = "coefficient of restitution",
       .to = in(&Scenario::wall_contact, &ContactScenario::restitution)},
      // [bond]
      {.name = "bond.strength_distribution",
       .def = constant(std::string("constant")),
       .doc = "scatter of the bond strengths: `\"constant\"` (every bond at the strengths "
              "below), `\"weibull\"` or `\"normal\"`: each bond's tensile and shear strength are "
              "both scaled by one factor of mean 1 drawn for it from `run.seed` (so the mean "
              "strength stays the one given; see docs/models.md)",
       .to = in(&Scenario::bond, &BondScenario::strength_distribution),
       .write = Key::unless_default},
      {.name = "bond.weibull_modulus",
       .def = none("required for `\"weibull\"`, not given otherwise"),
       .range = closed(min_weibull_modulus, max_weibull_modulus),
       .doc =
           "Weibull modulus m: F(f) = 1 - exp(-(f / s)^m), scale s = 1 / Gamma(1 + 1/m) (mean 1); "
           "the coefficient of variation is about 1.2 / m",
       .to = in(&Scenario::bond, &BondScenario::weibull_modulus)},
      {.name = "bond.strength_cv",
       .def = none("required for `\"normal\"`, not given otherwise"),
       .range = open_closed(0.0, max_strength_cv),
       .doc = "coefficient of variation of the normal factor N(1, cv^2), truncated at zero (as "
              "if non-positive draws were redrawn) and divided by its mean (at most 1.028 at cv = "
              "0.5, 1.0005 at cv = 0.3)",
       .to = in(&Scenario::bond, &BondScenario::strength_cv)},
      {.name = "bond.strength",
       .dim = Dim::pressure,
       .def = none("required (unless both strengths below, or `ice.flexural_strength`, are given)"),
       .range = positive,
       .doc = "tensile and shear strength of every bond",
       .to = [](Target& t) -> Slot { return &t.bond_strength; },
       .write = Key::never},  // written instead: the tensile and the shear strength it sets
      {.name = "bond.tensile_strength",
       .dim = Dim::pressure,
       .def = rule("`bond.strength`",
                   [](const Target& t) -> std::optional<Value> {
                     if (!t.bond_strength) return std::nullopt;
                     return *t.bond_strength;
                   }),
       .range = positive,
       .doc = "peak tensile stress at which a bond breaks",
       .to = in(&Scenario::bond, &BondScenario::tensile_strength)},
      {.name = "bond.shear_strength",
       .dim = Dim::pressure,
       .def = rule("`bond.strength`",
                   [](const Target& t) -> std::optional<Value> {
                     if (!t.bond_strength) return std::nullopt;
                     return *t.bond_strength;
                   }),
       .range = positive,
       .doc = "peak shear stress at which a bond breaks",
       .to = in(&Scenario::bond, &BondScenario::shear_strength)},
      {.name = "bond.normal_stiffness",
       .dim = Dim::stiffness,
       .def = rule(
           "`contact.normal_stiffness`",
           [](const Target& t) -> std::optional<Value> { return t.s->contact.normal_stiffness; }),
       .range = positive,
       .doc = "Kn = kn_bar A",
       .to = in(&Scenario::bond, &BondScenario::normal_stiffness)},
      {.name = "bond.shear_stiffness",
       .dim = Dim::stiffness,
       .def = rule(
           "`contact.shear_stiffness`",
           [](const Target& t) -> std::optional<Value> { return t.s->contact.shear_stiffness; }),
       .range = non_negative,
       .doc = "Ks = ks_bar A",
       .to = in(&Scenario::bond, &BondScenario::shear_stiffness)},
      {.name = "bond.radius_multiplier",
       .def = constant(1.0),
       .range = open_closed(0.0, 1.0),
       .doc = "lambda: the bond disc radius is Rb = lambda min(Ri, Rj)",
       .to = in(&Scenario::bond, &BondScenario::radius_multiplier)},
      {.name = "bond.damping_ratio",
       .def = constant(0.2),
       .range = closed(0.0, 1.0),
       .doc = "dashpot on the four bond modes (damps ringing; see docs/models.md)",
       .to = in(&Scenario::bond, &BondScenario::damping_ratio)},
      {.name = "bond.gap_tolerance",
       .dim = Dim::length,
       .def = rule("1e-6 D",
                   [](const Target& t) -> std::optional<Value> {
                     return 1e-6 * t.s->ice.particle_diameter;
                   }),
       .doc = "pairs whose surface gap is below this are bonded at the start; at most D/2",
       .to = in(&Scenario::bond, &BondScenario::gap_tolerance),
       .range_rule = [](const Target& t) { return closed(0.0, 0.5 * t.s->ice.particle_diameter); }},
      // [water]
      {.name = "water.enabled",
       .def = constant(true),
       .doc = "buoyancy and drag on every particle",
       .to = in(&Scenario::water, &WaterScenario::enabled),
       .read_by = sheet_runs,
       .bending = V{constant(false), std::nullopt, ""}},
      {.name = "water.density",
       .dim = Dim::density,
       .def = constant(1000.0),
       .range = positive,
       .doc = "1000 for a tank, 1025 for sea water",
       .to = in(&Scenario::water, &WaterScenario::density),
       .read_by = sheet_runs},
      {.name = "water.level",
       .dim = Dim::length,
       .def = constant(0.0),
       .doc = "elevation of the still water surface",
       .to = in(&Scenario::water, &WaterScenario::level),
       .read_by = sheet_runs},
      {.name = "water.drag",
       .def = constant(0.4),
       .range = non_negative,
       .doc = "Cd of the translational drag -1/2 rho_w Cd A_sub \\|u\\| u",
       .to = in(&Scenario::water, &WaterScenario::drag),
       .read_by = sheet_runs},
      {.name = "water.rotational_drag",
       .def = constant(0.01),
       .range = non_negative,
       .doc = "Cm of the rotational drag -1/2 rho_w Cm R^5 \\|w\\| w",
       .to = in(&Scenario::water, &WaterScenario::rotational_drag),
       .read_by = sheet_runs},
      {.name = "water.added_mass",
       .def = constant(0.0),
       .range = closed(0.0, 10.0),
       .doc = "added-mass coefficient Ca: the translational mass becomes m + Ca rho_w V_sub (0.5 "
              "for a submerged sphere)",
       .to = in(&Scenario::water, &WaterScenario::added_mass),
       .read_by = sheet_runs},
      {.name = "water.plate_added_mass",
       .def = constant(false),
       .doc = "the water under the deforming plate adds rho_w l_c per unit area (rho_w L / (2 pi) "
              "of potential flow, L = 2 pi l_c, l_c the sheet's characteristic length) to the "
              "vertical inertia only; needs `ice.mass_model = \"solid\"` and a sheet whose "
              "rigidity is known (square, one hexagonal layer, one random layer of size "
              "dispersion 0 to 0.2 or two of 0.2, with Table 2's stiffness ratios: "
              "docs/models.md)",
       .to = in(&Scenario::water, &WaterScenario::plate_added_mass),
       .read_by = sheet_runs,
       .write = Key::unless_default},
      {.name = "water.plate_added_mass_per_piece",
       .def = constant(true),
       .doc = "with `water.plate_added_mass`: each piece of the sheet (the particles joined by "
              "intact bonds) of plan area A carries the share min(1, (4 / (3 pi)) sqrt(A / pi) "
              "/ l_c) of it, the half-space added mass of a heaving disc of its area up to the "
              "plate's; `false`: every particle the whole plate's (docs/models.md)",
       .to = in(&Scenario::water, &WaterScenario::plate_added_mass_per_piece),
       .read_by = sheet_runs,
       .write = Key::unless_default},
      {.name = "water.current",
       .dim = Dim::velocity,
       .def = constant(Vec3{}),
       .doc = "water velocity; drag acts on the velocity relative to it",
       .to = in(&Scenario::water, &WaterScenario::current),
       .read_by = sheet_runs},
  };
}

}  // namespace icedem::scenario_detail
