// 64-bit FNV-1a hash of byte sequences: fingerprints and determinism checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace icedem {

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= p[k];
      h *= 1099511628211ull;
    }
  }
  void text(std::string_view s) { bytes(s.data(), s.size()); }
};

// Mixes the bytes of a double in little-endian order, whatever the host (state hashes).
inline void hash_double_le(Fnv1a& h, double d) {
  std::uint64_t bits;
  static_assert(sizeof bits == sizeof d);
  std::memcpy(&bits, &d, sizeof bits);
  unsigned char le[8];
  for (int k = 0; k < 8; ++k) le[k] = static_cast<unsigned char>(bits >> (8 * k));
  h.bytes(le, sizeof le);
}

}  // namespace icedem
