#include "icedem/core/timestep.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <vector>

#include "icedem/core/simulation.hpp"

namespace icedem {

std::string TimeStepEstimate::describe() const {
  return fmt::format("time step {:.4g} s = {} x critical {:.4g} s ({} mode of particle {})", dt,
                     safety, critical, rotational ? "rotational" : "translational", particle);
}

TimeStepEstimate auto_time_step(const Simulation& sim, double safety) {
  const ParticleStore& ps = sim.particles;
  const std::size_t n = ps.size();
  const SimulationParams& prm = sim.params();
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  // bonds
  const ParallelBondLaw& bl = prm.bond;
  for (std::size_t b = 0; b < sim.bonds.size(); ++b) {
    if (sim.bonds.state[b] != BondState::intact) continue;
    const double k_bend = bl.bending_stiffness(sim.bonds.radius[b]);
    const double k_twist = bl.twisting_stiffness(sim.bonds.radius[b]);
    for (std::uint32_t p : {sim.bonds.i[b], sim.bonds.j[b]}) {
      kt[p] += std::max(bl.kn, bl.ks);
      kr[p] += std::max(k_bend + bl.ks * ps.r[p] * ps.r[p], k_twist);
    }
  }
  // contacts (every candidate pair counted as touching)
  const LinearContactLaw& cl = prm.contact;
  for (std::size_t k = 0; k < sim.neighbors.size(); ++k) {
    for (std::uint32_t p : {sim.neighbors.pi[k], sim.neighbors.pj[k]}) {
      kt[p] += std::max(cl.kn, cl.ks);
      kr[p] += cl.ks * ps.r[p] * ps.r[p];
    }
  }
  double kw = 0.0, kws = 0.0;
  for (const auto& s : sim.structures) {
    kw = std::max(kw, std::max(s.contact.kn, s.contact.ks));
    kws = std::max(kws, s.contact.ks);
  }
  TimeStepEstimate est;
  est.safety = safety;
  double worst = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    const double wt = 2.0 * (kt[p] + kw) * ps.inv_m[p];
    const double wr = 2.0 * (kr[p] + kws * ps.r[p] * ps.r[p]) * ps.inv_i[p];
    if (wt > worst) {
      worst = wt;
      est.particle = ps.id[p];
      est.rotational = false;
    }
    if (wr > worst) {
      worst = wr;
      est.particle = ps.id[p];
      est.rotational = true;
    }
  }
  est.critical = worst > 0.0 ? 2.0 / std::sqrt(worst) : 1e-3;
  est.dt = safety * est.critical;
  return est;
}

}  // namespace icedem
