// Damping ratio of the linear spring-dashpot from a coefficient of restitution.
#pragma once

namespace icedem {

// Coefficient of restitution of the linear spring-dashpot whose force is cut off at zero (no
// tension): the contact ends when the force, not the overlap, returns to zero (Schwager & Poeschel
// 2007, Phys. Rev. E 75:051304). zeta is the damping ratio c / (2 sqrt(m k)).
double restitution_no_tension(double zeta);

// Contact duration of the same model divided by pi sqrt(m / k).
double contact_duration_no_tension(double zeta);

// Damping ratio zeta that gives restitution e in (0, 1] for the no-tension linear spring-dashpot.
// The textbook zeta = -ln e / sqrt(pi^2 + ln^2 e) assumes the dashpot may pull; with the force cut
// at zero it would give e = 0.25 where 0.1 was asked, so the exact relation is inverted instead.
double damping_ratio_from_restitution(double e);

}  // namespace icedem
