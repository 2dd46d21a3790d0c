#include "ezlift/geometry/analytic_piece_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ezlift/geometry/angle.h"
#include "fast_trig.h"

namespace ezlift::geometry {
namespace {

/// Positions and heading directions along a piece for the certified loop below: MotionPiece::
/// stateAt's half-angle form with one (fast, ~1 ulp) sine/cosine pair per arc state, and the
/// heading's cosine and sine by angle addition instead of three more calls.
class PieceTrace {
 public:
  explicit PieceTrace(const MotionPiece& piece)
      : x0_(piece.start.x), y0_(piece.start.y), kappa_(piece.curvature()), straight_(piece.turn == Turn::Straight) {
    detail::sinCos(piece.start.psi, s0_, c0_);
  }
  /// Position (x, y) and heading direction (c, s) = (cos ψ, sin ψ) at arc length `arc`.
  void at(double arc, double& x, double& y, double& c, double& s) const {
    if (straight_) {
      x = x0_ + arc * c0_;
      y = y0_ + arc * s0_;
      c = c0_;
      s = s0_;
      return;
    }
    const double half = 0.5 * kappa_ * arc;
    double sh, ch;
    detail::sinCos(half, sh, ch);
    const double chord = (half == 0.0) ? arc : 2.0 * sh / kappa_;
    const double cm = c0_ * ch - s0_ * sh;  // cos, sin of ψ0 + half
    const double sm = s0_ * ch + c0_ * sh;
    x = x0_ + chord * cm;
    y = y0_ + chord * sm;
    c = cm * ch - sm * sh;  // ψ0 + 2·half
    s = sm * ch + cm * sh;
  }

 private:
  double x0_, y0_, kappa_;
  bool straight_;
  double c0_ = 1.0, s0_ = 0.0;
};

/// Distance (LU) from the zone's centre: a square root unless the squares could overflow.
double distanceFrom(double dx, double dy) {
  constexpr double kSquareSafe = 1e150;
  return (std::abs(dx) < kSquareSafe && std::abs(dy) < kSquareSafe) ? std::sqrt(dx * dx + dy * dy) : std::hypot(dx, dy);
}

bool validPiece(const MotionPiece& piece) {
  return isFinite(piece.start) && std::isfinite(piece.length) && piece.length >= 0.0 &&
         (piece.turn == Turn::Straight || (std::isfinite(piece.turn_radius) && piece.turn_radius > 0.0));
}

// Angle of the position on the turning circle, measured from the circle's centre.
double circleAngleAtStart(const MotionPiece& piece) {
  return piece.turn == Turn::Left ? piece.start.psi - 0.5 * kPi : piece.start.psi + 0.5 * kPi;
}

// First s in [0, length] at which β(s) = beta0 + kappa·s satisfies cos β > a, or −1 if never.
double firstEntryCosAbove(double beta0, double kappa, double length, double a) {
  if (a >= 1.0) return -1.0;
  if (a < -1.0) return 0.0;
  const double h = std::acos(a);  // set: |wrap(β)| < h
  if (std::abs(wrapToPi(beta0)) < h) return 0.0;
  const double delta = kappa > 0.0 ? wrapToTwoPi(-h - beta0) : wrapToTwoPi(beta0 - h);
  const double s = delta / std::abs(kappa);
  return s <= length ? s : -1.0;
}

}  // namespace

double minDistanceToPoint(const MotionPiece& piece, const Eigen::Vector2d& point) {
  const Eigen::Vector2d p0 = piece.start.position();
  if (piece.turn == Turn::Straight) {
    const Eigen::Vector2d h = piece.start.headingVector();
    const double t = std::clamp((point - p0).dot(h), 0.0, piece.length);
    return (p0 + t * h - point).norm();
  }
  const Eigen::Vector2d c = piece.turnCenter();
  const double radius = piece.turn_radius;
  const Eigen::Vector2d rel = point - c;
  const double rho = rel.norm();
  const double sweep = piece.length / radius;  // rad, ≥ 0
  if (sweep >= kTwoPi || rho == 0.0) return std::abs(rho - radius);
  const double phi0 = circleAngleAtStart(piece);
  const double phi_p = std::atan2(rel.y(), rel.x());
  // Angle travelled from the start to reach the point's direction.
  const double travel = piece.turn == Turn::Left ? wrapToTwoPi(phi_p - phi0) : wrapToTwoPi(phi0 - phi_p);
  if (travel <= sweep) return std::abs(rho - radius);
  const LiftedState e = piece.end();
  return std::min((p0 - point).norm(), (Eigen::Vector2d(e.x, e.y) - point).norm());
}

double firstDomainExitArcLength(const MotionPiece& piece, const Domain& exact_domain, double tolerance) {
  if (!validPiece(piece)) return 0.0;
  const double t = std::max(tolerance, 0.0);
  const Domain domain{exact_domain.x_min - t, exact_domain.x_max + t, exact_domain.y_min - t, exact_domain.y_max + t};
  if (!domain.contains(piece.start.x, piece.start.y)) return 0.0;
  double best = -1.0;
  const auto consider = [&best](double s) {
    if (s >= 0.0 && (best < 0.0 || s < best)) best = s;
  };
  if (piece.turn == Turn::Straight) {
    const double cx = std::cos(piece.start.psi);
    const double cy = std::sin(piece.start.psi);
    const LiftedState e = piece.end();
    if (domain.contains(e.x, e.y)) return -1.0;  // convex domain, convex segment
    if (cx > 0.0) consider((domain.x_max - piece.start.x) / cx);
    if (cx < 0.0) consider((domain.x_min - piece.start.x) / cx);
    if (cy > 0.0) consider((domain.y_max - piece.start.y) / cy);
    if (cy < 0.0) consider((domain.y_min - piece.start.y) / cy);
    return best < 0.0 ? 0.0 : std::min(best, piece.length);
  }
  const Eigen::Vector2d c = piece.turnCenter();
  const double radius = piece.turn_radius;
  const double kappa = piece.curvature();
  const double phi0 = circleAngleAtStart(piece);
  // Position = c + R(cos φ, sin φ), φ(s) = φ0 + κ s. Leaving through a side is cos(φ − θ) > a.
  consider(firstEntryCosAbove(phi0, kappa, piece.length, (domain.x_max - c.x()) / radius));
  consider(firstEntryCosAbove(phi0 - kPi, kappa, piece.length, (c.x() - domain.x_min) / radius));
  consider(firstEntryCosAbove(phi0 - 0.5 * kPi, kappa, piece.length, (domain.y_max - c.y()) / radius));
  consider(firstEntryCosAbove(phi0 + 0.5 * kPi, kappa, piece.length, (c.y() - domain.y_min) / radius));
  if (best < 0.0) {
    // Guard against rounding: the exact end point must be inside too.
    const LiftedState e = piece.end();
    if (!domain.contains(e.x, e.y)) return piece.length;
  }
  return best;
}

namespace {

/// The certified search of analytic_piece_check.h along `piece` against `zone`: −1 when the
/// whole piece is certified free, otherwise the arc length of a visited point where G ≤ floor
/// (or of the last visited point when the evaluation cap ends it). Without probes that point is
/// the first one threatened (within tolerance) and every point before it is certified free.
/// With probes (kProbe) a hit may be reported further on, at a point found by extrapolating G
/// past the certified steps: it is threatened, but points before it need not be free. The
/// verdict "free" rests on the certified steps alone either way.
template <bool kProbe>
double threatSearch(const MotionPiece& piece, const EngagementZone& zone, const AnalyticCheckOptions& options) {
  if (!validPiece(piece)) return 0.0;
  const double r_max = zone.maxRange();
  const double tol = std::max(options.tolerance, 0.0);
  if (piece.turn != Turn::Straight) {
    // Every point of the turning circle is at least |‖c − z‖ − R| from the zone's centre z: a
    // far zone is dismissed without minDistanceToPoint's atan2 (bench_collision AnalyticPiece,
    // cardioid: N = 24 5020 → 4623 ns, N = 1000 6126 → 5320 ns with this test).
    const Eigen::Vector2d c = piece.turnCenter();
    if (std::abs((c - zone.center()).norm() - piece.turn_radius) > r_max + tol) return -1.0;
  }
  if (minDistanceToPoint(piece, zone.center()) > r_max + tol) return -1.0;

  const double slope = zone.range().slopeBound();
  const double kappa_abs = std::abs(piece.curvature());
  const double a = 2.0 + kappa_abs * slope;  // coefficient of σ² in the Lipschitz bound
  // Certified floor on G along a free piece: G ≥ floor ⇒ clearance d − ρ ≥ floor/d ≥ tol for
  // d ≤ r_max, and d − ρ ≥ d − r_max > tol beyond the disc grown by tol.
  const double floor = tol * r_max;
  const double length = piece.length;

  // G = d·(d − ρ(ψ − λ)) at each visited state, with cos and sin of ψ − λ from the heading
  // direction and the line of sight (no atan2): EngagementZone::scaledClearance, unrolled.
  const PieceTrace trace(piece);
  const RangeModel& range = zone.range();
  const double cx = zone.center().x(), cy = zone.center().y();
  // G at arc length `at` (NaN at the centre, where G = 0: both read as "not above the floor").
  const auto clearanceG = [&](double at, double* distance) {
    double x, y, cos_psi, sin_psi;
    trace.at(at, x, y, cos_psi, sin_psi);
    const double dx = x - cx, dy = y - cy;
    const double d = distanceFrom(dx, dy);
    *distance = d;
    if (!(d > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    // α = ψ − λ with (cos λ, sin λ) = (dx, dy)/d.
    const double cos_alpha = (cos_psi * dx + sin_psi * dy) / d;
    const double sin_alpha = (sin_psi * dx - cos_psi * dy) / d;
    return d * (d - range.rangeAt(cos_alpha, sin_alpha));
  };
  double s = 0.0;
  double previous_s = 0.0, previous_g = std::numeric_limits<double>::quiet_NaN();
  for (int evaluations = 0; evaluations < options.max_evaluations; ++evaluations) {
    double d = 0.0;
    const double g = clearanceG(s, &d);
    if (!(g > floor)) return s;  // threatened, within tolerance, at the centre, or NaN
    if (s >= length) return -1.0;
    const double margin = g - floor;
    const double b = 2.0 * d + r_max + slope + kappa_abs * d * slope;
    double sigma = 2.0 * margin / (b + std::sqrt(b * b + 4.0 * margin * a));
    sigma = std::max(sigma, d - r_max - tol);  // cannot come within tol of the disc sooner
    if constexpr (kProbe) {
      // Where G falls towards the floor, the certified steps shrink with the margin and take
      // hundreds of evaluations to reach a crossing (the slope bound b is loose). Extrapolate the
      // last two values to the crossing and look a quarter past it: a point under the floor there
      // is a hit found at once. A probe that lands on a free point proves nothing, and the
      // certified steps go on. Probes are not counted against max_evaluations (at most one per
      // step, so the work stays bounded): the cap ends both searches at the same step.
      if (evaluations >= 2 && g < previous_g) {
        const double fall = (previous_g - g) / (s - previous_s);  // > 0
        const double probe = s + 1.25 * margin / fall;
        if (probe > s + sigma && probe <= length) {
          double d_probe = 0.0;
          if (!(clearanceG(probe, &d_probe) > floor)) return probe;
        }
      }
      previous_s = s;
      previous_g = g;
    }
    const double next = std::min(length, s + sigma);
    // The certified step fell below the spacing of doubles: G sits within rounding of the floor,
    // the piece grazes the tolerance band here. Report it (conservative) instead of spinning.
    if (!(next > s)) return s;
    s = next;
  }
  return s;  // evaluation cap reached: report a (conservative) hit
}

}  // namespace

double firstThreatArcLength(const MotionPiece& piece, const EngagementZone& zone, const AnalyticCheckOptions& options) {
  return threatSearch<false>(piece, zone, options);
}

bool pieceAvoidsZone(const MotionPiece& piece, const EngagementZone& zone, const AnalyticCheckOptions& options) {
  return threatSearch<true>(piece, zone, options) < 0.0;
}

}  // namespace ezlift::geometry
