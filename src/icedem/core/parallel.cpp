#include "icedem/core/parallel.hpp"

#include <omp.h>

namespace icedem {

namespace {
std::size_t min_items = 2048;
}

std::size_t parallel_min_items() { return min_items; }
void set_parallel_min_items(std::size_t n) { min_items = n; }

int team_size(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

}  // namespace icedem
