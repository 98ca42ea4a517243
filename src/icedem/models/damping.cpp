#include "icedem/models/damping.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace icedem {

namespace {
// Time (in units of 1/omega0) at which the force k x + c x' of the free damped oscillator
// x'' + 2 zeta x' + x = 0, x(0) = 0, x'(0) = 1 first returns to zero.
// Critical damping is a removable singularity of the closed forms: step just past it.
double regular(double zeta) { return std::fabs(zeta - 1.0) < 1e-7 ? 1.0 + 1e-7 : zeta; }

double force_zero_time(double zeta) {
  zeta = regular(zeta);
  if (zeta <= 0.0) return std::numbers::pi;
  if (zeta < 1.0) {
    const double om = std::sqrt(1.0 - zeta * zeta);
    // x = e^{-zeta t} sin(om t)/om; force = x + 2 zeta x' vanishes where
    // tan(om t) = 2 zeta om / (2 zeta^2 - 1), on the branch t in (0, pi/om).
    return std::atan2(2.0 * zeta * om, 2.0 * zeta * zeta - 1.0) / om;
  }
  // Over-damped branch: solve numerically for the first zero of the force.
  const double s = std::sqrt(zeta * zeta - 1.0);
  const double a = -zeta + s, b = -zeta - s;  // x = (e^{a t} - e^{b t}) / (a - b)
  auto force = [&](double t) {
    const double x = (std::exp(a * t) - std::exp(b * t)) / (a - b);
    const double xd = (a * std::exp(a * t) - b * std::exp(b * t)) / (a - b);
    return x + 2.0 * zeta * xd;
  };
  double lo = 0.0, hi = 1.0;
  while (force(hi) > 0.0 && hi < 1e6) hi *= 2.0;
  if (force(hi) > 0.0) return std::numeric_limits<double>::infinity();
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (force(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

double contact_duration_no_tension(double zeta) { return force_zero_time(zeta) / std::numbers::pi; }

double restitution_no_tension(double zeta) {
  zeta = regular(zeta);
  if (zeta <= 0.0) return 1.0;
  const double t = force_zero_time(zeta);
  if (!std::isfinite(t)) return 0.0;
  if (zeta < 1.0) {
    const double om = std::sqrt(1.0 - zeta * zeta);
    const double xd = std::exp(-zeta * t) * (std::cos(om * t) - zeta / om * std::sin(om * t));
    return -xd;
  }
  const double s = std::sqrt(zeta * zeta - 1.0);
  const double a = -zeta + s, b = -zeta - s;
  return -(a * std::exp(a * t) - b * std::exp(b * t)) / (a - b);
}

double damping_ratio_from_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument("restitution must lie in (0, 1]");
  if (e == 1.0) return 0.0;
  // restitution_no_tension decreases monotonically with zeta; bisect.
  double lo = 0.0, hi = 1.0;
  while (restitution_no_tension(hi) > e) hi *= 2.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_no_tension(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace icedem
