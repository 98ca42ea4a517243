// Portable uniform numbers from a 64-bit Mersenne Twister: the standard library's distributions
// differ between implementations, so the generators' draws (the sheet, the bench sheet's
// velocities, the structure's shift) go through these, and a seed gives the same with any
// compiler. (The bond strengths draw from a hash of the bond instead: models/strength_scatter.)
#pragma once

#include <random>

namespace icedem {

// Uniform in [0, 1): the generator's top 53 bits, exactly representable.
inline double uniform01(std::mt19937_64& gen) {
  return static_cast<double>(gen() >> 11) * 0x1.0p-53;
}

// Uniform in [-1, 1) (2 x uniform01 - 1, exact: the scaling is by a power of 2).
inline double uniform_pm1(std::mt19937_64& gen) { return 2.0 * uniform01(gen) - 1.0; }

}  // namespace icedem
