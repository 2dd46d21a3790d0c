// The free-terminal-heading Dubins solver: shortestDubinsPathToPoint (LS, RS, LR, RL words).
#include <cmath>
#include <limits>
#include <optional>

#include "dubins_construction.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"

namespace ezlift::geometry {
namespace {

using namespace detail;

// ---- free terminal heading ---------------------------------------------------------------

/// LS (side = +1) or RS (side = −1): tangent from the start circle to the goal point.
std::optional<Candidate> turnStraight(const Normalised& n, double side) {
  const Vec2 c0 = circleCentre({0.0, 0.0}, n.alpha, side);
  const Vec2 w = n.goal() - c0;
  const double dist2 = w.squaredNorm();
  // The goal is T + p·e(φ) with T = c0 − side·e⊥(φ): w = p·e(φ) − side·e⊥(φ).
  const std::optional<double> p = robustSqrt(dist2 - 1.0, dist2);
  if (!p) return std::nullopt;
  const double phi = angleOf(w) + side * std::atan2(1.0, *p);
  const DubinsWord word = side > 0 ? DubinsWord::LSL : DubinsWord::RSR;
  return Candidate{word, {turnAmount(side * (phi - n.alpha)), *p, 0.0}};
}

/// LR (side = +1) or RL (side = −1): the second circle touches the start circle and passes
/// through the goal point; both intersections are tried and the shorter kept.
std::optional<Candidate> turnTurn(const Normalised& n, double side) {
  const Vec2 c0 = circleCentre({0.0, 0.0}, n.alpha, side);
  const Vec2 w = n.goal() - c0;
  const double dist = w.norm();
  // Centre cm of the second circle: |cm − c0| = 2, |cm − goal| = 1, so 1 ≤ dist ≤ 3.
  if (dist < 1.0 - 1e-12 || dist > 3.0 + 1e-12 || dist == 0.0) return std::nullopt;
  const double along = (3.0 + dist * dist) / (2.0 * dist);
  const std::optional<double> h = robustSqrt(4.0 - along * along, 4.0);
  if (!h) return std::nullopt;
  const Vec2 axis = w / dist;
  const DubinsWord word = side > 0 ? DubinsWord::LRL : DubinsWord::RLR;
  std::optional<Candidate> best;
  for (double sign : {1.0, -1.0}) {
    const Vec2 cm = c0 + along * axis + sign * *h * perp(axis);
    const double phi1 = angleOf(side * (c0 - cm)) - kHalfPi;
    // The goal G lies on the circle turning −side at cm: e⊥(φ_end) = −side·(cm − G).
    const double phi_end = angleOf(side * (n.goal() - cm)) - kHalfPi;
    const Candidate c{word, {turnAmount(side * (phi1 - n.alpha)),
                             turnAmount(-side * (phi_end - phi1)), 0.0}};
    if (!accepted(n, residual(n, c, true))) continue;
    if (!best || total(c) < total(*best)) best = c;
  }
  return best;
}

}  // namespace

DubinsPath shortestDubinsPathToPoint(const LiftedState& from, const Eigen::Vector2d& to,
                                     double turn_radius) {
  checkInput(from, to.x(), to.y(), 0.0, turn_radius);
  const Normalised n = normalise(from, to, 0.0, turn_radius);
  std::optional<Candidate> best;
  std::optional<Candidate> least_missing;
  double least_miss = std::numeric_limits<double>::infinity();
  for (const auto& c : {turnStraight(n, 1.0), turnStraight(n, -1.0), turnTurn(n, 1.0),
                        turnTurn(n, -1.0)}) {
    if (!c) continue;
    const double miss = residual(n, *c, true);
    if (!accepted(n, miss)) {
      if (miss < least_miss) {
        least_miss = miss;
        least_missing = c;
      }
      continue;
    }
    if (!best || total(*c) < total(*best)) best = c;
  }
  if (!best) best = least_missing;
  // At least one of LS and RS exists: the start circles touch only at the start point, so the
  // goal is outside (or on) at least one of them. Guard anyway with a plain fixed-heading solve.
  if (!best) {
    const LiftedState goal{to.x(), to.y(), from.psi};
    return shortestDubinsPath(from, goal, turn_radius);
  }
  return toWorld(from, *best, turn_radius);
}

}  // namespace ezlift::geometry
