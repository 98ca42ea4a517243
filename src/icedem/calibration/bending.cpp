#include "icedem/calibration/bending.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "icedem/engine/timestep.hpp"
#include "icedem/generate/bonding.hpp"

namespace icedem {

namespace {
constexpr std::size_t kLeft = 0, kRight = 1, kPlaten = 2;  // structure indices
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
}  // namespace

LatticeBeamTheory lattice_beam_theory(int layers, int rows, double d, double span,
                                      const ParallelBondLaw& bond, double contact_kn,
                                      double radius_multiplier) {
  if (layers < 1 || rows < 1 || !(d > 0.0) || !(span > d)) {
    throw std::invalid_argument("beam theory needs layers, rows >= 1 and a span longer than D");
  }
  const auto n = static_cast<std::size_t>(layers);
  const double kt = bond.kn, kc = bond.kn + contact_kn;
  const double rb = radius_multiplier * 0.5 * d;
  const double area = std::numbers::pi * rb * rb, inertia = 0.25 * area * rb * rb;
  const double k_bend = bond.bending_stiffness(rb);
  std::vector<double> z(n);
  for (std::size_t k = 0; k < n; ++k) z[k] = static_cast<double>(k) * d;
  // sagging: layers above the neutral axis are compressed
  const auto stiff = [&](std::size_t k, double z0) { return z[k] > z0 ? kc : kt; };
  const auto axial = [&](double z0) {  // net axial force per unit curvature (decreasing in z0)
    double f = 0.0;
    for (std::size_t k = 0; k < n; ++k) f += stiff(k, z0) * (z[k] - z0);
    return f;
  };
  double lo = -d, hi = z[n - 1] + d;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (axial(mid) > 0.0 ? lo : hi) = mid;
  }
  LatticeBeamTheory t;
  const double z0 = n == 1 ? 0.0 : 0.5 * (lo + hi);
  t.neutral_axis = z0;
  double axial_rigidity = 0.0;  // per row
  for (std::size_t k = 0; k < n; ++k) axial_rigidity += stiff(k, z0) * (z[k] - z0) * (z[k] - z0);
  const double ei_row = d * axial_rigidity + static_cast<double>(n) * k_bend * d;
  t.flexural_rigidity = rows * ei_row;
  // shear forces per row for V = 1: s[i] in the vertical bond between layers i and i+1, tk in
  // the horizontal bonds of layer k
  std::vector<double> s(n > 1 ? n - 1 : 0), tk(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    double above = 0.0;
    for (std::size_t j = i + 1; j < n; ++j) above += stiff(j, z0) * (z[j] - z0);
    s[i] = d * d * above / ei_row;
  }
  double energy = 0.0;  // complementary energy per column and row, times Ks
  for (std::size_t k = 0; k < n; ++k) {
    const double below = k > 0 ? s[k - 1] : 0.0, over = k + 1 < n ? s[k] : 0.0;
    tk[k] = 0.5 * (below + over) + k_bend * d / ei_row;
    energy += 0.5 * tk[k] * tk[k];
  }
  for (double si : s) energy += 0.5 * si * si;
  t.shear_rigidity = bond.ks > 0.0 ? rows * d * bond.ks / (2.0 * energy) : 0.0;
  t.slope_bending = 48.0 * t.flexural_rigidity / (span * span * span);
  const double compliance =
      1.0 / t.slope_bending + (t.shear_rigidity > 0.0 ? span / (4.0 * t.shear_rigidity)
                                                      : std::numeric_limits<double>::infinity());
  t.slope = 1.0 / compliance;
  // first failure: tension at the bottom beside the loaded column (M = F (S - d) / 4), or shear
  // (V = F / 2) in the most loaded bond
  const double curvature_per_force = 0.25 * (span - d) / t.flexural_rigidity;
  const double sigma_per_force =
      curvature_per_force * (kt * d * (z0 - z[0]) / area + k_bend * d * rb / inertia);
  double tau_per_force = 0.0;
  // s and tk are per row for a shear force of 1 per row; V = F / 2 shared by the rows
  for (double v : tk) tau_per_force = std::max(tau_per_force, 0.5 * v / (rows * area));
  for (double v : s) tau_per_force = std::max(tau_per_force, 0.5 * v / (rows * area));
  const double f_tension = bond.sigma_c / sigma_per_force;
  const double f_shear =
      tau_per_force > 0.0 ? bond.tau_c / tau_per_force : std::numeric_limits<double>::infinity();
  t.first_break_in_tension = f_tension <= f_shear;
  t.first_break_force = std::min(f_tension, f_shear);
  const double b = rows * d, h = layers * d;
  t.first_break_strength = 1.5 * t.first_break_force * span / (b * h * h);
  return t;
}

std::optional<double> random_over_square_rigidity(double size_dispersion, int layers) {
  // mean EI/b of the cut random beams over that of the square beams along their rows, both from
  // the same run of tools/isotropy.py (docs/models.md, "Isotropy")
  constexpr double measured_to = 0.2;
  if (layers == 2) {  // 24 beams of two layers of D = h / 2, s = 0.2 only: 356.8 / 499.85 N m
    constexpr double two_layers_dispersed = 0.7139;
    if (std::fabs(size_dispersion - measured_to) > 1e-9) return std::nullopt;
    return two_layers_dispersed;
  }
  constexpr double equal_spheres = 0.9448, dispersed = 0.9287;  // 45 beams each, s = 0 and 0.2
  if (layers != 1 || !(size_dispersion >= 0.0 && size_dispersion <= measured_to)) {
    return std::nullopt;
  }
  return equal_spheres + (dispersed - equal_spheres) * size_dispersion / measured_to;
}

std::optional<double> lattice_plate_rigidity(Packing packing, int layers, double size_dispersion,
                                             double d, const ParallelBondLaw& bond,
                                             double contact_kn, double radius_multiplier) {
  if (packing == Packing::random) {
    // measured with Table 2's stiffnesses and full-size bond discs: the random layer's twist and
    // shear, which the square beam along its rows hardly uses, depend on Ks / Kn, and its
    // compressed side on the contact's Kn
    const auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::fabs(b); };
    const bool measured =
        same(bond.ks, 0.1 * bond.kn) && same(contact_kn, bond.kn) && same(radius_multiplier, 1.0);
    const std::optional<double> ratio = random_over_square_rigidity(size_dispersion, layers);
    if (!ratio || !measured) return std::nullopt;
    return *ratio * *lattice_plate_rigidity(Packing::square, layers, 0.0, d, bond, contact_kn,
                                            radius_multiplier);
  }
  if (packing == Packing::square) {
    // the span only sets the slopes, not EI
    return lattice_beam_theory(layers, 1, d, 10.0 * d, bond, contact_kn, radius_multiplier)
               .flexural_rigidity /
           d;
  }
  if (packing == Packing::hexagonal && layers == 1) {
    const double rb = radius_multiplier * 0.5 * d;
    return 2.0 / std::sqrt(3.0) *
           (9.0 / 8.0 * bond.bending_stiffness(rb) + 3.0 / 8.0 * bond.twisting_stiffness(rb));
  }
  return std::nullopt;
}

SheetInfo cut_specimen(const SheetSpec& beam, double orientation_deg, double gap_tolerance,
                       double radius_multiplier, ParticleStore& ps, BondStore& bonds) {
  if (ps.size() != 0 || bonds.size() != 0) {
    throw std::logic_error("cut_specimen: the stores must be empty");
  }
  const double d = beam.diameter, length = beam.length, width = beam.width;
  if (!std::isfinite(orientation_deg)) {
    throw std::invalid_argument("the orientation of a cut beam must be finite");
  }
  // the parent sheet covers the beam's rectangle in any orientation, with a margin of 2 D
  const double side = std::hypot(length, width) + 4.0 * d;
  SheetSpec parent = beam;
  parent.length = parent.width = side;
  parent.origin = {0.5 * (d - side), 0.5 * (d - side), beam.origin.z};
  ParticleStore sheet;
  const SheetInfo pinfo = make_sheet(parent, sheet);
  BondStore pbonds;
  bond_sheet(sheet, pinfo, pbonds, gap_tolerance, radius_multiplier);
  // the parent's particle nearest its centre goes to the beam's centre (a lattice cut at 0
  // degrees is then the generated beam for an odd number of rows)
  std::uint32_t centre = pinfo.first;
  for (std::uint32_t p = pinfo.first; p < pinfo.first + pinfo.per_layer; ++p) {
    if (std::hypot(sheet.x[p].x, sheet.x[p].y) < std::hypot(sheet.x[centre].x, sheet.x[centre].y)) {
      centre = p;
    }
  }
  const double cx = sheet.x[centre].x, cy = sheet.x[centre].y;
  const double a = orientation_deg * std::numbers::pi / 180.0, ca = std::cos(a), sa = std::sin(a);
  std::vector<std::uint32_t> index(sheet.size(), UINT32_MAX);
  SheetInfo info;
  info.packing = beam.packing;
  info.layers = pinfo.layers;
  info.layer_thickness = pinfo.layer_thickness;
  const double eps = 1e-9 * d;
  double disc_area = 0.0;
  for (std::uint32_t p = pinfo.first; p < pinfo.first + pinfo.count; ++p) {
    // beam coordinates: the sheet turned by -orientation about the centre particle
    const double px = sheet.x[p].x - cx, py = sheet.x[p].y - cy;
    const Vec3 at{ca * px + sa * py, -sa * px + ca * py, sheet.x[p].z};
    if (std::fabs(at.x) > 0.5 * length + eps || std::fabs(at.y) > 0.5 * width + eps) continue;
    const std::uint32_t k = ps.add(at, sheet.r[p], beam.density);
    ps.set_mass(k, sheet.m[p], sheet.inertia(p));
    ps.cell_area[k] = sheet.cell_area[p];
    info.cell_area.push_back(sheet.cell_area[p]);
    index[p] = k;
    if (p < pinfo.first + pinfo.per_layer) {
      disc_area += std::numbers::pi * sheet.r[p] * sheet.r[p];
      ++info.per_layer;
    }
  }
  for (std::size_t b = 0; b < pbonds.size(); ++b) {
    const std::uint32_t i = index[pbonds.i[b]], j = index[pbonds.j[b]];
    if (i != UINT32_MAX && j != UINT32_MAX) {
      // the offset again from the beam's positions, which the turn moved by round-off
      bonds.add(
          i, j, pbonds.radius[b],
          pbonds.contact_offset[b] != 0.0 ? installation_overlap(ps, i, j, gap_tolerance) : 0.0);
    }
  }
  info.first = 0;
  info.count = static_cast<std::uint32_t>(ps.size());
  if (info.per_layer < 2) {
    throw std::invalid_argument("the cut beam holds fewer than two particles per layer");
  }
  info.lo = {-0.5 * length + 0.5 * d, -0.5 * width + 0.5 * d, ps.x.front().z};
  info.hi = {0.5 * length - 0.5 * d, 0.5 * width - 0.5 * d, ps.x.back().z};
  info.area_fraction = disc_area / (length * width);
  return info;
}

BendingTest::BendingTest(const BendingSpec& spec) : spec_(spec), sim_(spec.sim) {
  SheetSpec beam = spec.beam;
  const double d = beam.diameter;
  if (!(d > 0.0) || !(spec.span > 0.0) || !(spec.support_diameter > 0.0) ||
      !(spec.platen_diameter > 0.0) || !(spec.platen_speed >= 0.0) ||
      !(spec.quasi_static_periods > 0.0) ||
      !(spec.stop_fraction > 0.0 && spec.stop_fraction < 1.0)) {
    throw std::invalid_argument(
        "bending test needs positive D, span, support and platen diameters and periods, a "
        "non-negative speed and a stop fraction in (0, 1)");
  }
  // an odd number of columns centred on x = 0, one column under the platen: the nearest to the
  // length (a length of an even number of diameters, e.g. span + thickness, rounds up whatever
  // the rounding of length / d), and at least enough to reach over the supports
  const int half = std::max({1, static_cast<int>(std::lround((beam.length / d - 1.0) / 2.0 + 1e-9)),
                             static_cast<int>(std::ceil(0.5 * spec.span / d - 1e-9))});
  beam.length = (2 * half + 1) * d;
  beam.origin = {-half * d, 0.0, 0.5 * d};
  ParticleStore& ps = sim_.particles;
  if (spec.cut) {
    info_ = cut_specimen(beam, spec.orientation_deg, spec.gap_tolerance, spec.radius_multiplier, ps,
                         sim_.bonds);
  } else {
    if (spec.orientation_deg != 0.0) {
      throw std::invalid_argument(
          "a generated beam lies along x: only a cut one has an orientation");
    }
    info_ = make_sheet(beam, ps);
    const double y_mid = 0.5 * (info_.lo.y + info_.hi.y);
    for (std::uint32_t p = info_.first; p < info_.first + info_.count; ++p) {
      ps.x[p].y -= y_mid;
      ps.x0[p].y -= y_mid;
    }
    bond_sheet(ps, info_, sim_.bonds, spec.gap_tolerance, spec.radius_multiplier);
  }
  draw_bond_strengths(spec.strength_scatter, ps.id, sim_.bonds);
  square_ = beam.packing == Packing::square;
  rows_known_ = !spec.cut && beam.packing != Packing::random;
  const double pitch = square_ ? d : d * std::sqrt(3.0) / 2.0;
  // random packing and cut beams: the width of the beam's rectangle
  b_ = rows_known_ ? info_.rows * pitch : info_.hi.y - info_.lo.y + d;
  h_ = info_.layers * d;
  const double inner = spec.inner_span;
  if (inner != 0.0 && (!spec.kinematic || !(inner > 0.0) || !(inner <= spec.span - 2.0 * d))) {
    throw std::invalid_argument(
        "four-point bending (an inner span) loads through the particles (kinematic) and needs an "
        "inner span in (0, span - 2 D]");
  }
  // the mid-span plane is a plane of symmetry: its particles do not move along the beam (in
  // four-point bending, where the moment is constant there, only the column nearest mid-span)
  double span_mass = 0.0, nearest = std::numeric_limits<double>::infinity();
  for (std::uint32_t p = info_.first; p < info_.first + info_.count; ++p) {
    const double x = ps.x0[p].x;
    nearest = std::min(nearest, std::fabs(x));
    const bool loaded = inner > 0.0 ? std::fabs(std::fabs(x) - 0.5 * inner) < 0.5 * d * (1.0 - 1e-9)
                                    : std::fabs(x) < 0.5 * d * (1.0 - 1e-9);
    if (loaded) {
      if (inner == 0.0) ps.held[p] |= dof::tx;
      mid_.push_back(p);
    }
    if (std::fabs(std::fabs(x) - 0.5 * spec.span) < 0.5 * d * (1.0 + 1e-9)) supports_.push_back(p);
    if (std::fabs(x) <= 0.5 * spec.span) span_mass += ps.m[p];
  }
  if (inner > 0.0) {
    for (std::uint32_t p = info_.first; p < info_.first + info_.count; ++p) {
      if (std::fabs(ps.x0[p].x) == nearest) ps.held[p] |= dof::tx;
    }
  }
  const double rs = 0.5 * spec.support_diameter, rp = 0.5 * spec.platen_diameter;
  const Vec3 along{0.0, 1.0, 0.0};
  const auto rod = [&](const char* name, Vec3 at, double r) {
    sim_.add_structure(
        Structure{name, Rod(along, r), at, Vec3{}, spec.support_contact, {}, {}, 0, {}});
  };
  if (spec.kinematic) {
    for (std::uint32_t p : mid_) ps.held[p] |= dof::tz;
    for (std::uint32_t p : supports_) ps.held[p] |= dof::tz;  // at rest
    if (mid_.empty() || supports_.empty()) {
      throw std::invalid_argument("the beam has no particle at mid-span or over a support");
    }
  } else {
    // the rods just touch the beam's lowest and highest particle surfaces (0 and h_ without a
    // size dispersion; with one, a larger sphere reaches beyond its layer's D and would start
    // overlapped)
    double bottom = 0.0, top = h_;
    for (std::uint32_t p = info_.first; p < info_.first + info_.count; ++p) {
      bottom = std::min(bottom, ps.x[p].z - ps.r[p]);
      top = std::max(top, ps.x[p].z + ps.r[p]);
    }
    platen_start_ = top + rp;
    rod("support_left", {-0.5 * spec.span, 0.0, bottom - rs}, rs);
    rod("support_right", {0.5 * spec.span, 0.0, bottom - rs}, rs);
    rod("platen", {0.0, 0.0, platen_start_}, rp);
  }

  // speed: the estimated failure deflection after quasi_static_periods periods of the first mode
  // (the square lattice's theory stands in for a hexagonal or random one in this estimate; a
  // random beam counts as b / D rows)
  const int rows = rows_known_ ? info_.rows : std::max(1, static_cast<int>(std::lround(b_ / d)));
  theory_ = lattice_beam_theory(info_.layers, rows, d, spec.span, spec.sim.bond,
                                spec.sim.contact.kn, spec.radius_multiplier);
  period_ = 2.0 * std::numbers::pi * std::sqrt(0.5 * span_mass / theory_.slope);
  const double failure_deflection = theory_.first_break_force / theory_.slope;
  speed_ = spec.platen_speed > 0.0 ? spec.platen_speed
                                   : failure_deflection / (spec.quasi_static_periods * period_);
  t_fail_ = failure_deflection / speed_ + 0.5 * period_;  // with the ramp
  if (!(theory_.slope > 0.0) || !std::isfinite(period_) || !(speed_ > 0.0) ||
      !std::isfinite(speed_) || !std::isfinite(t_fail_)) {
    throw std::invalid_argument(
        "the beam has no finite bending stiffness (a bond stiffness of zero?): no quasi-static "
        "loading rate follows");
  }
  max_deflection_ = spec.max_deflection > 0.0 ? spec.max_deflection : h_;

  try {
    (void)choose_time_step(sim_, spec.time_step, spec.time_step_safety,
                           spec.allow_unstable_time_step, "beam");
  } catch (const UnstableTimeStep& e) {
    throw std::invalid_argument(std::string("run.time_step ") + e.what());
  }
  interval_ = spec.sample_interval > 0.0 ? spec.sample_interval : t_fail_ / 1000.0;
  steps_per_sample_ =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval_ / sim_.dt())));
  record();
}

double BendingTest::mean_z_displacement(const std::vector<std::uint32_t>& set) const {
  double sum = 0.0;
  for (std::uint32_t p : set) sum += sim_.particles.x[p].z - sim_.particles.x0[p].z;
  return set.empty() ? 0.0 : sum / static_cast<double>(set.size());
}

void BendingTest::record() {
  const auto& st = sim_.structures;
  BendingSample s;
  s.time = sim_.time();
  s.deflection = mean_z_displacement(supports_) - mean_z_displacement(mid_);
  if (spec_.kinematic) {
    // what holds the moved and the supported particles in place: the load P on the mid-span
    // particles balances their bonds' and contacts' forces and weight, -P + f + m g = 0
    const ParticleStore& ps = sim_.particles;
    const double gz = spec_.sim.gravity.z;
    double load = 0.0, held = 0.0;
    for (std::uint32_t p : mid_) load += ps.f[p].z + ps.m[p] * gz;
    for (std::uint32_t p : supports_) held -= ps.f[p].z + ps.m[p] * gz;
    s.platen = -mean_z_displacement(mid_);
    s.force = load;
    s.reactions = held;
  } else {
    s.platen = -(st[kPlaten].position.z - platen_start_);
    s.force = st[kPlaten].force.z;
    s.reactions = -(st[kLeft].force.z + st[kRight].force.z);
  }
  s.broken = sim_.breaks.size();
  samples_.push_back(s);
  if (s.force > samples_[peak_].force) peak_ = samples_.size() - 1;
  const BendingSample& pk = samples_[peak_];
  if (pk.force > 0.0 && s.force < spec_.stop_fraction * pk.force && s.broken > 0) {
    done_ = true;
    stop_reason_ = "failed";
  } else if (s.platen >= max_deflection_) {
    done_ = true;
    stop_reason_ = "deflection limit";
  } else if (spec_.max_time > 0.0 && s.time >= spec_.max_time) {
    done_ = true;
    stop_reason_ = "time limit";
  }
}

void BendingTest::advance() {
  if (done_) return;
  for (std::uint64_t k = 0; k < steps_per_sample_; ++k) {
    // the platen accelerates over half a period, then moves at the set speed
    const double t = sim_.time() + 0.5 * sim_.dt();
    const double v = -speed_ * std::min(1.0, t / (0.5 * period_));
    if (spec_.kinematic) {
      for (std::uint32_t p : mid_) sim_.particles.v[p].z = v;
    } else {
      sim_.structures[kPlaten].velocity = {0.0, 0.0, v};
    }
    sim_.step();
  }
  record();
}

BendingResult BendingTest::result() const {
  BendingResult r;
  r.layers = info_.layers;
  r.rows = info_.rows;
  r.columns = info_.columns;
  r.particles = sim_.particles.size();
  r.bonds = sim_.bonds.size();
  const SheetStats stats = sheet_stats(info_, sim_.bonds);
  r.area_fraction = stats.area_fraction;
  r.coordination = stats.coordination;
  r.broken = sim_.breaks.size();
  r.width = b_;
  r.thickness = h_;
  r.dt = sim_.dt();
  r.speed = speed_;
  r.time = sim_.time();
  r.steps = sim_.step_count();
  r.period = period_;
  const BendingSample& pk = samples_[peak_];
  r.peak_force = pk.force;
  r.platen_at_peak = pk.platen;
  r.deflection_at_peak = pk.deflection;
  r.time_at_peak = pk.time;
  r.flexural_strength = 1.5 * pk.force * (spec_.span - spec_.inner_span) / (b_ * h_ * h_);
  r.reaction_balance = pk.force > 0.0 ? (pk.reactions - pk.force) / pk.force : nan;
  // the load in the last sample before the first bond broke
  r.first_break_force = nan;
  if (!sim_.breaks.empty()) {
    for (const BendingSample& s : samples_) {
      if (s.broken > 0) break;
      r.first_break_force = s.force;
    }
  }
  // elastic slopes: least squares through the samples between 10 % and 50 % of the peak, before
  // the first bond broke and before the peak
  const auto fit = [&](auto x_of) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = 0; k <= peak_; ++k) {
      const BendingSample& s = samples_[k];
      if (s.broken > 0 || s.force < 0.1 * pk.force || s.force > 0.5 * pk.force) continue;
      const double x = x_of(s);
      n += 1;
      sx += x;
      sy += s.force;
      sxx += x * x;
      sxy += x * s.force;
    }
    const double den = n * sxx - sx * sx;
    return n >= 3 && den > 0.0 ? (n * sxy - sx * sy) / den : nan;
  };
  r.slope = fit([](const BendingSample& s) { return s.deflection; });
  r.platen_slope = fit([](const BendingSample& s) { return s.platen; });
  const double inertia = b_ * h_ * h_ * h_ / 12.0;
  r.apparent_modulus = r.slope * spec_.span * spec_.span * spec_.span / (48.0 * inertia);
  r.failed = stop_reason_ == "failed";
  r.stop_reason = done_ ? stop_reason_ : "running";
  r.theory_available = square_ && rows_known_;
  r.theory = theory_;
  return r;
}

}  // namespace icedem
