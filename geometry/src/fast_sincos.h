#pragma once
/// \file fast_sincos.h
/// (Internal.) cos ψ and sin ψ together, without a libm call, for the analytic state check.
///
/// For |ψ| ≤ kFastSinCosMaxArg: ψ = kπ/2 + r with k the nearest integer to 2ψ/π and
/// r = (ψ − k·P1) − k·P2 (P1 + P2 = π/2 to ~2⁻⁸⁵; P1 has 33 significant bits, so k·P1 and the
/// first subtraction are exact for |k| < 2²⁰), then the Taylor polynomials of sin r to r¹⁵ and of
/// cos r to r¹⁶ on |r| ≤ π/4 (+ rounding), by Estrin's scheme: alternating series with decreasing terms, so the
/// truncation errors are at most (π/4)¹⁷/17! < 5·10⁻¹⁷ and (π/4)¹⁸/18! < 3·10⁻¹⁸. The absolute
/// error of each result is a few units of 2⁻⁵³ (test_zone_state_index checks ≤ 4·10⁻¹⁶ against
/// std::sin/std::cos); callers that decide by it must charge such an error (zone_state_index.h
/// charges 2⁻³⁰ relative). Outside that range (and for NaN) it returns std::cos and std::sin.
/// Pure and thread-safe.

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ezlift::geometry {

/// Largest |ψ| (rad) evaluated by the polynomial path.
inline constexpr double kFastSinCosMaxArg = 1.0e5;

struct SinCos {
  double cos;
  double sin;
};

/// (cos ψ, sin ψ), see the file comment.
inline SinCos fastSinCos(double psi) {
  if (!(std::abs(psi) <= kFastSinCosMaxArg)) return {std::cos(psi), std::sin(psi)};
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kP1 = 1.57079632673412561417e+00;  // π/2, first 33 bits (fdlibm pio2_1)
  constexpr double kP2 = 6.07710050650619224932e-11;  // π/2 − kP1 (fdlibm pio2_1t)
  // k = the nearest integer to 2ψ/π by the 1.5·2⁵² trick (round to nearest in the default
  // rounding mode; exact for |2ψ/π| < 2⁵¹); its low bits are those of the sum's significand.
  constexpr double kRound = 0x1.8p52;
  const double shifted = psi * kTwoOverPi + kRound;
  const double kd = shifted - kRound;
  std::uint64_t bits;
  std::memcpy(&bits, &shifted, sizeof bits);
  const int q = static_cast<int>(bits & 3u);  // k mod 4 (two's complement for k < 0)
  const double r = (psi - kd * kP1) - kd * kP2;
  // sin r = r + r·z·S(z), cos r = 1 + z·C(z), z = r², with S(z) = −1/3! + z/5! − … − z⁶/15! and
  // C(z) = −1/2! + z/4! − … + z⁷/16!, evaluated by Estrin's scheme (shorter dependency chains
  // than Horner; every term is far below the leading 1 or r, so the rounding stays ~1 ulp).
  const double z = r * r, z2 = z * z, z4 = z2 * z2;
  const double s_poly = (-1.0 / 6 + z * (1.0 / 120)) + z2 * (-1.0 / 5040 + z * (1.0 / 362880)) +
                        z4 * ((-1.0 / 39916800 + z * (1.0 / 6227020800.0)) + z2 * (-1.0 / 1307674368000.0));
  const double c_poly = (-0.5 + z * (1.0 / 24)) + z2 * (-1.0 / 720 + z * (1.0 / 40320)) +
                        z4 * ((-1.0 / 3628800 + z * (1.0 / 479001600.0)) +
                              z2 * (-1.0 / 87178291200.0 + z * (1.0 / 20922789888000.0)));
  const double sr = r + (r * z) * s_poly;
  const double cr = 1.0 + z * c_poly;
  // Quadrant q = k mod 4 without a branch: (cos ψ, sin ψ) = rotations of (cr, sr) by qπ/2.
  // The factors are 0 or ±1, so the products and sums below are exact.
  static constexpr double kCc[4] = {1, 0, -1, 0}, kCs[4] = {0, -1, 0, 1};
  static constexpr double kSc[4] = {0, 1, 0, -1}, kSs[4] = {1, 0, -1, 0};
  return {kCc[q] * cr + kCs[q] * sr, kSc[q] * cr + kSs[q] * sr};
}

}  // namespace ezlift::geometry
