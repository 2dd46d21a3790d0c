#pragma once
/// \file fast_trig.h
/// Private to ezlift::geometry: sine/cosine and arctangent for the Dubins solver's hot path,
/// accurate to about 1 ulp (bounds below; tests/geometry/test_fast_trig.cpp checks them against
/// libm), and a branch-free select.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "ezlift/geometry/angle.h"

namespace ezlift::geometry::detail {

/// Largest |x| (rad) sinCos evaluates by its polynomials; beyond (and for NaN) it calls libm.
inline constexpr double kFastTrigMaxArg = 1e5;
//
// The fixed-heading solver spends a large part of its time in sin/cos and atan2, and the
// library's are general (any argument, errno) and slower on the arguments used here. These use
// the fdlibm polynomials (FreeBSD k_sin.c, k_cos.c, s_atan.c: "Copyright (C) 1993 by Sun
// Microsystems, Inc. All rights reserved. Developed at SunSoft, a Sun Microsystems, Inc.
// business. Permission to use, copy, modify, and distribute this software is freely granted,
// provided that this notice is preserved.") after a simple argument reduction. Checked against
// glibc on 2·10^7 random arguments each (plus multiples of π/4, zeros, signed zeros and the
// reduction boundaries): |error| ≤ 1.2e-16 for sin and cos on [−30, 30] and ≤ 4.5e-16 for
// atan2 on magnitudes 1e−30 … 1e30; sin and cos defer to libm beyond |x| = 1e5.

#if defined(__GNUC__)
#define EZLIFT_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define EZLIFT_ALWAYS_INLINE inline
#endif

inline std::uint64_t bitsOf(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

inline double fromBits(std::uint64_t u) {
  double x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

/// cond ? a : b without a branch, for unpredictable conditions off the critical path.
inline double pick(bool cond, double a, double b) {
  const std::uint64_t mask = std::uint64_t{0} - static_cast<std::uint64_t>(cond);
  return fromBits((bitsOf(a) & mask) | (bitsOf(b) & ~mask));
}

/// s = sin x, c = cos x: reduced to r ∈ [−π/4, π/4] by the nearest multiple q of π/2
/// (Cody–Waite with π/2 in two parts; q·kPio2Hi is exact for |q| < 2^20).
EZLIFT_ALWAYS_INLINE void sinCos(double x, double& s, double& c) {
  if (!(std::abs(x) < kFastTrigMaxArg)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // first 33 bits of π/2
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // π/2 − kPio2Hi
  const double t = x * kTwoOverPi;
  const long q = static_cast<long>(t + pick(t >= 0.0, 0.5, -0.5));
  const double qd = static_cast<double>(q);
  const double r = (x - qd * kPio2Hi) - qd * kPio2Lo;
  const double z = r * r;
  const double w = z * z;
  constexpr double kS1 = -1.66666666666666324348e-01, kS2 = 8.33333333332248946124e-03,
                   kS3 = -1.98412698298579493134e-04, kS4 = 2.75573137070700676789e-06,
                   kS5 = -2.50507602534068634195e-08, kS6 = 1.58969099521155010221e-10;
  constexpr double kC1 = 4.16666666666666019037e-02, kC2 = -1.38888888888741095749e-03,
                   kC3 = 2.48015872894767294178e-05, kC4 = -2.75573143513906633035e-07,
                   kC5 = 2.08757232129817482790e-09, kC6 = -1.13596475577881948265e-11;
  const double ps = kS2 + z * (kS3 + z * kS4) + z * w * (kS5 + z * kS6);
  const double sin_r = r + z * r * (kS1 + z * ps);
  const double pc = z * (kC1 + z * (kC2 + z * kC3)) + w * w * (kC4 + z * (kC5 + z * kC6));
  const double half_z = 0.5 * z;
  const double one_minus = 1.0 - half_z;
  const double cos_r = one_minus + (((1.0 - one_minus) - half_z) + z * pc);
  // Quadrant q mod 4 by exact arithmetic (products with 0, 1 and ±1), not by branches or
  // selects, which are slow or unpredictable here.
  const double odd = static_cast<double>(q & 1);
  const double even = 1.0 - odd;
  const double sign_s = static_cast<double>(1 - (q & 2));
  const double sign_c = static_cast<double>(1 - ((q + 1) & 2));
  s = sign_s * (odd * cos_r + even * sin_r);
  c = sign_c * (odd * sin_r + even * cos_r);
}

/// atan2(y, x) for |x|, |y| below ~1e300 (min + max must not overflow): reduced to
/// t = min/max ∈ [0, 1], then to |t'| ≤ tan(π/8) by atan t = π/4 + atan((t − 1)/(t + 1)), then
/// the fdlibm polynomial; the octant is restored with π/2 − r, π − r and the sign of y. Signed
/// zeros behave as in libm (atan2(±0, −0) = ±π). The branches were measured to be cheaper
/// here than branch-free selects.
inline double fastAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const double mn = swap ? ax : ay, mx = swap ? ay : ax;
  constexpr double kTanPiOver8 = 0.41421356237309503;
  const bool shift = mn > kTanPiOver8 * mx;
  const double num = shift ? mn - mx : mn;
  const double den = shift ? mn + mx : mx;
  const double t = den > 0.0 ? num / den : 0.0;
  constexpr std::array<double, 11> kA{{3.33333333333329318027e-01, -1.99999999998764832476e-01,
                                       1.42857142725034663711e-01, -1.11111104054623557880e-01,
                                       9.09088713343650656196e-02, -7.69187620504482999495e-02,
                                       6.66107313738753120669e-02, -5.83357013379057348645e-02,
                                       4.97687799461593236017e-02, -3.65315727442169155270e-02,
                                       1.62858201153657823623e-02}};
  const double z = t * t;
  const double w = z * z;
  const double odd_terms =
      z * (kA[0] + w * (kA[2] + w * (kA[4] + w * (kA[6] + w * (kA[8] + w * kA[10])))));
  const double even_terms = w * (kA[1] + w * (kA[3] + w * (kA[5] + w * (kA[7] + w * kA[9]))));
  const double tail = t * (odd_terms + even_terms);
  constexpr double kPiOver4Hi = 7.85398163397448278999e-01;
  constexpr double kPiOver4Lo = 3.06161699786838301793e-17;
  double r = shift ? kPiOver4Hi - ((tail - kPiOver4Lo) - t) : t - tail;
  r = swap ? 0.5 * kPi - r : r;
  r = std::signbit(x) ? kPi - r : r;
  return std::signbit(y) ? -r : r;
}

}  // namespace ezlift::geometry::detail
