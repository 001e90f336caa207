// The per-lane vocabulary the shared per-sample math is written in. A formula is written once
// for a number type F: float here (the CUDA backend, one thread per ray, and the CPU's scalar
// path), or a packet of rays in SIMD lanes on the CPU (core/backend/packet/simd_lanes.h gives
// the same names for 16 lanes per register). A branch on a lane value becomes a mask and a
// select; an early exit becomes `if (all(...))` or `if (!any(...))`, which for one lane is the
// plain branch it was, so the scalar code keeps its short cuts.
#pragma once

#include <cmath>
#include <cstddef>

#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

// The types that go with a number type: its mask, its integer lane, its wide accumulator, and
// the index and offset types a grid lookup uses.
template <typename F>
struct LaneTraits;

template <>
struct LaneTraits<float> {
  using Mask = bool;
  using Int = int;
  using Wide = double;
  using Index = std::size_t;
  using Offset = std::size_t;
};
template <>
struct LaneTraits<double> : LaneTraits<float> {};

template <typename F>
using lane_mask_t = typename LaneTraits<F>::Mask;
template <typename F>
using lane_int_t = typename LaneTraits<F>::Int;
template <typename F>
using lane_wide_t = typename LaneTraits<F>::Wide;

HVC_HD inline bool any(bool m) { return m; }
HVC_HD inline bool all(bool m) { return m; }
HVC_HD inline float select(bool m, float a, float b) { return m ? a : b; }
HVC_HD inline double select(bool m, double a, double b) { return m ? a : b; }
HVC_HD inline int select(bool m, int a, int b) { return m ? a : b; }
template <typename F, typename M>
HVC_HD inline Vec3<F> select(M m, Vec3<F> a, Vec3<F> b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

// The smaller / larger of two values; for floats, b where the comparison fails (a NaN), as the
// ternaries the kernels were written with did.
HVC_HD inline int lane_min(int a, int b) { return a < b ? a : b; }
HVC_HD inline float lane_min(float a, float b) { return a < b ? a : b; }
HVC_HD inline float lane_max(float a, float b) { return a > b ? a : b; }
HVC_HD inline float lane_abs(float x) { return std::fabs(x); }
HVC_HD inline float lane_floor(float x) { return std::floor(x); }
HVC_HD inline float lane_sqrt(float x) { return std::sqrt(x); }
HVC_HD inline float lane_exp(float x) { return std::exp(x); }
HVC_HD inline float lane_exp2(float x) { return std::exp2(x); }
HVC_HD inline float lane_pow(float x, float n) { return std::pow(x, n); }
// Truncation toward zero, and back (the second argument names the number type).
HVC_HD inline int lane_to_int(float x) { return static_cast<int>(x); }
HVC_HD inline int lane_to_int(double x) { return static_cast<int>(x); }
HVC_HD inline float lane_from_int(int i, float) { return static_cast<float>(i); }
HVC_HD inline double lane_from_int(int i, double) { return static_cast<double>(i); }
HVC_HD inline double lane_widen(float x) { return double(x); }
HVC_HD inline float lane_narrow(double x) { return static_cast<float>(x); }

// Elements i and i + step of data (a cell's two corners along x): two loads for one lane; for a
// packet, where step is 1, one gather of neighbouring pairs.
template <typename F>
struct LanePair {
  F lo, hi;
};
template <typename Value>
HVC_HD inline LanePair<float> lane_load_pair(const Value* data, std::size_t i, std::size_t step,
                                             float) {
  return {static_cast<float>(data[i]), static_cast<float>(data[i + step])};
}
template <typename Value>
HVC_HD inline LanePair<double> lane_load_pair(const Value* data, std::size_t i, std::size_t step,
                                              double) {
  return {static_cast<double>(data[i]), static_cast<double>(data[i + step])};
}

// Element i of data: a load for one lane, a gather for a packet.
template <typename Value>
HVC_HD inline float lane_load(const Value* data, std::size_t i, float) {
  return static_cast<float>(data[i]);
}
template <typename Value>
HVC_HD inline double lane_load(const Value* data, std::size_t i, double) {
  return static_cast<double>(data[i]);
}

}  // namespace hvc
