// A structure the particles push on: a shape, its prescribed motion, its contact law, and the
// load the particles exert on it.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "icedem/geometry/mesh.hpp"
#include "icedem/geometry/plane.hpp"
#include "icedem/geometry/revolved.hpp"
#include "icedem/geometry/rod.hpp"
#include "icedem/models/linear_contact.hpp"
#include "icedem/models/spring_mount.hpp"

namespace icedem {

// new shapes go at the end: a checkpoint stores the index
using Shape = std::variant<Plane, Revolved, TriangleMesh, Rod>;

// Contact history of one particle-structure contact slot.
struct WallSlot {
  std::int32_t feature = -1;  // -1: empty
  Vec3 xi;                    // tangential spring displacement [m]
};

struct Structure {
  std::string name;
  Shape shape;
  Vec3 position;             // current position of the shape's local origin [m]
  Vec3 velocity;             // prescribed translational velocity (of the mount, if any) [m/s]
  LinearContactLaw contact;  // particle-structure contact law
  // load exerted by the particles during the last step
  Vec3 force;                  // [N]
  Vec3 moment;                 // about `position` [N m]
  std::uint64_t contacts = 0;  // number of particle contacts in the last step
  // per-particle contact history: slots [p * max_hits, (p + 1) * max_hits)
  std::vector<WallSlot> slots;
  // on springs (mount.active()): `velocity` is the mount's, which moves from `base`; the
  // structure stands at base + mount.u and moves at velocity + mount.v, driven by `force`
  SpringMount mount{};
  Vec3 base{};  // the mount's position [m]

  [[nodiscard]] int max_hits() const {
    return std::visit([](const auto& s) { return std::decay_t<decltype(s)>::max_hits; }, shape);
  }
};

}  // namespace icedem
