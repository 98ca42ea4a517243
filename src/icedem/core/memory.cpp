#include "icedem/core/memory.hpp"

#include <sys/resource.h>

namespace icedem {

std::size_t peak_resident_bytes() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0 || u.ru_maxrss < 0) return 0;
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux reports KiB
}

}  // namespace icedem
