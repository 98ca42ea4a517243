// 64-bit FNV-1a hash of byte sequences: fingerprints and determinism checks.
#pragma once

#include <cstddef>
#include <cstdint>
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

}  // namespace icedem
