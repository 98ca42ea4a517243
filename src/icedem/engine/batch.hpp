// The SIMD batches of the step's loops (xsimd; the width is the build's: 8 with AVX-512, 2 with
// plain x86-64), shared by the engine's files (simulation.cpp, water_loads.cpp): engine-internal.
#pragma once

#include <xsimd/xsimd.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "icedem/math/quat.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::simd {
// The bond loop runs on SIMD batches of doubles, one bond per lane (xsimd; the width is the
// build's: 8 with AVX-512, 2 with plain x86-64). Every bond is evaluated in a lane, also in the
// last, partly filled block, so that its arithmetic does not depend on where the threads' shares
// begin: the results are the same for any thread count.
using Batch = xsimd::batch<double>;
using Index = xsimd::batch<std::int64_t>;
using BVec = BasicVec3<Batch>;
constexpr std::size_t kLanes = Batch::size;
static_assert(Index::size == kLanes);
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are read as arrays of doubles");

// Loads p[idx] into the lanes. The hardware gather where there is one (xsimd 8.1's own gather
// resolves to its element-by-element fallback for doubles).
inline Batch gather_at(const double* p, const Index& idx) {
#if defined(__AVX512F__)
  if constexpr (kLanes == 8) return Batch(_mm512_i64gather_pd(idx, p, sizeof(double)));
#elif defined(__AVX2__)
  if constexpr (kLanes == 4) return Batch(_mm256_i64gather_pd(p, idx, sizeof(double)));
#endif
  return Batch::gather(p, idx);
}

// The Vec3s at the lanes' indices (idx3 holds 3 x index).
inline BVec gather(const std::vector<Vec3>& a, const Index& idx3) {
  const double* p = &a.data()->x;
  return {gather_at(p, idx3), gather_at(p + 1, idx3), gather_at(p + 2, idx3)};
}
inline Batch gather(const std::vector<double>& a, const Index& idx) {
  return gather_at(a.data(), idx);
}
// Eight consecutive records of S doubles (Vec3: S = 3, Quat: S = 4) to and from S batches, one
// per field, by chains of two-source permutes (AVX-512 only; other builds go through the lanes one
// by one). Field c of lane l is double S l + c of the block, in register (S l + c) / 8.
#if defined(__AVX512F__)
template <int S>
struct Transpose8 {
  using Table = std::array<std::int64_t, 8>;
  // gather field c: step 1 takes registers 0 and 1, step k > 1 keeps the lanes so far or takes
  // register k's
  static constexpr Table load_step(int c, int k) {
    Table a{};
    for (int l = 0; l < 8; ++l) {
      const int p = S * l + c, reg = p / 8, slot = p % 8;
      if (k == 1)
        a[l] = reg == 0 ? slot : (reg == 1 ? 8 + slot : 0);
      else
        a[l] = reg == k ? 8 + slot : l;
    }
    return a;
  }
  // build register r: step 1 takes fields 0 and 1, step k > 1 keeps the slots so far or takes
  // field k's
  static constexpr Table store_step(int r, int k) {
    Table a{};
    for (int q = 0; q < 8; ++q) {
      const int p = 8 * r + q, l = p / S, c = p % S;
      if (k == 1)
        a[q] = c == 0 ? l : (c == 1 ? 8 + l : 0);
      else
        a[q] = c == k ? 8 + l : q;
    }
    return a;
  }
  template <class F>
  static constexpr std::array<std::array<Table, S>, S> tables(F f) {
    std::array<std::array<Table, S>, S> t{};
    for (int i = 0; i < S; ++i)
      for (int k = 1; k < S; ++k) t[i][k] = f(i, k);
    return t;
  }
  static __m512i idx(const Table& a) { return _mm512_loadu_si512(a.data()); }

  static std::array<Batch, S> load(const double* p) {
    static constexpr auto steps = tables(load_step);
    std::array<Batch, S> m;  // the block's registers
    for (int r = 0; r < S; ++r) m[r] = Batch::load_unaligned(p + 8 * r);
    std::array<Batch, S> out;
    for (int c = 0; c < S; ++c) {
      __m512d t = _mm512_permutex2var_pd(m[0], idx(steps[c][1]), m[1]);
      for (int k = 2; k < S; ++k) t = _mm512_permutex2var_pd(t, idx(steps[c][k]), m[k]);
      out[c] = Batch(t);
    }
    return out;
  }
  static void store(double* p, const std::array<Batch, S>& f) {
    static constexpr auto steps = tables(store_step);
    for (int r = 0; r < S; ++r) {
      __m512d u = _mm512_permutex2var_pd(f[0], idx(steps[r][1]), f[1]);
      for (int k = 2; k < S; ++k) u = _mm512_permutex2var_pd(u, idx(steps[r][k]), f[k]);
      _mm512_storeu_pd(p + 8 * r, u);
    }
  }
};

inline BVec load8(const Vec3* v) {
  const auto f = Transpose8<3>::load(&v->x);
  return {f[0], f[1], f[2]};
}
inline void store8(Vec3* v, const BVec& b) { Transpose8<3>::store(&v->x, {b.x, b.y, b.z}); }
using BQuat = BasicQuat<Batch>;
inline BQuat load8(const Quat* q) {
  const auto f = Transpose8<4>::load(&q->w);
  return {f[0], f[1], f[2], f[3]};
}
inline void store8(Quat* q, const BQuat& b) { Transpose8<4>::store(&q->w, {b.w, b.x, b.y, b.z}); }
#endif

// A bond array's block: a plain load for a full block, else the lanes' (repeated) indices.
inline Batch block_of(const std::vector<double>& a, std::size_t b0, bool full, const Index& idx) {
  return full ? Batch::load_unaligned(&a[b0]) : gather_at(a.data(), idx);
}
inline BVec block_of(const std::vector<Vec3>& a, std::size_t b0, bool full, const Index& idx3) {
#if defined(__AVX512F__)
  if (full) return load8(&a[b0]);
#endif
  (void)b0;
  (void)full;
  return gather(a, idx3);
}

// A block's values lane by lane, for the per-lane work (breaks, partial blocks, contacts).
struct LaneValues {
  alignas(64) double v[kLanes];
  explicit LaneValues(const Batch& b) { b.store_aligned(v); }
  double operator[](std::size_t l) const { return v[l]; }
};
struct LaneVecs {
  LaneValues x, y, z;
  explicit LaneVecs(const BVec& b) : x(b.x), y(b.y), z(b.z) {}
  Vec3 operator[](std::size_t l) const { return {x[l], y[l], z[l]}; }
};
#if defined(__AVX512F__)
// The lanes whose degree of freedom `bit` is free (not held), from eight held masks.
inline xsimd::batch_bool<double> free_lanes(const std::uint8_t* held, std::uint8_t bit) {
  const __m512i h = _mm512_cvtepu8_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(held)));
  return xsimd::batch_bool<double>(_mm512_testn_epi64_mask(h, _mm512_set1_epi64(bit)));
}
inline void add_masked(BVec& v, const BVec& dv, const std::uint8_t* held, std::uint8_t bx) {
  v.x = xsimd::select(free_lanes(held, bx), v.x + dv.x, v.x);
  v.y = xsimd::select(free_lanes(held, static_cast<std::uint8_t>(bx << 1)), v.y + dv.y, v.y);
  v.z = xsimd::select(free_lanes(held, static_cast<std::uint8_t>(bx << 2)), v.z + dv.z, v.z);
}
// fused_norm2 (math/vec3.hpp) lane by lane, with the same fused multiply-adds.
inline Batch fused_norm2(const BVec& a) {
  return _mm512_fmadd_pd(a.z, a.z, _mm512_fmadd_pd(a.y, a.y, _mm512_mul_pd(a.x, a.x)));
}
#endif
}  // namespace icedem::simd
