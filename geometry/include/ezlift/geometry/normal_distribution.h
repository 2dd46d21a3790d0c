#pragma once
/// \file normal_distribution.h
/// The standard normal distribution's CDF and upper-tail quantile, accurate in the far tails
/// (the risk computations of path_risk.h need probabilities down to ~1e-300). Pure, thread-safe.

namespace ezlift::geometry {

/// Φ(x) = P(Z ≤ x) for Z ~ Normal(0, 1). Φ(−∞) = 0, Φ(+∞) = 1; NaN gives NaN.
double standardNormalCdf(double x);

/// log Φ(x), accurate for x → −∞ (where Φ underflows) and for x → +∞ (where 1 − Φ is tiny).
double logStandardNormalCdf(double x);

/// The z with P(Z > z) = q, for q in (0, 1) (relative error ~1e-15, also for tiny q).
/// Precondition: 0 < q < 1 (std::invalid_argument otherwise).
double standardNormalUpperQuantile(double q);

}  // namespace ezlift::geometry
