// Float lanes in R AVX-512 registers (16 R lanes): the number type the CPU's packet renderer
// instantiates the shared per-sample math with (kernels/math/lanes.h names the vocabulary; this
// file gives it for packets). Every operation works register by register, so with R = 2 two
// independent chains of instructions are in flight: the march is bound by the latency of its
// gathers, and the second register's chain runs while the first waits.
//
// Comparisons are ordered, so a NaN lane compares false as a float does; min and max keep the
// scalar ternaries' rule (the second operand where the comparison fails). exp, exp2 and pow
// come from lane_math.h, over the exponent primitives here.
//
// Only packet_render.cpp includes this, and it is the one file compiled for x86-64-v4.
#pragma once

#include <immintrin.h>

#include <cstdint>

#include "core/backend/packet/simd_lanes_common.h"

namespace hvc::simd {

template <int R>
struct MaskLanes {
  __mmask16 m[R] = {};

  friend MaskLanes operator&(MaskLanes a, MaskLanes b) {
    for (int r = 0; r < R; ++r) a.m[r] = static_cast<__mmask16>(a.m[r] & b.m[r]);
    return a;
  }
  friend MaskLanes operator|(MaskLanes a, MaskLanes b) {
    for (int r = 0; r < R; ++r) a.m[r] = static_cast<__mmask16>(a.m[r] | b.m[r]);
    return a;
  }
  friend MaskLanes operator!(MaskLanes a) {
    for (int r = 0; r < R; ++r) a.m[r] = static_cast<__mmask16>(~a.m[r]);
    return a;
  }
  friend bool any(MaskLanes a) {
    unsigned bits = 0;
    for (int r = 0; r < R; ++r) bits |= a.m[r];
    return bits != 0;
  }
  friend bool all(MaskLanes a) {
    unsigned bits = 0xFFFF;
    for (int r = 0; r < R; ++r) bits &= a.m[r];
    return bits == 0xFFFF;
  }
};

// The operators are hidden friends taking lanes on both sides, so that a float on either side
// converts (broadcasts) implicitly, as in 1.0f - x.
template <int R>
struct FloatLanes {
  using F = FloatLanes;
  using M = MaskLanes<R>;
  static constexpr int kLanes = 16 * R;
  __m512 v[R];

  FloatLanes() {
    for (int r = 0; r < R; ++r) v[r] = _mm512_setzero_ps();
  }
  FloatLanes(float x) {  // NOLINT: broadcasts, as a float literal should
    for (int r = 0; r < R; ++r) v[r] = _mm512_set1_ps(x);
  }

  friend F operator+(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm512_add_ps(x, y); }, a, b);
  }
  friend F operator-(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm512_sub_ps(x, y); }, a, b);
  }
  friend F operator*(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm512_mul_ps(x, y); }, a, b);
  }
  friend F operator/(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm512_div_ps(x, y); }, a, b);
  }
  friend F operator-(const F& a) {
    return per_register<F>([](__m512 x) { return _mm512_xor_ps(x, _mm512_set1_ps(-0.0f)); }, a);
  }
  friend M operator<(const F& a, const F& b) {
    return compare<M>([](__m512 x, __m512 y) { return _mm512_cmp_ps_mask(x, y, _CMP_LT_OQ); }, a,
                      b);
  }
  friend M operator<=(const F& a, const F& b) {
    return compare<M>([](__m512 x, __m512 y) { return _mm512_cmp_ps_mask(x, y, _CMP_LE_OQ); }, a,
                      b);
  }
  friend M operator>(const F& a, const F& b) {
    return compare<M>([](__m512 x, __m512 y) { return _mm512_cmp_ps_mask(x, y, _CMP_GT_OQ); }, a,
                      b);
  }
  friend M operator>=(const F& a, const F& b) {
    return compare<M>([](__m512 x, __m512 y) { return _mm512_cmp_ps_mask(x, y, _CMP_GE_OQ); }, a,
                      b);
  }
  friend M operator==(const F& a, const F& b) {
    return compare<M>([](__m512 x, __m512 y) { return _mm512_cmp_ps_mask(x, y, _CMP_EQ_OQ); }, a,
                      b);
  }
  // MINPS/MAXPS return the second operand unless the comparison holds: a < b ? a : b.
  friend F lane_min(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm512_min_ps(x, y); }, a, b);
  }
  friend F lane_max(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm512_max_ps(x, y); }, a, b);
  }
};

template <int R>
struct IntLanes {
  using I = IntLanes;
  __m512i v[R];

  IntLanes() {
    for (int r = 0; r < R; ++r) v[r] = _mm512_setzero_si512();
  }
  IntLanes(int x) {  // NOLINT: broadcasts
    for (int r = 0; r < R; ++r) v[r] = _mm512_set1_epi32(x);
  }

  friend I operator+(const I& a, const I& b) {
    return per_register<I>([](auto x, auto y) { return _mm512_add_epi32(x, y); }, a, b);
  }
  friend I operator*(const I& a, const I& b) {
    return per_register<I>([](auto x, auto y) { return _mm512_mullo_epi32(x, y); }, a, b);
  }
  friend I lane_min(const I& a, const I& b) {
    return per_register<I>([](auto x, auto y) { return _mm512_min_epi32(x, y); }, a, b);
  }
};

// As many double lanes, two registers per float register: the accumulator's width.
template <int R>
struct WideLanes {
  using D = WideLanes;
  __m512d v[2 * R];

  WideLanes() {
    for (int r = 0; r < 2 * R; ++r) v[r] = _mm512_setzero_pd();
  }
  WideLanes(double x) {  // NOLINT: broadcasts
    for (int r = 0; r < 2 * R; ++r) v[r] = _mm512_set1_pd(x);
  }

  friend D operator+(const D& a, const D& b) {
    return per_register<D>([](auto x, auto y) { return _mm512_add_pd(x, y); }, a, b);
  }
  friend D operator-(const D& a, const D& b) {
    return per_register<D>([](auto x, auto y) { return _mm512_sub_pd(x, y); }, a, b);
  }
  friend D operator*(const D& a, const D& b) {
    return per_register<D>([](auto x, auto y) { return _mm512_mul_pd(x, y); }, a, b);
  }
  friend MaskLanes<R> operator<=(const D& a, const D& b) {
    MaskLanes<R> m;
    for (int r = 0; r < R; ++r) {
      const unsigned lo = _mm512_cmp_pd_mask(a.v[2 * r], b.v[2 * r], _CMP_LE_OQ);
      const unsigned hi = _mm512_cmp_pd_mask(a.v[2 * r + 1], b.v[2 * r + 1], _CMP_LE_OQ);
      m.m[r] = static_cast<__mmask16>(lo | (hi << 8));
    }
    return m;
  }
};

template <int R>
inline FloatLanes<R> select(MaskLanes<R> m, const FloatLanes<R>& a, const FloatLanes<R>& b) {
  FloatLanes<R> out;
  for (int r = 0; r < R; ++r) out.v[r] = _mm512_mask_blend_ps(m.m[r], b.v[r], a.v[r]);
  return out;
}
template <int R>
inline IntLanes<R> select(MaskLanes<R> m, const IntLanes<R>& a, const IntLanes<R>& b) {
  IntLanes<R> out;
  for (int r = 0; r < R; ++r) out.v[r] = _mm512_mask_blend_epi32(m.m[r], b.v[r], a.v[r]);
  return out;
}
template <int R>
inline WideLanes<R> select(MaskLanes<R> m, const WideLanes<R>& a, const WideLanes<R>& b) {
  WideLanes<R> out;
  for (int r = 0; r < R; ++r) {
    const auto lo = static_cast<__mmask8>(m.m[r] & 0xFF), hi = static_cast<__mmask8>(m.m[r] >> 8);
    out.v[2 * r] = _mm512_mask_blend_pd(lo, b.v[2 * r], a.v[2 * r]);
    out.v[2 * r + 1] = _mm512_mask_blend_pd(hi, b.v[2 * r + 1], a.v[2 * r + 1]);
  }
  return out;
}

template <int R>
inline FloatLanes<R> lane_abs(const FloatLanes<R>& x) {
  return per_register<FloatLanes<R>>([](__m512 a) { return _mm512_abs_ps(a); }, x);
}
template <int R>
inline FloatLanes<R> lane_floor(const FloatLanes<R>& x) {
  return per_register<FloatLanes<R>>(
      [](__m512 a) { return _mm512_roundscale_ps(a, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC); },
      x);
}
template <int R>
inline FloatLanes<R> round_nearest(const FloatLanes<R>& x) {
  return per_register<FloatLanes<R>>(
      [](__m512 a) {
        return _mm512_roundscale_ps(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
      },
      x);
}
template <int R>
inline FloatLanes<R> lane_sqrt(const FloatLanes<R>& x) {
  return per_register<FloatLanes<R>>([](__m512 a) { return _mm512_sqrt_ps(a); }, x);
}
template <int R>
inline IntLanes<R> lane_to_int(const FloatLanes<R>& x) {
  return per_register<IntLanes<R>>([](__m512 a) { return _mm512_cvttps_epi32(a); }, x);
}
template <int R>
inline FloatLanes<R> lane_from_int(int i, const FloatLanes<R>&) {
  return FloatLanes<R>(static_cast<float>(i));
}
template <int R>
inline FloatLanes<R> lane_from_int(const IntLanes<R>& i, const FloatLanes<R>&) {
  return per_register<FloatLanes<R>>([](__m512i a) { return _mm512_cvtepi32_ps(a); }, i);
}
template <int R>
inline WideLanes<R> lane_widen(const FloatLanes<R>& x) {
  WideLanes<R> out;
  for (int r = 0; r < R; ++r) {
    out.v[2 * r] = _mm512_cvtps_pd(_mm512_castps512_ps256(x.v[r]));
    out.v[2 * r + 1] = _mm512_cvtps_pd(_mm512_extractf32x8_ps(x.v[r], 1));
  }
  return out;
}
template <int R>
inline FloatLanes<R> lane_narrow(const WideLanes<R>& x) {
  FloatLanes<R> out;
  for (int r = 0; r < R; ++r)
    out.v[r] = _mm512_insertf32x8(_mm512_castps256_ps512(_mm512_cvtpd_ps(x.v[2 * r])),
                                  _mm512_cvtpd_ps(x.v[2 * r + 1]), 1);
  return out;
}
template <int R>
inline FloatLanes<R> lane_load(const float* data, const IntLanes<R>& index, const FloatLanes<R>&) {
  return per_register<FloatLanes<R>>([data](__m512i i) { return _mm512_i32gather_ps(i, data, 4); },
                                     index);
}
// Where the pair is adjacent (step 1), each lane's two floats are one 8-byte element: two
// gathers of eight such elements per register, split into the lower and upper floats, instead
// of two gathers of sixteen.
template <int R>
inline LanePair<FloatLanes<R>> lane_load_pair(const float* data, const IntLanes<R>& index, int step,
                                              const FloatLanes<R>& tag) {
  if (step != 1)
    return {lane_load(data, index, tag), lane_load(data, index + IntLanes<R>(step), tag)};
  const __m512i even = _mm512_set_epi32(30, 28, 26, 24, 22, 20, 18, 16, 14, 12, 10, 8, 6, 4, 2, 0);
  const __m512i odd = _mm512_set_epi32(31, 29, 27, 25, 23, 21, 19, 17, 15, 13, 11, 9, 7, 5, 3, 1);
  LanePair<FloatLanes<R>> out;
  for (int r = 0; r < R; ++r) {
    const __m512 first8 =
        _mm512_castpd_ps(_mm512_i32gather_pd(_mm512_castsi512_si256(index.v[r]), data, 4));
    const __m512 last8 =
        _mm512_castpd_ps(_mm512_i32gather_pd(_mm512_extracti64x4_epi64(index.v[r], 1), data, 4));
    out.lo.v[r] = _mm512_permutex2var_ps(first8, even, last8);
    out.hi.v[r] = _mm512_permutex2var_ps(first8, odd, last8);
  }
  return out;
}

// The exponent primitives core/backend/packet/lane_math.h builds exp, exp2 and log2 from.
// p 2^n for integral n, by SCALEF (which saturates to 0 and infinity).
template <int R>
inline FloatLanes<R> scale_pow2(const FloatLanes<R>& p, const FloatLanes<R>& n) {
  return per_register<FloatLanes<R>>([](__m512 a, __m512 k) { return _mm512_scalef_ps(a, k); }, p,
                                     n);
}
// x = m 2^e with m in [1, 2), for finite x > 0.
template <int R>
inline void mantissa_exponent(const FloatLanes<R>& x, FloatLanes<R>& m, FloatLanes<R>& e) {
  m = per_register<FloatLanes<R>>(
      [](__m512 a) { return _mm512_getmant_ps(a, _MM_MANT_NORM_1_2, _MM_MANT_SIGN_src); }, x);
  e = per_register<FloatLanes<R>>([](__m512 a) { return _mm512_getexp_ps(a); }, x);
}

// Lanes to and from memory, 16 R values.
template <int R>
inline void load_lanes(const float* p, FloatLanes<R>& x) {
  for (int r = 0; r < R; ++r) x.v[r] = _mm512_loadu_ps(p + 16 * r);
}
template <int R>
inline void load_lanes(const int* p, IntLanes<R>& x) {
  for (int r = 0; r < R; ++r) x.v[r] = _mm512_loadu_si512(p + 16 * r);
}
template <int R>
inline void store_lanes(float* p, const FloatLanes<R>& x) {
  for (int r = 0; r < R; ++r) _mm512_storeu_ps(p + 16 * r, x.v[r]);
}
template <int R>
inline void store_lanes(int* p, const IntLanes<R>& x) {
  for (int r = 0; r < R; ++r) _mm512_storeu_si512(p + 16 * r, x.v[r]);
}
template <int R>
inline void store_lanes(double* p, const WideLanes<R>& x) {
  for (int r = 0; r < 2 * R; ++r) _mm512_storeu_pd(p + 8 * r, x.v[r]);
}

}  // namespace hvc::simd

#include "core/backend/packet/lane_math.h"

namespace hvc {
template <int R>
struct LaneTraits<simd::FloatLanes<R>> {
  using Mask = simd::MaskLanes<R>;
  using Int = simd::IntLanes<R>;
  using Wide = simd::WideLanes<R>;
  using Index = simd::IntLanes<R>;
  using Offset = int;
};
}  // namespace hvc
