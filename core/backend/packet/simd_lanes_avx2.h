// Float lanes in R AVX2 registers (8 R lanes): the packet type for CPUs with AVX2 and FMA but
// no AVX-512, with the same vocabulary as simd_lanes.h (see there). Masks are vectors of
// all-ones lanes, as AVX2 compares give them.
//
// Only packet_render_avx2.cpp includes this, and it is the one file compiled for x86-64-v3.
#pragma once

#include <immintrin.h>

#include <cstdint>

#include "core/backend/packet/simd_lanes_common.h"

namespace hvc::simd {

template <int R>
struct Mask8Lanes {
  __m256 m[R];

  Mask8Lanes() {
    for (int r = 0; r < R; ++r) m[r] = _mm256_setzero_ps();
  }
  friend Mask8Lanes operator&(Mask8Lanes a, const Mask8Lanes& b) {
    for (int r = 0; r < R; ++r) a.m[r] = _mm256_and_ps(a.m[r], b.m[r]);
    return a;
  }
  friend Mask8Lanes operator|(Mask8Lanes a, const Mask8Lanes& b) {
    for (int r = 0; r < R; ++r) a.m[r] = _mm256_or_ps(a.m[r], b.m[r]);
    return a;
  }
  friend Mask8Lanes operator!(Mask8Lanes a) {
    const __m256 ones = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    for (int r = 0; r < R; ++r) a.m[r] = _mm256_xor_ps(a.m[r], ones);
    return a;
  }
  friend bool any(const Mask8Lanes& a) {
    int bits = 0;
    for (int r = 0; r < R; ++r) bits |= _mm256_movemask_ps(a.m[r]);
    return bits != 0;
  }
  friend bool all(const Mask8Lanes& a) {
    int bits = 0xFF;
    for (int r = 0; r < R; ++r) bits &= _mm256_movemask_ps(a.m[r]);
    return bits == 0xFF;
  }
};

template <int R>
struct Float8Lanes {
  using F = Float8Lanes;
  using M = Mask8Lanes<R>;
  static constexpr int kLanes = 8 * R;
  __m256 v[R];

  Float8Lanes() {
    for (int r = 0; r < R; ++r) v[r] = _mm256_setzero_ps();
  }
  Float8Lanes(float x) {  // NOLINT: broadcasts, as a float literal should
    for (int r = 0; r < R; ++r) v[r] = _mm256_set1_ps(x);
  }

  friend F operator+(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm256_add_ps(x, y); }, a, b);
  }
  friend F operator-(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm256_sub_ps(x, y); }, a, b);
  }
  friend F operator*(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm256_mul_ps(x, y); }, a, b);
  }
  friend F operator/(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm256_div_ps(x, y); }, a, b);
  }
  friend F operator-(const F& a) {
    return per_register<F>([](__m256 x) { return _mm256_xor_ps(x, _mm256_set1_ps(-0.0f)); }, a);
  }
  template <int kPredicate>
  static M compare_with(const F& a, const F& b) {
    M m;
    for (int r = 0; r < R; ++r) m.m[r] = _mm256_cmp_ps(a.v[r], b.v[r], kPredicate);
    return m;
  }
  friend M operator<(const F& a, const F& b) { return compare_with<_CMP_LT_OQ>(a, b); }
  friend M operator<=(const F& a, const F& b) { return compare_with<_CMP_LE_OQ>(a, b); }
  friend M operator>(const F& a, const F& b) { return compare_with<_CMP_GT_OQ>(a, b); }
  friend M operator>=(const F& a, const F& b) { return compare_with<_CMP_GE_OQ>(a, b); }
  friend M operator==(const F& a, const F& b) { return compare_with<_CMP_EQ_OQ>(a, b); }
  // MINPS/MAXPS return the second operand unless the comparison holds: a < b ? a : b.
  friend F lane_min(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm256_min_ps(x, y); }, a, b);
  }
  friend F lane_max(const F& a, const F& b) {
    return per_register<F>([](auto x, auto y) { return _mm256_max_ps(x, y); }, a, b);
  }
};

template <int R>
struct Int8Lanes {
  using I = Int8Lanes;
  __m256i v[R];

  Int8Lanes() {
    for (int r = 0; r < R; ++r) v[r] = _mm256_setzero_si256();
  }
  Int8Lanes(int x) {  // NOLINT: broadcasts
    for (int r = 0; r < R; ++r) v[r] = _mm256_set1_epi32(x);
  }

  friend I operator+(const I& a, const I& b) {
    return per_register<I>([](auto x, auto y) { return _mm256_add_epi32(x, y); }, a, b);
  }
  friend I operator*(const I& a, const I& b) {
    return per_register<I>([](auto x, auto y) { return _mm256_mullo_epi32(x, y); }, a, b);
  }
  friend I lane_min(const I& a, const I& b) {
    return per_register<I>([](auto x, auto y) { return _mm256_min_epi32(x, y); }, a, b);
  }
};

// As many double lanes, two registers per float register: the accumulator's width.
template <int R>
struct Wide8Lanes {
  using D = Wide8Lanes;
  __m256d v[2 * R];

  Wide8Lanes() {
    for (int r = 0; r < 2 * R; ++r) v[r] = _mm256_setzero_pd();
  }
  Wide8Lanes(double x) {  // NOLINT: broadcasts
    for (int r = 0; r < 2 * R; ++r) v[r] = _mm256_set1_pd(x);
  }

  friend D operator+(const D& a, const D& b) {
    return per_register<D>([](auto x, auto y) { return _mm256_add_pd(x, y); }, a, b);
  }
  friend D operator-(const D& a, const D& b) {
    return per_register<D>([](auto x, auto y) { return _mm256_sub_pd(x, y); }, a, b);
  }
  friend D operator*(const D& a, const D& b) {
    return per_register<D>([](auto x, auto y) { return _mm256_mul_pd(x, y); }, a, b);
  }
  // The two double halves' masks narrowed to one float mask per register.
  friend Mask8Lanes<R> operator<=(const D& a, const D& b) {
    Mask8Lanes<R> m;
    const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    for (int r = 0; r < R; ++r) {
      const int lo = _mm256_movemask_pd(_mm256_cmp_pd(a.v[2 * r], b.v[2 * r], _CMP_LE_OQ));
      const int hi = _mm256_movemask_pd(_mm256_cmp_pd(a.v[2 * r + 1], b.v[2 * r + 1], _CMP_LE_OQ));
      const __m256i bits = _mm256_and_si256(_mm256_set1_epi32(lo | (hi << 4)), bit);
      m.m[r] = _mm256_castsi256_ps(_mm256_cmpeq_epi32(bits, bit));
    }
    return m;
  }
};

template <int R>
inline Float8Lanes<R> select(const Mask8Lanes<R>& m, const Float8Lanes<R>& a,
                             const Float8Lanes<R>& b) {
  Float8Lanes<R> out;
  for (int r = 0; r < R; ++r) out.v[r] = _mm256_blendv_ps(b.v[r], a.v[r], m.m[r]);
  return out;
}
template <int R>
inline Int8Lanes<R> select(const Mask8Lanes<R>& m, const Int8Lanes<R>& a, const Int8Lanes<R>& b) {
  Int8Lanes<R> out;
  for (int r = 0; r < R; ++r)
    out.v[r] = _mm256_castps_si256(
        _mm256_blendv_ps(_mm256_castsi256_ps(b.v[r]), _mm256_castsi256_ps(a.v[r]), m.m[r]));
  return out;
}
template <int R>
inline Wide8Lanes<R> select(const Mask8Lanes<R>& m, const Wide8Lanes<R>& a,
                            const Wide8Lanes<R>& b) {
  Wide8Lanes<R> out;
  for (int r = 0; r < R; ++r) {
    // Each 32-bit mask lane sign-extended to 64 bits.
    const __m128i lanes = _mm256_castsi256_si128(_mm256_castps_si256(m.m[r]));
    const __m128i upper = _mm256_extractf128_si256(_mm256_castps_si256(m.m[r]), 1);
    const __m256d lo = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(lanes));
    const __m256d hi = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(upper));
    out.v[2 * r] = _mm256_blendv_pd(b.v[2 * r], a.v[2 * r], lo);
    out.v[2 * r + 1] = _mm256_blendv_pd(b.v[2 * r + 1], a.v[2 * r + 1], hi);
  }
  return out;
}

template <int R>
inline Float8Lanes<R> lane_abs(const Float8Lanes<R>& x) {
  return per_register<Float8Lanes<R>>(
      [](__m256 a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a); }, x);
}
template <int R>
inline Float8Lanes<R> lane_floor(const Float8Lanes<R>& x) {
  return per_register<Float8Lanes<R>>([](__m256 a) { return _mm256_floor_ps(a); }, x);
}
template <int R>
inline Float8Lanes<R> round_nearest(const Float8Lanes<R>& x) {
  return per_register<Float8Lanes<R>>(
      [](__m256 a) { return _mm256_round_ps(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC); },
      x);
}
template <int R>
inline Float8Lanes<R> lane_sqrt(const Float8Lanes<R>& x) {
  return per_register<Float8Lanes<R>>([](__m256 a) { return _mm256_sqrt_ps(a); }, x);
}
template <int R>
inline Int8Lanes<R> lane_to_int(const Float8Lanes<R>& x) {
  return per_register<Int8Lanes<R>>([](__m256 a) { return _mm256_cvttps_epi32(a); }, x);
}
template <int R>
inline Float8Lanes<R> lane_from_int(int i, const Float8Lanes<R>&) {
  return Float8Lanes<R>(static_cast<float>(i));
}
template <int R>
inline Float8Lanes<R> lane_from_int(const Int8Lanes<R>& i, const Float8Lanes<R>&) {
  return per_register<Float8Lanes<R>>([](__m256i a) { return _mm256_cvtepi32_ps(a); }, i);
}
template <int R>
inline Wide8Lanes<R> lane_widen(const Float8Lanes<R>& x) {
  Wide8Lanes<R> out;
  for (int r = 0; r < R; ++r) {
    out.v[2 * r] = _mm256_cvtps_pd(_mm256_castps256_ps128(x.v[r]));
    out.v[2 * r + 1] = _mm256_cvtps_pd(_mm256_extractf128_ps(x.v[r], 1));
  }
  return out;
}
template <int R>
inline Float8Lanes<R> lane_narrow(const Wide8Lanes<R>& x) {
  Float8Lanes<R> out;
  for (int r = 0; r < R; ++r)
    out.v[r] = _mm256_set_m128(_mm256_cvtpd_ps(x.v[2 * r + 1]), _mm256_cvtpd_ps(x.v[2 * r]));
  return out;
}
template <int R>
inline Float8Lanes<R> lane_load(const float* data, const Int8Lanes<R>& index,
                                const Float8Lanes<R>&) {
  return per_register<Float8Lanes<R>>([data](__m256i i) { return _mm256_i32gather_ps(data, i, 4); },
                                      index);
}
// Where the pair is adjacent (step 1), each lane's two floats are one 8-byte element: two
// gathers of four such elements per register, then split into the lower and upper floats.
template <int R>
inline LanePair<Float8Lanes<R>> lane_load_pair(const float* data, const Int8Lanes<R>& index,
                                               int step, const Float8Lanes<R>& tag) {
  if (step != 1) {
    return {lane_load(data, index, tag), lane_load(data, index + Int8Lanes<R>(step), tag)};
  }
  const double* pairs = reinterpret_cast<const double*>(data);  // gathered at 4-byte offsets
  LanePair<Float8Lanes<R>> out;
  for (int r = 0; r < R; ++r) {
    const __m256 first4 =
        _mm256_castpd_ps(_mm256_i32gather_pd(pairs, _mm256_castsi256_si128(index.v[r]), 4));
    const __m256 last4 =
        _mm256_castpd_ps(_mm256_i32gather_pd(pairs, _mm256_extracti128_si256(index.v[r], 1), 4));
    // [a0 b0 a1 b1 | a2 b2 a3 b3] and [a4 b4 a5 b5 | a6 b6 a7 b7]: the a's and b's within each
    // 128-bit half, then the 64-bit quarters in order.
    const __m256 a = _mm256_shuffle_ps(first4, last4, _MM_SHUFFLE(2, 0, 2, 0));
    const __m256 b = _mm256_shuffle_ps(first4, last4, _MM_SHUFFLE(3, 1, 3, 1));
    out.lo.v[r] = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(a), 0xD8));
    out.hi.v[r] = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(b), 0xD8));
  }
  return out;
}

// The exponent primitives of lane_math.h. p 2^n for integral n: the power of two built in the
// exponent field, in two halves. n is first clamped to +-252, where 2^n is already 0 or
// infinity for any p in [1/2, 2], so that each half is a normal float's exponent (|k| <= 126).
template <int R>
inline Float8Lanes<R> scale_pow2(const Float8Lanes<R>& p, const Float8Lanes<R>& n) {
  auto power = [](__m256 k) {
    return _mm256_castsi256_ps(
        _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(k), _mm256_set1_epi32(127)), 23));
  };
  Float8Lanes<R> out;
  for (int r = 0; r < R; ++r) {
    const __m256 clamped =
        _mm256_min_ps(_mm256_max_ps(n.v[r], _mm256_set1_ps(-252.0f)), _mm256_set1_ps(252.0f));
    const __m256 half = _mm256_round_ps(_mm256_mul_ps(clamped, _mm256_set1_ps(0.5f)),
                                        _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
    const __m256 rest = _mm256_sub_ps(clamped, half);
    out.v[r] = _mm256_mul_ps(_mm256_mul_ps(p.v[r], power(half)), power(rest));
  }
  return out;
}
// x = m 2^e with m in [1, 2), for finite normal x > 0.
template <int R>
inline void mantissa_exponent(const Float8Lanes<R>& x, Float8Lanes<R>& m, Float8Lanes<R>& e) {
  for (int r = 0; r < R; ++r) {
    const __m256i bits = _mm256_castps_si256(x.v[r]);
    e.v[r] =
        _mm256_cvtepi32_ps(_mm256_sub_epi32(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(127)));
    m.v[r] = _mm256_castsi256_ps(_mm256_or_si256(
        _mm256_and_si256(bits, _mm256_set1_epi32(0x007FFFFF)), _mm256_set1_epi32(0x3F800000)));
  }
}

// Lanes to and from memory, 8 R values.
template <int R>
inline void load_lanes(const float* p, Float8Lanes<R>& x) {
  for (int r = 0; r < R; ++r) x.v[r] = _mm256_loadu_ps(p + 8 * r);
}
template <int R>
inline void load_lanes(const int* p, Int8Lanes<R>& x) {
  for (int r = 0; r < R; ++r)
    x.v[r] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + 8 * r));
}
template <int R>
inline void store_lanes(int* p, const Int8Lanes<R>& x) {
  for (int r = 0; r < R; ++r) _mm256_storeu_si256(reinterpret_cast<__m256i*>(p + 8 * r), x.v[r]);
}
template <int R>
inline void store_lanes(double* p, const Wide8Lanes<R>& x) {
  for (int r = 0; r < 2 * R; ++r) _mm256_storeu_pd(p + 4 * r, x.v[r]);
}

}  // namespace hvc::simd

#include "core/backend/packet/lane_math.h"

namespace hvc {
template <int R>
struct LaneTraits<simd::Float8Lanes<R>> {
  using Mask = simd::Mask8Lanes<R>;
  using Int = simd::Int8Lanes<R>;
  using Wide = simd::Wide8Lanes<R>;
  using Index = simd::Int8Lanes<R>;
  using Offset = int;
};
}  // namespace hvc
