// Sixteen float lanes in one AVX-512 register: the number type the CPU's packet renderer
// instantiates the shared per-sample math with (kernels/math/lanes.h names the vocabulary; this
// file gives it for 16 lanes). Comparisons are ordered, so a NaN lane compares false as a
// float does; min and max keep the scalar ternaries' rule (the second operand where the
// comparison fails). exp, exp2 and pow are polynomials accurate to a few float ulps (libm's
// scalar calls would cost more than the lanes save).
//
// Only packet_render.cpp includes this, and it is the one file compiled for x86-64-v4.
#pragma once

#include <immintrin.h>

#include <cstdint>

#include "kernels/math/lanes.h"

namespace hvc::simd {

struct M16 {
  __mmask16 m = 0;
};
struct F16 {
  __m512 v = _mm512_setzero_ps();
  F16() = default;
  F16(float x) : v(_mm512_set1_ps(x)) {}  // NOLINT: broadcasts, as a float literal should
  explicit F16(__m512 x) : v(x) {}
};
struct I16 {
  __m512i v = _mm512_setzero_si512();
  I16() = default;
  I16(int x) : v(_mm512_set1_epi32(x)) {}  // NOLINT: broadcasts
  explicit I16(__m512i x) : v(x) {}
};
// Sixteen double lanes in two registers: the accumulator's width.
struct D16 {
  __m512d lo = _mm512_setzero_pd(), hi = _mm512_setzero_pd();
  D16() = default;
  D16(double x) : lo(_mm512_set1_pd(x)), hi(_mm512_set1_pd(x)) {}  // NOLINT: broadcasts
  D16(__m512d l, __m512d h) : lo(l), hi(h) {}
};

inline M16 operator&(M16 a, M16 b) { return {static_cast<__mmask16>(a.m & b.m)}; }
inline M16 operator|(M16 a, M16 b) { return {static_cast<__mmask16>(a.m | b.m)}; }
inline M16 operator!(M16 a) { return {static_cast<__mmask16>(~a.m)}; }
inline bool any(M16 a) { return a.m != 0; }
inline bool all(M16 a) { return a.m == 0xFFFF; }
inline bool lane(M16 a, int i) { return (a.m >> i) & 1u; }

inline F16 operator+(F16 a, F16 b) { return F16(_mm512_add_ps(a.v, b.v)); }
inline F16 operator-(F16 a, F16 b) { return F16(_mm512_sub_ps(a.v, b.v)); }
inline F16 operator*(F16 a, F16 b) { return F16(_mm512_mul_ps(a.v, b.v)); }
inline F16 operator/(F16 a, F16 b) { return F16(_mm512_div_ps(a.v, b.v)); }
inline F16 operator-(F16 a) { return F16(_mm512_xor_ps(a.v, _mm512_set1_ps(-0.0f))); }
inline M16 operator<(F16 a, F16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ)}; }
inline M16 operator<=(F16 a, F16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LE_OQ)}; }
inline M16 operator>(F16 a, F16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GT_OQ)}; }
inline M16 operator>=(F16 a, F16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GE_OQ)}; }
inline M16 operator==(F16 a, F16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_EQ_OQ)}; }

inline I16 operator+(I16 a, I16 b) { return I16(_mm512_add_epi32(a.v, b.v)); }
inline I16 operator*(I16 a, I16 b) { return I16(_mm512_mullo_epi32(a.v, b.v)); }

inline D16 operator+(D16 a, D16 b) {
  return {_mm512_add_pd(a.lo, b.lo), _mm512_add_pd(a.hi, b.hi)};
}
inline D16 operator-(D16 a, D16 b) {
  return {_mm512_sub_pd(a.lo, b.lo), _mm512_sub_pd(a.hi, b.hi)};
}
inline D16 operator*(D16 a, D16 b) {
  return {_mm512_mul_pd(a.lo, b.lo), _mm512_mul_pd(a.hi, b.hi)};
}
inline M16 operator<=(D16 a, D16 b) {
  const unsigned lo = _mm512_cmp_pd_mask(a.lo, b.lo, _CMP_LE_OQ);
  const unsigned hi = _mm512_cmp_pd_mask(a.hi, b.hi, _CMP_LE_OQ);
  return {static_cast<__mmask16>(lo | (hi << 8))};
}

inline F16 select(M16 m, F16 a, F16 b) { return F16(_mm512_mask_blend_ps(m.m, b.v, a.v)); }
inline I16 select(M16 m, I16 a, I16 b) { return I16(_mm512_mask_blend_epi32(m.m, b.v, a.v)); }
inline D16 select(M16 m, D16 a, D16 b) {
  const auto lo = static_cast<__mmask8>(m.m & 0xFF), hi = static_cast<__mmask8>(m.m >> 8);
  return {_mm512_mask_blend_pd(lo, b.lo, a.lo), _mm512_mask_blend_pd(hi, b.hi, a.hi)};
}

// MINPS/MAXPS return the second operand unless the comparison holds: a < b ? a : b.
inline F16 lane_min(F16 a, F16 b) { return F16(_mm512_min_ps(a.v, b.v)); }
inline F16 lane_max(F16 a, F16 b) { return F16(_mm512_max_ps(a.v, b.v)); }
inline I16 lane_min(I16 a, I16 b) { return I16(_mm512_min_epi32(a.v, b.v)); }
inline F16 lane_abs(F16 x) { return F16(_mm512_abs_ps(x.v)); }
inline F16 lane_floor(F16 x) {
  return F16(_mm512_roundscale_ps(x.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
}
inline F16 lane_sqrt(F16 x) { return F16(_mm512_sqrt_ps(x.v)); }
inline I16 lane_to_int(F16 x) { return I16(_mm512_cvttps_epi32(x.v)); }
inline F16 lane_from_int(I16 i, F16) { return F16(_mm512_cvtepi32_ps(i.v)); }
inline D16 lane_widen(F16 x) {
  return {_mm512_cvtps_pd(_mm512_castps512_ps256(x.v)),
          _mm512_cvtps_pd(_mm512_extractf32x8_ps(x.v, 1))};
}
inline F16 lane_narrow(D16 x) {
  return F16(
      _mm512_insertf32x8(_mm512_castps256_ps512(_mm512_cvtpd_ps(x.lo)), _mm512_cvtpd_ps(x.hi), 1));
}
inline F16 lane_load(const float* data, I16 index, F16) {
  return F16(_mm512_i32gather_ps(index.v, data, 4));
}
// Where the pair is adjacent (step 1), each lane's two floats are one 8-byte element: two
// gathers of eight such elements, then split into the lower and upper floats, instead of two
// gathers of sixteen.
inline LanePair<F16> lane_load_pair(const float* data, I16 index, int step, F16) {
  if (step != 1) return {lane_load(data, index, F16()), lane_load(data, index + I16(step), F16())};
  const __m512 first8 =
      _mm512_castpd_ps(_mm512_i32gather_pd(_mm512_castsi512_si256(index.v), data, 4));
  const __m512 last8 =
      _mm512_castpd_ps(_mm512_i32gather_pd(_mm512_extracti64x4_epi64(index.v, 1), data, 4));
  const __m512i even = _mm512_set_epi32(30, 28, 26, 24, 22, 20, 18, 16, 14, 12, 10, 8, 6, 4, 2, 0);
  const __m512i odd = _mm512_set_epi32(31, 29, 27, 25, 23, 21, 19, 17, 15, 13, 11, 9, 7, 5, 3, 1);
  return {F16(_mm512_permutex2var_ps(first8, even, last8)),
          F16(_mm512_permutex2var_ps(first8, odd, last8))};
}

// e^r for |r| <= ln(2)/2 by its Taylor series to r^7 (remainder below 5e-9 relatively).
inline F16 exp_reduced(F16 r) {
  F16 p = 1.0f / 5040.0f;
  p = p * r + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  return p * r + 1.0f;
}
// 2^n e^r, the exponent applied by SCALEF (which saturates to 0 and infinity), NaN kept.
inline F16 scale_exp(F16 x, F16 n, F16 r) {
  const F16 e(_mm512_scalef_ps(exp_reduced(r).v, n.v));
  return select(x == x, e, x);
}
inline F16 round_nearest(F16 x) {
  return F16(_mm512_roundscale_ps(x.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC));
}
// Arguments beyond +-200 are clamped: the result is 0 or infinity either way.
inline F16 clamp_exponent(F16 x) { return lane_min(lane_max(x, -200.0f), 200.0f); }

inline F16 lane_exp(F16 x) {
  const F16 c = clamp_exponent(x);
  const F16 n = round_nearest(c * 1.44269504f);
  // Cody and Waite: ln 2 in two parts, so that n ln 2 is subtracted without rounding.
  const F16 r = (c - n * 0.693145752f) - n * 1.42860677e-6f;
  return scale_exp(x, n, r);
}
inline F16 lane_exp2(F16 x) {
  const F16 c = clamp_exponent(x);
  const F16 n = round_nearest(c);
  return scale_exp(x, n, (c - n) * 0.693147181f);
}
// log2 x for x > 0: x = 2^e m with m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s) with
// s = (m - 1) / (m + 1), |s| < 0.172, by its series to s^11.
inline F16 lane_log2(F16 x) {
  F16 m(_mm512_getmant_ps(x.v, _MM_MANT_NORM_1_2, _MM_MANT_SIGN_src));
  F16 e(_mm512_getexp_ps(x.v));
  const M16 high = m > 1.41421356f;
  m = select(high, m * 0.5f, m);
  e = select(high, e + 1.0f, e);
  const F16 s = (m - 1.0f) / (m + 1.0f);
  const F16 s2 = s * s;
  F16 p = 2.0f / 11.0f;
  p = p * s2 + 2.0f / 9.0f;
  p = p * s2 + 2.0f / 7.0f;
  p = p * s2 + 2.0f / 5.0f;
  p = p * s2 + 2.0f / 3.0f;
  p = p * s2 + 2.0f;
  return e + (p * s) * 1.44269504f;
}
// x^n for x > 0 (the renderer's specular term asks for nothing else).
inline F16 lane_pow(F16 x, float n) { return lane_exp2(lane_log2(x) * n); }

inline F16 load16(const float* p) { return F16(_mm512_loadu_ps(p)); }
inline I16 load16(const int* p) { return I16(_mm512_loadu_si512(p)); }
inline void store16(float* p, F16 x) { _mm512_storeu_ps(p, x.v); }
inline void store16(int* p, I16 x) { _mm512_storeu_si512(p, x.v); }
inline void store16(double* p, D16 x) {
  _mm512_storeu_pd(p, x.lo);
  _mm512_storeu_pd(p + 8, x.hi);
}

}  // namespace hvc::simd

namespace hvc {
template <>
struct LaneTraits<simd::F16> {
  using Mask = simd::M16;
  using Int = simd::I16;
  using Wide = simd::D16;
  using Index = simd::I16;
  using Offset = int;
};
}  // namespace hvc
