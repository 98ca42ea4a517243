#include "icedem/generate/bench_sheet.hpp"

#include <random>

#include "icedem/generate/bonding.hpp"
#include "icedem/generate/sheet.hpp"
#include "icedem/math/uniform.hpp"

namespace icedem {

std::unique_ptr<Simulation> make_bench_sheet(const BenchSheetSpec& spec) {
  constexpr double d = 0.032;
  SimulationParams prm;
  prm.contact = {2.5e6, 2.5e5, 0.5, 0.0};
  prm.bond = {2.5e6, 2.5e5, 1e30, 1e30, 0.0};
  prm.threads = spec.threads;
  auto sim = std::make_unique<Simulation>(prm);
  SheetSpec sheet;
  sheet.length = spec.nx * d;
  sheet.width = spec.ny * d;
  sheet.thickness = d;
  sheet.diameter = d;
  sheet.density = 920.0;
  make_sheet(sheet, sim->particles);
  bond_touching_pairs(sim->particles, sim->bonds, 1e-6 * d);
  std::mt19937_64 gen(spec.seed);
  auto uniform = [&gen] { return uniform_pm1(gen) * 1e-3; };  // [-1, 1) mm/s
  ParticleStore& ps = sim->particles;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const int c = static_cast<int>(p % static_cast<std::size_t>(spec.nx));
    const int r = static_cast<int>(p / static_cast<std::size_t>(spec.nx));
    if (c == 0 || r == 0 || c == spec.nx - 1 || r == spec.ny - 1) {
      ps.held[p] = dof::all;
    } else {
      ps.v[p] = {uniform(), uniform(), uniform()};
    }
  }
  sim->set_dt(1e-5);
  sim->prepare();
  return sim;
}

}  // namespace icedem
