// Writes a small known simulation as VTK snapshots for tests/io/read_vtp.py to read back with
// VTK's own reader: FOLDER/sample.vtp and FOLDER/more/sample_1.vtp, the collection
// FOLDER/sample.pvd that lists them, and FOLDER/expected.json with the values every array of each
// snapshot should hold (computed here from the simulation's state, not by the writer).
//
// usage: icedem_vtk_sample FOLDER
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "icedem/engine/simulation.hpp"
#include "icedem/io/vtk.hpp"
#include "io/sample_scene.hpp"

namespace {

using icedem::BondState;
using icedem::Vec3;
using nlohmann::json;

json vec3s(const std::vector<Vec3>& u) {
  json a = json::array();
  for (const Vec3& e : u) a.push_back({e.x, e.y, e.z});
  return a;
}

// What write_vtp should have written for sim, as JSON.
json expected(const icedem::Simulation& sim, const std::string& file) {
  const icedem::ParticleStore& ps = sim.particles;
  const icedem::BondStore& bs = sim.bonds;
  const std::size_t n = ps.size(), nb = bs.size();
  std::vector<Vec3> displacement;
  for (std::size_t k = 0; k < n; ++k) displacement.push_back(ps.x[k] - ps.x0[k]);
  std::vector<int> broken(n, 0), kind, state;
  std::vector<double> force;
  json lines = json::array();
  for (std::size_t k = 0; k < n; ++k) {
    kind.push_back(0);
    state.push_back(-1);
    force.push_back(0.0);
  }
  for (std::size_t b = 0; b < nb; ++b) {
    const bool is_broken = bs.state[b] == BondState::broken;
    if (is_broken) ++broken[bs.i[b]], ++broken[bs.j[b]];
    lines.push_back({bs.i[b], bs.j[b]});
    kind.push_back(1);
    state.push_back(is_broken ? 1 : 0);
    force.push_back(is_broken ? 0.0 : bs.fn[b]);
  }
  return {{"file", file},
          {"time", sim.time()},
          {"points", vec3s(ps.x)},
          {"lines", lines},
          {"point_data",
           {{"id", ps.id},
            {"radius", ps.r},
            {"velocity", vec3s(ps.v)},
            {"angular_velocity", vec3s(ps.w)},
            {"displacement", vec3s(displacement)},
            {"broken_bonds", broken}}},
          {"cell_data", {{"kind", kind}, {"bond_state", state}, {"bond_normal_force", force}}}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: icedem_vtk_sample FOLDER\n";
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir / "more");

    const auto scene = icedem::testing::sample_scene();
    icedem::Simulation& sim = *scene;

    std::vector<icedem::PvdEntry> series;
    json snapshots = json::array();
    for (int s = 0; s < 20; ++s) sim.step();
    icedem::write_vtp(dir / "sample.vtp", sim);
    series.push_back({sim.time(), "sample.vtp"});
    snapshots.push_back(expected(sim, "sample.vtp"));

    // a break by hand: the store keeps the bond's last normal force, the file must show 0
    sim.bonds.state[1] = BondState::broken;
    sim.rebuild_neighbors();
    for (int s = 0; s < 15; ++s) sim.step();
    icedem::write_vtp(dir / "more" / "sample_1.vtp", sim);
    series.push_back({sim.time(), "more/sample_1.vtp"});
    snapshots.push_back(expected(sim, "more/sample_1.vtp"));

    icedem::write_pvd(dir / "sample.pvd", series);
    std::ofstream out(dir / "expected.json");
    out << json{{"snapshots", snapshots}}.dump(1) << "\n";
    if (!out) throw std::runtime_error("cannot write " + (dir / "expected.json").string());
    std::cout << "wrote " << series.size() << " snapshots to " << dir.string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "icedem_vtk_sample: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
