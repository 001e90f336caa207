// exp, exp2, log2 and pow on packets of lanes, for any of the packet types (simd_lanes.h for
// AVX-512, simd_lanes_avx2.h for AVX2): polynomials accurate to a few float ulps, since libm's
// scalar calls would cost more than the lanes save. Each packet type gives round_nearest,
// scale_pow2 (p 2^n) and mantissa_exponent (x = m 2^e); the rest is written once here.
#pragma once

namespace hvc::simd {

template <typename F>
concept Packet = requires {
  F::kLanes;
};

// c[0] x^(N-1) + c[1] x^(N-2) + ... + c[N-1], by Horner's rule.
template <Packet F, int N>
inline F horner(const F& x, const float (&c)[N]) {
  F p = c[0];
  for (int i = 1; i < N; ++i) p = p * x + c[i];
  return p;
}

// e^r for |r| <= ln(2)/2 by its Taylor series to r^7 (remainder below 5e-9 relatively).
template <Packet F>
inline F exp_reduced(const F& r) {
  static constexpr float kTaylor[] = {1.0f / 5040.0f, 1.0f / 720.0f, 1.0f / 120.0f, 1.0f / 24.0f,
                                      1.0f / 6.0f,    0.5f,          1.0f,          1.0f};
  return horner(r, kTaylor);
}
// 2^n e^r, NaN kept.
template <Packet F>
inline F scale_exp(const F& x, const F& n, const F& r) {
  return select(x == x, scale_pow2(exp_reduced(r), n), x);
}
// Arguments beyond +-200 are clamped: the result is 0 or infinity either way.
template <Packet F>
inline F clamp_exponent(const F& x) {
  return lane_min(lane_max(x, F(-200.0f)), F(200.0f));
}
template <Packet F>
inline F lane_exp(const F& x) {
  const F c = clamp_exponent(x);
  const F n = round_nearest(c * 1.44269504f);
  // Cody and Waite: ln 2 in two parts, so that n ln 2 is subtracted without rounding.
  const F r = (c - n * 0.693145752f) - n * 1.42860677e-6f;
  return scale_exp(x, n, r);
}
template <Packet F>
inline F lane_exp2(const F& x) {
  const F c = clamp_exponent(x);
  const F n = round_nearest(c);
  return scale_exp(x, n, (c - n) * 0.693147181f);
}
// log2 x for x > 0: x = 2^e m with m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s) with
// s = (m - 1) / (m + 1), |s| < 0.172, by its series to s^11.
template <Packet F>
inline F lane_log2(const F& x) {
  F m, e;
  mantissa_exponent(x, m, e);
  const auto high = m > 1.41421356f;
  m = select(high, m * 0.5f, m);
  e = select(high, e + 1.0f, e);
  const F s = (m - 1.0f) / (m + 1.0f);
  const F s2 = s * s;
  static constexpr float kAtanh[] = {2.0f / 11.0f, 2.0f / 9.0f, 2.0f / 7.0f,
                                     2.0f / 5.0f,  2.0f / 3.0f, 2.0f};
  return e + (horner(s2, kAtanh) * s) * 1.44269504f;
}
// x^n for x > 0 (the renderer's specular term asks for nothing else).
template <Packet F>
inline F lane_pow(const F& x, float n) {
  return lane_exp2(lane_log2(x) * n);
}
// The same with an exponent per lane (a shininess that varies over the volume).
template <Packet F>
inline F lane_pow(const F& x, const F& n) {
  return lane_exp2(lane_log2(x) * n);
}

}  // namespace hvc::simd
