// When loops run in parallel. Loops over fewer items than parallel_min_items() run on one thread:
// for a handful of particles the cost of waking threads exceeds the work. Every loop gives the
// same result either way (all sums are taken in a fixed order), so this only affects speed.
#pragma once

#include <cstddef>

namespace icedem {

std::size_t parallel_min_items();
void set_parallel_min_items(std::size_t n);

// The team a parallel loop of an object with its own thread count asks for (the loop's
// num_threads clause): `threads` when positive, else the OpenMP default of the calling thread. No
// process-wide OpenMP setting is changed, so that objects with different counts coexist.
int team_size(int threads);

}  // namespace icedem
