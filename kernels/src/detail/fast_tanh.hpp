#pragma once
// Vectorised hyperbolic tangent for the reservoir step.
//
// Why: std::tanh on double is scalar here (about 15 ns per element), as slow as the whole
// matrix product of a batched step. This version runs on full SIMD vectors, has no branches
// (both halves are computed and blended) and keeps NaN. Accuracy is measured against a long
// double reference in tests/kernels/test_reservoir_step.cpp (within a few ulp).
//
// Algorithm (Cephes): |x| < 0.625: x + x^3 P(x^2)/Q(x^2) (double) or an odd polynomial
// (float); otherwise (s - 1)/(s + 1) with s = exp(2|x|), exp by Cody-Waite range reduction
// and a Taylor polynomial, |2x| clamped where tanh is +-1 to the last bit.
#include "simd.hpp"

namespace rcnav::kernels::detail {

inline Vec<double> tanh_vec(Vec<double> x) noexcept {
  using V = Vec<double>;
  using I = IVec<double>;
  const V zero = {};
  const V ax = x < zero ? -x : x;
  const I small = ax < broadcast(0.625);

  // Small |x|: rational approximation, relative error below 1e-16 on [0, 0.625].
  const V s2 = x * x;
  const V P = (-9.64399179425052238628e-1 * s2 - 9.92877231001918586564e1) * s2 -
              1.61468768441708447952e3;
  const V Q = ((s2 + 1.12811678491632931402e2) * s2 + 2.23548839060100448583e3) * s2 +
              4.84406305325125486048e3;

  // Large |x|: s = exp(y), y = 2|x| clamped to 40 (tanh(20) is 1 in double). "y > 40 ? 40 : y"
  // keeps a NaN.
  V y = ax + ax;
  y = y > broadcast(40.0) ? broadcast(40.0) : y;
  const V magic = broadcast(0x1.8p52);  // adding it rounds to an integer held in the low bits
  const V t = y * 1.4426950408889634074 + magic;
  const V kf = t - magic;
  const V r = (y - kf * 6.93147180369123816490e-01) - kf * 1.90821492927058770002e-10;
  // exp(r), |r| <= ln2/2: Taylor series to degree 13 (truncation below 1e-17 relative).
  V p = broadcast(1.0 / 6227020800.0);
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const I k = (I)t - (I)magic;
  const V scale = (V)((k + 1023) << 52);
  const V s = p * scale;

  // One division serves both halves.
  const V num = small ? P : s - 1.0;
  const V den = small ? Q : s + 1.0;
  const V q = num / den;
  const V large = x < zero ? -q : q;
  // s2 == 0 (x = +-0 or x*x underflows): tanh(x) = x, keeping the sign of zero.
  const V tanh_small = s2 == zero ? x : x + x * (s2 * q);
  return small ? tanh_small : large;
}

inline Vec<float> tanh_vec(Vec<float> x) noexcept {
  using V = Vec<float>;
  using I = IVec<float>;
  const V zero = {};
  const V ax = x < zero ? -x : x;
  const I small = ax < broadcast(0.625f);

  // Small |x|: odd polynomial.
  const V z = x * x;
  V ps = broadcast(-5.70498872745e-3f);
  ps = ps * z + 2.06390887954e-2f;
  ps = ps * z - 5.37397155531e-2f;
  ps = ps * z + 1.33314422036e-1f;
  ps = ps * z - 3.33332819422e-1f;
  const V tanh_small = z == zero ? x : (ps * z) * x + x;  // z == 0: keep x (and -0)

  // Large |x|: y = 2|x| clamped to 20 (tanh(10) is 1 in float).
  V y = ax + ax;
  y = y > broadcast(20.0f) ? broadcast(20.0f) : y;
  const V magic = broadcast(0x1.8p23f);
  const V t = y * 1.44269504088896341f + magic;
  const V kf = t - magic;
  const V r = (y - kf * 0.693359375f) - kf * -2.12194440e-4f;
  V p = broadcast(1.0f / 5040.0f);  // Taylor series of exp to degree 7
  p = p * r + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  const I k = (I)t - (I)magic;
  const V s = p * (V)((k + 127) << 23);
  const V q = (s - 1.0f) / (s + 1.0f);
  const V large = x < zero ? -q : q;
  return small ? tanh_small : large;
}

// out[i] = tanh(in[i]) for i < n; in and out may be the same array.
template <class T>
inline void tanh_array(const T* in, T* out, long n) noexcept {
  constexpr int L = kLanes<T>;
  long i = 0;
  for (; i + L <= n; i += L) store<T>(out + i, tanh_vec(load<T>(in + i)));
  if (i < n) {
    const int count = static_cast<int>(n - i);
    store_partial<T>(out + i, tanh_vec(load_partial<T>(in + i, count)), count);
  }
}

}  // namespace rcnav::kernels::detail
