#include "icedem/geometry/revolved.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace icedem {

Revolved::Revolved(std::vector<ProfilePoint> profile) : profile_(std::move(profile)) {
  if (profile_.size() < 3) throw std::invalid_argument("a revolved profile needs three points");
  double rmax = 0.0, zlo = profile_.front().z, zhi = profile_.front().z;
  for (const auto& p : profile_) {
    if (!(p.r >= 0.0) || !std::isfinite(p.z)) {
      throw std::invalid_argument("revolved profile points need r >= 0 and finite z");
    }
    rmax = std::max(rmax, p.r);
    zlo = std::min(zlo, p.z);
    zhi = std::max(zhi, p.z);
  }
  if (profile_.front().r != 0.0 || profile_.back().r != 0.0) {
    throw std::invalid_argument("a revolved profile starts and ends on the axis");
  }
  bounds_ = {{-rmax, -rmax, zlo}, {rmax, rmax, zhi}};
  const std::size_t m = profile_.size();
  for (std::size_t k = 0; k < m; ++k) {  // every turn counter-clockwise (or straight)
    const ProfilePoint a = profile_[k], b = profile_[(k + 1) % m], c = profile_[(k + 2) % m];
    const double turn = (b.r - a.r) * (c.z - b.z) - (b.z - a.z) * (c.r - b.r);
    if (turn < 0.0) convex_ = false;
  }
}

Revolved Revolved::cylinder(double diameter, double z_bottom, double z_top) {
  if (!(diameter > 0.0) || !(z_top > z_bottom)) {
    throw std::invalid_argument("a cylinder needs a positive diameter and height");
  }
  const double r = 0.5 * diameter;
  return Revolved({{0.0, z_bottom}, {r, z_bottom}, {r, z_top}, {0.0, z_top}});
}

Revolved Revolved::cone(double waterline_diameter, double angle_deg, double top_diameter,
                        double height, double z_waterline, double shaft_height) {
  if (!(waterline_diameter > 0.0) || !(top_diameter > 0.0) || !(height > 0.0)) {
    throw std::invalid_argument("cone diameters and height must be positive");
  }
  if (!(shaft_height >= 0.0) || !std::isfinite(shaft_height)) {
    throw std::invalid_argument("a cone's shaft height must be finite and >= 0");
  }
  if (!(angle_deg > 0.0 && angle_deg < 90.0)) {
    throw std::invalid_argument("cone angle must lie strictly between 0 and 90 degrees");
  }
  if (!(top_diameter < waterline_diameter)) {
    throw std::invalid_argument("cone top diameter must be smaller than its waterline diameter");
  }
  const double tan_a = std::tan(angle_deg * std::numbers::pi / 180.0);
  const double rw = 0.5 * waterline_diameter, rt = 0.5 * top_diameter;
  const double z_top = z_waterline + (rw - rt) * tan_a;
  const double z_bottom = z_top - height;
  if (z_bottom > z_waterline) {
    throw std::invalid_argument("cone does not reach down to the waterline: increase its height");
  }
  const double rb = rt + height / tan_a;
  if (shaft_height > 0.0) {
    const double z_shaft = z_top + shaft_height;
    return Revolved({{0.0, z_bottom}, {rb, z_bottom}, {rt, z_top}, {rt, z_shaft}, {0.0, z_shaft}});
  }
  return Revolved({{0.0, z_bottom}, {rb, z_bottom}, {rt, z_top}, {0.0, z_top}});
}

int Revolved::contacts(const Vec3& c, double r, WallHit* out) const {
  if (!convex_) return contacts_concave(c, r, out);
  const double rho = std::sqrt(c.x * c.x + c.y * c.y);
  const double pr = rho, pz = c.z;
  // closest point on the profile (axis segment excluded) and inside test, in the (r, z) plane
  double best = std::numeric_limits<double>::infinity();
  double qr = 0.0, qz = 0.0, nr = 0.0, nz = 0.0;
  bool inside = true;  // convex polygon: inside iff on the inner side of every edge
  const std::size_t m = profile_.size();
  for (std::size_t k = 0; k < m; ++k) {
    const ProfilePoint a = profile_[k], b = profile_[(k + 1) % m];
    const double dr = b.r - a.r, dz = b.z - a.z;
    const double len2 = dr * dr + dz * dz;
    if (len2 == 0.0) continue;
    const double len = std::sqrt(len2);
    const double onr = dz / len, onz = -dr / len;  // outward normal of a CCW edge
    if ((pr - a.r) * onr + (pz - a.z) * onz > 0.0) inside = false;
    if (k + 1 == m) continue;  // the closing edge runs along the axis: not a surface
    const double s = std::clamp(((pr - a.r) * dr + (pz - a.z) * dz) / len2, 0.0, 1.0);
    const double cr = a.r + s * dr, cz = a.z + s * dz;
    const double d2 = (pr - cr) * (pr - cr) + (pz - cz) * (pz - cz);
    if (d2 < best) {
      best = d2;
      qr = cr;
      qz = cz;
      nr = onr;
      nz = onz;
    }
  }
  const double dist = std::sqrt(best);
  if (!inside && dist >= r) return 0;
  double n2r = nr, n2z = nz;  // normal from the surface towards the centre, in (r, z)
  if (dist > 1e-12 * (1.0 + r)) {
    const double sgn = inside ? -1.0 : 1.0;
    n2r = sgn * (pr - qr) / dist;
    n2z = sgn * (pz - qz) / dist;
  }
  const double er_x = rho > 0.0 ? c.x / rho : 1.0, er_y = rho > 0.0 ? c.y / rho : 0.0;
  out[0].point = {qr * er_x, qr * er_y, qz};
  out[0].normal = {n2r * er_x, n2r * er_y, n2z};
  out[0].overlap = inside ? r + dist : r - dist;
  out[0].feature = 0;
  return 1;
}

int Revolved::contacts_concave(const Vec3& c, double r, WallHit* out) const {
  const double rho = std::sqrt(c.x * c.x + c.y * c.y);
  const double pr = rho, pz = c.z;
  const std::size_t m = profile_.size();
  // inside: the crossing number of a ray towards +r (the closing edge along the axis included)
  bool inside = false;
  for (std::size_t k = 0; k < m; ++k) {
    const ProfilePoint a = profile_[k], b = profile_[(k + 1) % m];
    if ((a.z > pz) != (b.z > pz) && pr < a.r + (pz - a.z) / (b.z - a.z) * (b.r - a.r)) {
      inside = !inside;
    }
  }
  struct Near {
    double d2, qr, qz;
    std::size_t edge;
  };
  Near found[max_hits + 1];
  int nf = 0;
  Near best{std::numeric_limits<double>::infinity(), 0.0, 0.0, 0};
  for (std::size_t k = 0; k + 1 < m; ++k) {  // the closing edge along the axis is no surface
    const ProfilePoint a = profile_[k], b = profile_[k + 1];
    const double dr = b.r - a.r, dz = b.z - a.z;
    const double len2 = dr * dr + dz * dz;
    if (len2 == 0.0) continue;
    const double s = std::clamp(((pr - a.r) * dr + (pz - a.z) * dz) / len2, 0.0, 1.0);
    const Near n{
        (pr - a.r - s * dr) * (pr - a.r - s * dr) + (pz - a.z - s * dz) * (pz - a.z - s * dz),
        a.r + s * dr, a.z + s * dz, k};
    if (n.d2 < best.d2) best = n;
    if (inside || n.d2 >= r * r) continue;
    // the same closest point as an edge found before (their shared vertex): one contact
    bool same = false;
    for (int f = 0; f < nf; ++f) {
      const double e = 1e-12 * (1.0 + std::fabs(n.qr) + std::fabs(n.qz));
      if (std::fabs(found[f].qr - n.qr) <= e && std::fabs(found[f].qz - n.qz) <= e) {
        if (n.d2 < found[f].d2) found[f] = n;
        same = true;
      }
    }
    if (!same) found[nf++] = n;
    if (nf > max_hits) {  // keep the nearest: the farthest goes
      int far = 0;
      for (int f = 1; f < nf; ++f) {
        if (found[f].d2 > found[far].d2) far = f;
      }
      found[far] = found[nf - 1];
      --nf;
    }
  }
  if (inside) {  // pushed out through the nearest surface
    found[0] = best;
    nf = 1;
  }
  const double er_x = rho > 0.0 ? c.x / rho : 1.0, er_y = rho > 0.0 ? c.y / rho : 0.0;
  for (int f = 0; f < nf; ++f) {
    const Near& n = found[f];
    const double dist = std::sqrt(n.d2);
    const ProfilePoint a = profile_[n.edge], b = profile_[n.edge + 1];
    const double len = std::hypot(b.r - a.r, b.z - a.z);
    double nr = (b.z - a.z) / len, nz = -(b.r - a.r) / len;  // outward normal of a CCW edge
    if (dist > 1e-12 * (1.0 + r)) {
      const double sgn = inside ? -1.0 : 1.0;
      nr = sgn * (pr - n.qr) / dist;
      nz = sgn * (pz - n.qz) / dist;
    }
    out[f].point = {n.qr * er_x, n.qr * er_y, n.qz};
    out[f].normal = {nr * er_x, nr * er_y, nz};
    out[f].overlap = inside ? r + dist : r - dist;
    out[f].feature = static_cast<std::int32_t>(n.edge);
  }
  return nf;
}

}  // namespace icedem
