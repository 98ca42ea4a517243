// The bonded-sheet benchmark workload, shared by `icedem bench`, bench/ and the tests.
//
// A single-layer square-packed sheet of nx x ny touching spheres (D = 0.032 m, 920 kg/m^3,
// Kn = 2.5e6 N/m, Ks = 2.5e5 N/m), every nearest-neighbour pair bonded with unbreakable bonds,
// gravity on, edge particles held, uniform random initial velocities in +-1 mm/s from a fixed
// seed, dt = 1e-5 s, no damping: the same workload as the peer scripts.
#pragma once

#include <cstdint>
#include <memory>

#include "icedem/engine/simulation.hpp"

namespace icedem {

struct BenchSheetSpec {
  int nx = 200, ny = 200;
  std::uint64_t seed = 12345;
  int threads = 0;
};

std::unique_ptr<Simulation> make_bench_sheet(const BenchSheetSpec& spec);

}  // namespace icedem
