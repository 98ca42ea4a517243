// Snapshots of the simulation as VTK XML PolyData (.vtp) and ParaView collections (.pvd) that
// list them as a time series.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "icedem/engine/simulation.hpp"

namespace icedem {

// Writes one snapshot of the simulation as VTK XML PolyData (.vtp).
// Points: particle centres [m]. Cells: one vertex per particle (Verts, in particle order), then
// one line per bond (Lines, in bond order, from particle i to particle j).
// Point data: "id" (UInt32, stable id), "radius" [m] (Float64), "velocity" [m/s] (3 components),
//   "angular_velocity" [rad/s] (3), "displacement" [m] (x - x0, 3), "broken_bonds" (Int32: the
//   number of the particle's bonds whose state is broken).
// Cell data (one value per cell, particle vertices first, then bonds): "kind" (UInt8: 0 particle,
//   1 bond), "bond_state" (Int8: -1 for particle vertices, 0 intact, 1 broken),
//   "bond_normal_force" [N] (Float64, tension positive; 0 for vertices and broken bonds).
// Field data: "TimeValue" (Float64, one value: sim.time() [s]).
// Floating-point arrays are Float64, connectivity and offsets Int64. Every array is written in
// VTK's inline "binary" format: base64 of a UInt64 byte count followed by the raw little-endian
// data, as one base64 stream (header_type="UInt64", byte_order="LittleEndian").
// The file is written to path + ".tmp", which is then renamed onto path: a reader never sees a
// partly written snapshot. Throws std::runtime_error naming the file when it cannot be written
// (the .tmp file is removed), or when the simulation's stores are inconsistent (a bond naming a
// particle that does not exist, per-particle arrays of different lengths).
void write_vtp(const std::filesystem::path& path, const Simulation& sim);

struct PvdEntry {
  double time;       // [s]
  std::string file;  // relative to the .pvd's folder
};

// Writes a ParaView collection (.pvd) listing the snapshots in the given order, each as a
// DataSet with timestep= its time (written with round-trip precision) and file= its file (XML
// escaped). Atomic as write_vtp is; throws std::runtime_error naming the file likewise.
void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries);

// Standard base64 (RFC 4648, alphabet A-Z a-z 0-9 + /, '=' padding, no line breaks).
[[nodiscard]] std::string base64_encode(std::span<const std::byte> bytes);

}  // namespace icedem
