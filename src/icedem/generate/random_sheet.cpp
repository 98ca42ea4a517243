#include "icedem/generate/random_sheet.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "icedem/math/uniform.hpp"

namespace icedem {

namespace {

// A uniform grid of cells of the largest diameter, rebuilt from the positions on demand.
class Grid {
 public:
  Grid(const Rectangle& rect, double cell) : rect_(rect), cell_(cell) {
    nx_ = std::max(1, static_cast<int>((rect.x1 - rect.x0) / cell));
    ny_ = std::max(1, static_cast<int>((rect.y1 - rect.y0) / cell));
  }
  void build(const PlanarDiscs& d) {
    const std::size_t n = d.x.size();
    start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    cell_of_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      cell_of_[k] = index(cx(d.x[k]), cy(d.y[k]));
      ++start_[cell_of_[k] + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    items_.resize(n);
    fill_.assign(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
      items_[fill_[cell_of_[k]]++] = static_cast<std::uint32_t>(k);
  }
  // calls f(j) for every disc j in the cells within `reach` cells of (x, y), ascending cells
  template <typename F>
  void near(double x, double y, int reach, F&& f) const {
    const int ix = cx(x), iy = cy(y);
    for (int jy = std::max(0, iy - reach); jy <= std::min(ny_ - 1, iy + reach); ++jy) {
      for (int jx = std::max(0, ix - reach); jx <= std::min(nx_ - 1, ix + reach); ++jx) {
        const std::size_t c = index(jx, jy);
        for (std::uint32_t m = start_[c]; m < start_[c + 1]; ++m) f(items_[m]);
      }
    }
  }

 private:
  [[nodiscard]] int cx(double x) const {
    return std::clamp(static_cast<int>((x - rect_.x0) / cell_), 0, nx_ - 1);
  }
  [[nodiscard]] int cy(double y) const {
    return std::clamp(static_cast<int>((y - rect_.y0) / cell_), 0, ny_ - 1);
  }
  [[nodiscard]] std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * nx_ + ix;
  }
  Rectangle rect_;
  double cell_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> start_, fill_, items_, cell_of_;
};

class Packer {
 public:
  Packer(const RandomLayerSpec& spec, PlanarDiscs& d)
      : s_(spec), d_(d), grid_(spec.rect, spec.diameter * (1.0 + spec.size_dispersion)) {}

  // Overlaps relaxed away while the discs grow from `scale` of their size (pairs pushed apart by
  // their overlap, Gauss-Seidel in index order), then at full size until the largest overlap is
  // below kOverlap D (true) or `passes` have run (false; worst_ is then the largest overlap).
  bool relax(double scale, int passes) {
    for (int pass = 0; pass < passes; ++pass) {
      scale = std::min(1.0, scale * 1.02);
      worst_ = push_apart(scale);
      if (scale == 1.0 && worst_ < kOverlap * s_.diameter) return true;
    }
    return false;
  }

  // Removes one disc of each pair overlapping by more than half the largest overlap (the later
  // one): where the sheet is too narrow for the fill, the relaxation jams.
  void remove_overlaps() {
    grid_.build(d_);
    const std::size_t n = d_.x.size();
    std::vector<bool> gone(n, false);
    for (std::uint32_t i = 0; i < n; ++i) {
      if (gone[i]) continue;
      grid_.near(d_.x[i], d_.y[i], 1, [&](std::uint32_t j) {
        if (j > i && !gone[j] && gap(i, j) < -0.5 * worst_) gone[j] = true;
      });
    }
    compact(gone);
  }

  // Keeps only the largest cluster of discs joined by contacts (gap below kContact D): a disc or a
  // few that the contact pass could not attach to the rest would float free of the bonded sheet.
  void keep_largest_cluster() {
    grid_.build(d_);
    const std::size_t n = d_.x.size();
    std::vector<std::uint32_t> parent(n);
    for (std::uint32_t k = 0; k < n; ++k) parent[k] = k;
    const auto find = [&](std::uint32_t a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    for (std::uint32_t i = 0; i < n; ++i) {
      grid_.near(d_.x[i], d_.y[i], 1, [&](std::uint32_t j) {
        if (j > i && gap(i, j) <= kContact * s_.diameter) parent[find(i)] = find(j);
      });
    }
    std::vector<std::uint32_t> size(n, 0);
    for (std::uint32_t k = 0; k < n; ++k) ++size[find(k)];
    const auto largest = static_cast<std::uint32_t>(std::max_element(size.begin(), size.end()) -
                                                    size.begin());  // the first of the largest
    std::vector<bool> gone(n);
    for (std::uint32_t k = 0; k < n; ++k) gone[k] = find(k) != largest;
    compact(gone);
  }

  void compact(const std::vector<bool>& gone) {
    std::size_t m = 0;
    for (std::size_t k = 0; k < gone.size(); ++k) {
      if (gone[k]) continue;
      d_.x[m] = d_.x[k];
      d_.y[m] = d_.y[k];
      d_.r[m] = d_.r[k];
      ++m;
    }
    d_.x.resize(m);
    d_.y.resize(m);
    d_.r.resize(m);
  }

  // Every disc with fewer than two contacts (gap below kContact D) moves, without breaking its
  // contact or making an overlap, until it has two: one with none moves straight towards its
  // nearest neighbour, one with one rolls around it towards the nearer of the discs it can
  // reach. Repeated in index order until nothing moves.
  void close_gaps() {
    for (int pass = 0; pass < 8; ++pass) {
      grid_.build(d_);
      bool moved = false;
      for (std::uint32_t i = 0; i < d_.x.size(); ++i) moved = settle(i) || moved;
      if (!moved) return;
    }
  }

 private:
  static constexpr double kOmega = 1.6;      // over-relaxation of the push
  static constexpr double kOverlap = 1e-10;  // of D
  static constexpr double kContact = 1e-9;   // of D

  void clamp(std::uint32_t k, double scale) {
    const double r = scale * d_.r[k];
    d_.x[k] = std::clamp(d_.x[k], s_.rect.x0 + r, s_.rect.x1 - r);
    d_.y[k] = std::clamp(d_.y[k], s_.rect.y0 + r, s_.rect.y1 - r);
  }

  double push_apart(double scale) {
    for (std::uint32_t k = 0; k < d_.x.size(); ++k) clamp(k, scale);
    grid_.build(d_);
    double worst = 0.0;
    const std::size_t n = d_.x.size();
    for (std::uint32_t i = 0; i < n; ++i) {
      grid_.near(d_.x[i], d_.y[i], 1, [&](std::uint32_t j) {
        if (j <= i) return;
        const double dx = d_.x[j] - d_.x[i], dy = d_.y[j] - d_.y[i];
        const double contact = scale * (d_.r[i] + d_.r[j]);
        const double dist2 = dx * dx + dy * dy;
        if (dist2 >= contact * contact) return;
        const double dist = std::sqrt(dist2);
        const double overlap = contact - dist;
        worst = std::max(worst, overlap);
        double nx = 1.0, ny = 0.0;
        if (dist > 0.0) {
          nx = dx / dist;
          ny = dy / dist;
        }
        const double half = 0.5 * kOmega * overlap;
        d_.x[i] -= half * nx;
        d_.y[i] -= half * ny;
        d_.x[j] += half * nx;
        d_.y[j] += half * ny;
        clamp(i, scale);
        clamp(j, scale);
      });
    }
    return worst;
  }

  [[nodiscard]] double gap(std::uint32_t i, std::uint32_t j) const {
    return std::hypot(d_.x[j] - d_.x[i], d_.y[j] - d_.y[i]) - d_.r[i] - d_.r[j];
  }

  // the discs touching i, up to two, and the nearest other one
  bool settle(std::uint32_t i) {
    const double tol = kContact * s_.diameter;
    std::uint32_t touching[2] = {0, 0};
    int contacts = 0;
    std::uint32_t nearest = i;
    double nearest_gap = 0.0;
    grid_.near(d_.x[i], d_.y[i], 3, [&](std::uint32_t j) {
      if (j == i) return;
      const double g = gap(i, j);
      if (g <= tol) {
        if (contacts < 2) touching[contacts] = j;
        ++contacts;
      } else if (nearest == i || g < nearest_gap) {
        nearest = j;
        nearest_gap = g;
      }
    });
    if (contacts >= 2) return false;
    const double old_x = d_.x[i], old_y = d_.y[i];
    if (contacts == 0) {
      if (nearest == i) return false;
      if (translate_towards(i, nearest)) roll_around(i, last_hit_);
    } else {
      roll_around(i, touching[0]);
    }
    if (!allowed(i)) {  // a safeguard: a move that leaves the rectangle or overlaps is undone
      d_.x[i] = old_x;
      d_.y[i] = old_y;
      return false;
    }
    return d_.x[i] != old_x || d_.y[i] != old_y;
  }

  [[nodiscard]] bool allowed(std::uint32_t i) const {
    const double r = d_.r[i];
    if (d_.x[i] < s_.rect.x0 + r * (1.0 - 1e-12) || d_.x[i] > s_.rect.x1 - r * (1.0 - 1e-12) ||
        d_.y[i] < s_.rect.y0 + r * (1.0 - 1e-12) || d_.y[i] > s_.rect.y1 - r * (1.0 - 1e-12)) {
      return false;
    }
    bool ok = true;
    grid_.near(d_.x[i], d_.y[i], 3, [&](std::uint32_t j) {
      if (j != i && gap(i, j) < -kOverlap * s_.diameter) ok = false;
    });
    return ok;
  }

  // Moves i along the line to j until it touches a disc (or a wall); true if it touches one.
  bool translate_towards(std::uint32_t i, std::uint32_t j) {
    const double ri = d_.r[i], px = d_.x[i], py = d_.y[i];
    double ux = d_.x[j] - px, uy = d_.y[j] - py;
    const double len = std::hypot(ux, uy);
    ux /= len;
    uy /= len;
    // the wall limits
    double tmax = s_.diameter;  // at most one D: the obstacles searched lie within reach
    if (ux > 0) tmax = std::min(tmax, (s_.rect.x1 - ri - px) / ux);
    if (ux < 0) tmax = std::min(tmax, (s_.rect.x0 + ri - px) / ux);
    if (uy > 0) tmax = std::min(tmax, (s_.rect.y1 - ri - py) / uy);
    if (uy < 0) tmax = std::min(tmax, (s_.rect.y0 + ri - py) / uy);
    double best = tmax;
    std::uint32_t hit = i;
    grid_.near(px, py, 3, [&](std::uint32_t k) {
      if (k == i) return;
      // |p + t u - c|^2 = R^2, the smaller root
      const double R = ri + d_.r[k];
      const double wx = px - d_.x[k], wy = py - d_.y[k];
      const double b = wx * ux + wy * uy, c = wx * wx + wy * wy - R * R;
      const double disc = b * b - c;
      if (disc < 0.0) return;
      const double t = -b - std::sqrt(disc);
      if (t >= 0.0 && t < best) {
        best = t;
        hit = k;
      }
    });
    best = std::max(0.0, best);
    d_.x[i] = px + best * ux;
    d_.y[i] = py + best * uy;
    if (hit == i) return false;
    // exact contact: place i at distance ri + rk from k's centre along the line between them
    place_at_contact(i, hit);
    last_hit_ = hit;
    return true;
  }

  void place_at_contact(std::uint32_t i, std::uint32_t k) {
    const double dx = d_.x[i] - d_.x[k], dy = d_.y[i] - d_.y[k];
    const double dist = std::hypot(dx, dy), R = d_.r[i] + d_.r[k];
    d_.x[i] = d_.x[k] + dx * (R / dist);
    d_.y[i] = d_.y[k] + dy * (R / dist);
  }

  // Rolls i around a (keeping contact) in the direction that reaches another disc first, if a
  // wall does not come first either way.
  void roll_around(std::uint32_t i, std::uint32_t a) {
    constexpr double two_pi = 2.0 * std::numbers::pi;
    const double ri = d_.r[i], ax = d_.x[a], ay = d_.y[a];
    const double R = ri + d_.r[a];
    const double theta0 = std::atan2(d_.y[i] - ay, d_.x[i] - ax);
    // angular travel to the first disc and the first wall, counter-clockwise (0) and clockwise (1)
    double disc_travel[2] = {two_pi, two_pi}, wall_travel[2] = {two_pi, two_pi};
    std::uint32_t disc_hit[2] = {i, i};
    const auto event = [&](double phi, bool is_wall, std::uint32_t k) {
      double ccw = std::fmod(phi - theta0, two_pi);
      if (ccw < 0.0) ccw += two_pi;
      const double cw = ccw > 0.0 ? two_pi - ccw : 0.0;
      const double t[2] = {ccw, cw};
      for (int dir = 0; dir < 2; ++dir) {
        if (is_wall) {
          wall_travel[dir] = std::min(wall_travel[dir], t[dir]);
        } else if (t[dir] < disc_travel[dir]) {
          disc_travel[dir] = t[dir];
          disc_hit[dir] = k;
        }
      }
    };
    grid_.near(ax, ay, 3, [&](std::uint32_t k) {
      if (k == i || k == a) return;
      // the points of the circle |p - a| = R at distance ri + rk from k
      const double dx = d_.x[k] - ax, dy = d_.y[k] - ay;
      const double dist = std::hypot(dx, dy), Rk = ri + d_.r[k];
      if (dist >= R + Rk || dist <= std::fabs(R - Rk)) return;
      const double cos_half = (R * R + dist * dist - Rk * Rk) / (2.0 * R * dist);
      const double half = std::acos(std::clamp(cos_half, -1.0, 1.0));
      const double base = std::atan2(dy, dx);
      event(base + half, false, k);
      event(base - half, false, k);
    });
    // the walls: where the centre's circle crosses x = x0 + ri etc.
    const auto wall = [&](double offset, bool vertical) {  // offset of the wall from a's centre
      if (std::fabs(offset) >= R) return;
      const double c = std::acos(offset / R);
      if (vertical) {  // x - ax = offset: phi = +-acos(offset / R)
        event(c, true, i);
        event(-c, true, i);
      } else {  // y - ay = offset: phi = pi/2 -+ acos(offset / R)
        event(0.5 * std::numbers::pi - c, true, i);
        event(0.5 * std::numbers::pi + c, true, i);
      }
    };
    wall(s_.rect.x0 + ri - ax, true);
    wall(s_.rect.x1 - ri - ax, true);
    wall(s_.rect.y0 + ri - ay, false);
    wall(s_.rect.y1 - ri - ay, false);
    int dir = -1;
    for (int k = 0; k < 2; ++k) {
      if (disc_hit[k] != i && disc_travel[k] <= wall_travel[k] &&
          (dir < 0 || disc_travel[k] < disc_travel[dir])) {
        dir = k;
      }
    }
    if (dir < 0) return;
    const double phi = theta0 + (dir == 0 ? disc_travel[0] : -disc_travel[1]);
    d_.x[i] = ax + R * std::cos(phi);
    d_.y[i] = ay + R * std::sin(phi);
  }

  const RandomLayerSpec& s_;
  PlanarDiscs& d_;
  Grid grid_;
  std::uint32_t last_hit_ = 0;
  double worst_ = 0.0;
};

}  // namespace

PlanarDiscs random_layer(const RandomLayerSpec& spec) {
  const double d = spec.diameter, s = spec.size_dispersion;
  const Rectangle& rect = spec.rect;
  if (!(d > 0.0) || !(s >= 0.0 && s < 0.5)) {
    throw std::invalid_argument("random packing needs D > 0 and a size dispersion in [0, 0.5)");
  }
  if (!(rect.x1 - rect.x0 >= 2.0 * d) || !(rect.y1 - rect.y0 >= 2.0 * d)) {
    throw std::invalid_argument(
        "random packing needs a sheet at least 2 D long and wide (to triangulate it)");
  }
  // E[(1 + s u)^2] = 1 + s^2 / 3
  const double mean_area = std::numbers::pi * 0.25 * d * d * (1.0 + s * s / 3.0);
  const auto n =
      static_cast<std::size_t>(std::max(3.0, std::round(kRandomFill * rect.area() / mean_area)));
  PlanarDiscs discs;
  discs.x.resize(n);
  discs.y.resize(n);
  discs.r.resize(n);
  std::mt19937_64 gen(spec.seed);
  for (std::size_t k = 0; k < n; ++k)
    discs.r[k] = 0.5 * d * (1.0 + s * (2.0 * uniform01(gen) - 1.0));
  // stratified: one centre uniformly in each cell of a grid of about n cells, the cells taken in
  // a random order (a density uniform at large scales: the relaxation then needs to move discs
  // only locally)
  const double lx = rect.x1 - rect.x0, ly = rect.y1 - rect.y0;
  const auto cols = static_cast<std::size_t>(std::max(1.0, std::ceil(std::sqrt(n * lx / ly))));
  const std::size_t rows = (n + cols - 1) / cols;
  std::vector<std::size_t> cells(cols * rows);
  for (std::size_t c = 0; c < cells.size(); ++c) cells[c] = c;
  for (std::size_t c = cells.size() - 1; c > 0; --c) {  // Fisher-Yates
    std::swap(cells[c],
              cells[static_cast<std::size_t>(uniform01(gen) * static_cast<double>(c + 1))]);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t cx = cells[k] % cols, cy = cells[k] / cols;
    discs.x[k] =
        rect.x0 + lx * (static_cast<double>(cx) + uniform01(gen)) / static_cast<double>(cols);
    discs.y[k] =
        rect.y0 + ly * (static_cast<double>(cy) + uniform01(gen)) / static_cast<double>(rows);
  }
  Packer p(spec, discs);
  // the few discs a jam keeps overlapping go, until the rest relaxes (at most 20 rounds)
  for (int round = 0; round < 20 && !p.relax(round == 0 ? 0.5 : 1.0, round == 0 ? 3000 : 500);
       ++round) {
    p.remove_overlaps();
  }
  p.close_gaps();
  p.keep_largest_cluster();
  return discs;
}

}  // namespace icedem
