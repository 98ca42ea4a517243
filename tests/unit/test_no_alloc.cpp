// Stepping allocates nothing once the run has reached its steady state. This file replaces the
// global operator new to count allocations, so it is built as an executable of its own.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "icedem/core/parallel.hpp"
#include "icedem/generate/bench_sheet.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

TEST(NoAllocation, CounterSeesAnAllocation) {
  allocations = 0;
  counting = true;
  auto* p = new double(1.0);
  counting = false;
  delete p;
  EXPECT_EQ(allocations.load(), 1);
}

TEST(NoAllocation, SteadyStateStepsAllocateNothing) {
  icedem::set_parallel_min_items(0);  // exercise the threaded paths too
  auto sim = icedem::make_bench_sheet({40, 40, 7, 2});
  // warm up, including two neighbour-list rebuilds so that every scratch buffer has its size
  for (int s = 0; s < 20; ++s) sim->step();
  sim->rebuild_neighbors();
  sim->rebuild_neighbors();
  for (int s = 0; s < 20; ++s) sim->step();
  allocations = 0;
  counting = true;
  for (int s = 0; s < 200; ++s) sim->step();
  sim->rebuild_neighbors();  // a rebuild reuses its buffers as well
  sim->profile = true;       // and so does the stage profile
  for (int s = 0; s < 50; ++s) sim->step();
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
}
