#include "icedem/core/parallel.hpp"

namespace icedem {

namespace {
std::size_t min_items = 2048;
}

std::size_t parallel_min_items() { return min_items; }
void set_parallel_min_items(std::size_t n) { min_items = n; }

}  // namespace icedem
