#include "icedem/engine/timestep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "icedem/engine/simulation.hpp"

namespace icedem {

std::string TimeStepEstimate::describe() const {
  const char* what =
      limit == StepLimit::contact_duration
          ? "contact duration / steps per contact"
          : (limit == StepLimit::rotation ? "rotational stability" : "translational stability");
  return fmt::format(
      "time step {:.4g} s, limited by {} (stability limit {:.4g} s x safety {}, shortest "
      "contact {:.4g} s / {} steps; stiffest particle {})",
      dt, what, critical, safety, contact_time, steps_per_contact, particle);
}

namespace {
// Accumulates Gershgorin row sums of M^-1/2 K M^-1/2 for one spring between particles p and q
// (normal stiffness kn, shear ks, rotational kr) into the rows of p.
struct Rows {
  std::vector<double> t, r;  // translational and rotational row bounds [1/s^2]
  void add(const ParticleStore& ps, std::uint32_t p, std::uint32_t q, double kn, double ks,
           double kr) {
    const double k = std::max(kn, ks);
    const double mp = ps.m[p], mq = ps.m[q], ip = ps.inertia(p), iq = ps.inertia(q);
    const double rp = ps.r[p], rq = ps.r[q];
    t[p] += k / mp + k / std::sqrt(mp * mq) + ks * rp / std::sqrt(mp * ip) +
            ks * rq / std::sqrt(mp * iq);
    r[p] += (kr + ks * rp * rp) / ip + (kr + ks * rp * rq) / std::sqrt(ip * iq) +
            ks * rp / std::sqrt(ip * mp) + ks * rp / std::sqrt(ip * mq);
  }
};
}  // namespace

TimeStepEstimate auto_time_step(const Simulation& sim, double safety, int steps_per_contact) {
  const ParticleStore& ps = sim.particles;
  const std::size_t n = ps.size();
  const SimulationParams& prm = sim.params();
  Rows rows{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  std::vector<int> contacts(n, 0);
  const ParallelBondLaw& bl = prm.bond;
  for (std::size_t b = 0; b < sim.bonds.size(); ++b) {
    if (sim.bonds.state[b] != BondState::intact) continue;
    const double rb = sim.bonds.radius[b];
    const double kr = std::max(bl.bending_stiffness(rb), bl.twisting_stiffness(rb));
    const std::uint32_t i = sim.bonds.i[b], j = sim.bonds.j[b];
    rows.add(ps, i, j, bl.kn, bl.ks, kr);
    rows.add(ps, j, i, bl.kn, bl.ks, kr);
  }
  const LinearContactLaw& cl = prm.contact;
  for (std::size_t k = 0; k < sim.neighbors.size(); ++k) {
    const std::uint32_t i = sim.neighbors.pair_i[k], j = sim.neighbors.pair_j[k];
    rows.add(ps, i, j, cl.kn, cl.ks, 0.0);
    rows.add(ps, j, i, cl.kn, cl.ks, 0.0);
    ++contacts[i];
    ++contacts[j];
  }
  double kw = 0.0, kws = 0.0, zeta = std::max(cl.zeta, bl.zeta);
  for (const auto& s : sim.structures) {
    kw = std::max(kw, std::max(s.contact.kn, s.contact.ks));
    kws = std::max(kws, s.contact.ks);
    zeta = std::max(zeta, s.contact.zeta);
  }
  TimeStepEstimate est;
  est.safety = safety;
  est.steps_per_contact = steps_per_contact;
  double worst = 0.0, m_min = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < n; ++p) {
    // a particle with no contact candidate now may still collide with one like itself
    if (contacts[p] == 0)
      rows.add(ps, static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(p), cl.kn, cl.ks, 0.0);
    const double ip = ps.inertia(p), rp = ps.r[p];
    const double wt = rows.t[p] + kw / ps.m[p] + kws * rp / std::sqrt(ps.m[p] * ip);
    const double wr = rows.r[p] + kws * rp * rp / ip + kws * rp / std::sqrt(ip * ps.m[p]);
    if (wt > worst) {
      worst = wt;
      est.particle = ps.id[p];
      est.limit = StepLimit::translation;
    }
    if (wr > worst) {
      worst = wr;
      est.particle = ps.id[p];
      est.limit = StepLimit::rotation;
    }
    m_min = std::min(m_min, ps.m[p]);
  }
  const double damping_factor = std::sqrt(1.0 + zeta * zeta) - zeta;
  est.critical = worst > 0.0 ? 2.0 * damping_factor / std::sqrt(worst) : 1e-3;
  est.dt = safety * est.critical;
  // shortest collision: two of the lightest particles (m_eff = m / 2), or one against a structure
  double t_contact = std::numeric_limits<double>::infinity();
  if (n > 0 && cl.kn > 0.0) t_contact = std::numbers::pi * std::sqrt(0.5 * m_min / cl.kn);
  if (n > 0 && kw > 0.0) t_contact = std::min(t_contact, std::numbers::pi * std::sqrt(m_min / kw));
  est.contact_time = t_contact;
  if (steps_per_contact > 0 && t_contact / steps_per_contact < est.dt) {
    est.dt = t_contact / steps_per_contact;
    est.limit = StepLimit::contact_duration;
  }
  return est;
}

TimeStepEstimate choose_time_step(Simulation& sim, double requested, double safety,
                                  bool allow_unstable, const std::string& what) {
  if (requested > 0.0) sim.set_dt(requested);
  sim.prepare();
  const TimeStepEstimate est = auto_time_step(sim, safety);
  if (requested <= 0.0) {
    sim.set_dt(est.dt);
  } else if (requested > est.critical && !allow_unstable) {
    throw UnstableTimeStep(
        fmt::format("{:.4g} s exceeds this {}'s stability limit {:.4g} s (the "
                    "automatic choice is {:.4g} s)",
                    requested, what, est.critical, est.dt));
  }
  return est;
}

}  // namespace icedem
