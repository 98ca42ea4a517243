// Memory accounting: the bytes the stores hold (capacity, not size: what the process holds) and
// the process's peak resident memory.
#pragma once

#include <cstddef>
#include <vector>

namespace icedem {

template <typename T>
[[nodiscard]] std::size_t held_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

template <typename... V>
[[nodiscard]] std::size_t held_bytes(const V&... v) {
  return (held_bytes(v) + ...);
}

// Gives back the vectors' spare capacity (their size stays).
template <typename... V>
void release_spare(V&... v) {
  (v.shrink_to_fit(), ...);
}

// Peak resident set size of this process so far [bytes] (0 where the system does not say).
[[nodiscard]] std::size_t peak_resident_bytes();

}  // namespace icedem
