// Breaking length (docs/models.md, "Breaking events and the breaking length"): the distance from
// the structure's waterline to the crack that frees each broken piece, from breaks.csv and the
// sheet's bond graph.
//
// The bond graph is the model's (rebuilt from the scenario). A breaking event is a bond break that
// splits a connected part of the sheet into the intact sheet (the part with more than half of the
// sheet's particles) and a piece of at least `min_piece` particles: the break that frees the
// piece. Pieces of fewer particles (single particles at the contact) are counted, not measured.
// The crack of the event is every broken bond, up to and including that break, between the piece
// and the intact sheet. Its breaking length is the largest distance, along the drive direction,
// from the structure's waterline surface to a break of the crack in front of the structure:
// for a break at p and the structure's axis at c (at the time of the event), with a = (p - c) . d
// along the drive and b = |(p - c) x d| across it, breaks with b <= R (R the waterline radius)
// measure a - sqrt(R^2 - b^2). An event whose crack has no break in front of the structure has no
// length.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "icedem/io/records.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem {

// Where the structure's waterline is: its axis at t = 0 and its velocity (horizontal parts are
// used), the unit drive direction and the waterline radius.
struct WaterlineGeometry {
  Vec3 position, velocity, drive;
  double radius = 0.0;
};

struct BreakingEvent {
  double time = 0.0;         // of the break that freed the piece [s]
  std::size_t piece = 0;     // particles in the piece
  std::size_t crack = 0;     // broken bonds between the piece and the sheet
  std::size_t in_front = 0;  // of them in front of the structure (b <= R)
  double length = NAN;       // the breaking length [m]; NaN when none is in front
};

struct BreakingLengths {
  std::size_t particles = 0;          // of the sheet
  std::size_t min_piece = 2;          // the smallest piece that is an event
  std::vector<BreakingEvent> events;  // in the order of time
  std::size_t small_pieces = 0;       // freed pieces of fewer than min_piece particles
  std::vector<double> lengths;        // of the events that have one [m]
  double median = NAN;                // of `lengths` [m]
};

// Throws InputError (naming `file`) when a break names a bond the graph does not have.
BreakingLengths breaking_lengths(std::size_t particles, const std::vector<std::uint32_t>& bond_i,
                                 const std::vector<std::uint32_t>& bond_j,
                                 const BreakRecord& breaks, const WaterlineGeometry& g,
                                 const std::string& file, std::size_t min_piece = 2);

}  // namespace icedem
