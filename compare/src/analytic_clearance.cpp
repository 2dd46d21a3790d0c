#include "ezlift/compare/analytic_clearance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "ezlift/geometry/analytic_piece_check.h"
#include "ezlift/geometry/angle.h"

namespace ezlift::compare {

using geometry::EngagementZone;
using geometry::kTwoPi;
using geometry::LiftedState;
using geometry::MotionPiece;

namespace {

constexpr int kAngleSamples = 96;
constexpr int kPieceSamples = 64;
constexpr double kGolden = 0.6180339887498949;

// Golden-section minimisation of f on [a, b] (iterations fixed); returns the smallest value seen.
template <typename F>
double goldenMin(F&& f, double a, double b, int iterations, double best) {
  double x1 = b - kGolden * (b - a), x2 = a + kGolden * (b - a);
  double f1 = f(x1), f2 = f(x2);
  best = std::min({best, f1, f2});
  for (int k = 0; k < iterations; ++k) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - kGolden * (b - a);
      f1 = f(x1);
      best = std::min(best, f1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + kGolden * (b - a);
      f2 = f(x2);
      best = std::min(best, f2);
    }
  }
  return best;
}

// Indices of the `k` smallest values (distinct indices), best first.
template <std::size_t K, std::size_t N>
std::array<int, K> smallest(const std::array<double, N>& v) {
  std::array<int, K> idx;
  idx.fill(-1);
  for (int i = 0; i < static_cast<int>(N); ++i) {
    for (std::size_t k = 0; k < K; ++k) {
      if (idx[k] < 0 || v[static_cast<std::size_t>(i)] < v[static_cast<std::size_t>(idx[k])]) {
        for (std::size_t m = K - 1; m > k; --m) idx[m] = idx[m - 1];
        idx[k] = i;
        break;
      }
    }
  }
  return idx;
}

}  // namespace

double headingPlaneDistance(const LiftedState& state, const EngagementZone& zone) {
  if (zone.contains(state)) return 0.0;
  const Eigen::Vector2d w = state.position() - zone.center();
  const double d = w.norm();
  const double cpsi = std::cos(state.psi), spsi = std::sin(state.psi);
  const geometry::RangeModel& range = zone.range();
  // Distance from w to the boundary point at world angle λ: ρ(ψ − λ)·(cos λ, sin λ).
  const auto at = [&](double lambda) {
    const double cl = std::cos(lambda), sl = std::sin(lambda);
    // cos(ψ − λ), sin(ψ − λ)
    const double rho = range.rangeAt(cpsi * cl + spsi * sl, spsi * cl - cpsi * sl);
    return std::hypot(w.x() - rho * cl, w.y() - rho * sl);
  };
  // The radial point on the line of sight: distance d − ρ(ψ − λ).
  double best = std::max(0.0, d - zone.threatRange(state));
  std::array<double, kAngleSamples> f;
  const double step = kTwoPi / kAngleSamples;
  for (int k = 0; k < kAngleSamples; ++k) f[static_cast<std::size_t>(k)] = at(k * step);
  for (double v : f) best = std::min(best, v);
  for (int k : smallest<2>(f)) best = goldenMin(at, (k - 1) * step, (k + 1) * step, 30, best);
  return best;
}

double stateClearance(const LiftedState& state, const std::vector<EngagementZone>& zones) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& z : zones) {
    if (z.distance(state) - z.maxRange() >= best) continue;  // cannot be closer
    best = std::min(best, headingPlaneDistance(state, z));
    if (best == 0.0) break;
  }
  return best;
}

double pieceClearance(const MotionPiece& piece, const std::vector<EngagementZone>& zones) {
  // Only zones whose disc comes within the start state's clearance of the piece can matter.
  const double bound = stateClearance(piece.start, zones);
  std::vector<EngagementZone> near;
  for (const auto& z : zones) {
    if (geometry::minDistanceToPoint(piece, z.center()) - z.maxRange() <= bound) near.push_back(z);
  }
  const auto at = [&](double s) { return stateClearance(piece.stateAt(std::clamp(s, 0.0, piece.length)), near); };
  double best = bound;
  if (piece.length <= 0.0 || best == 0.0) return best;
  std::array<double, kPieceSamples + 1> f;
  const double step = piece.length / kPieceSamples;
  for (int k = 0; k <= kPieceSamples; ++k) f[static_cast<std::size_t>(k)] = at(k * step);
  for (double v : f) best = std::min(best, v);
  for (int k : smallest<3>(f)) {
    if (best == 0.0) break;
    best = goldenMin(at, std::max(0.0, (k - 1) * step), std::min(piece.length, (k + 1) * step), 30, best);
  }
  return best;
}

double meshPieceClearanceBound(double error_bound, const meshes::MeshWorldOptions& options, double r_max) {
  return error_bound + meshes::capsuleCoverDeviation(options) * std::sqrt(1.0 + r_max * r_max);
}

}  // namespace ezlift::compare
