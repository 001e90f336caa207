// What the packet types of simd_lanes.h (AVX-512) and simd_lanes_avx2.h (AVX2) share: their
// operations are applied register by register.
#pragma once

#include "kernels/math/lanes.h"

namespace hvc::simd {

// Register by register: out.v[r] = f(a.v[r], ...).
template <typename Out, typename Fn, typename... In>
inline Out per_register(Fn f, const In&... in) {
  Out out;
  for (unsigned r = 0; r < sizeof(out.v) / sizeof(out.v[0]); ++r) out.v[r] = f(in.v[r]...);
  return out;
}
// A comparison register by register, into one mask each.
template <typename M, typename Fn, typename In>
inline M compare(Fn f, const In& a, const In& b) {
  M m;
  for (unsigned r = 0; r < sizeof(a.v) / sizeof(a.v[0]); ++r) m.m[r] = f(a.v[r], b.v[r]);
  return m;
}

}  // namespace hvc::simd
