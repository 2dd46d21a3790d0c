#include "ezlift/geometry/dubins.h"

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "ezlift/geometry/angle.h"

// Method. The problem is normalised as in Shkel & Lumelsky (2001): translate the start to the
// origin, rotate the chord onto +x and scale by 1/R, so the start is (0, 0, α), the goal
// (d, 0, β) and R = 1. Each word is then built from the turning-circle centres:
//   * CSC: the straight is the common tangent of the two circles with the right orientation;
//     its heading and length come from the centre difference v (same side: v = p·e(φ);
//     opposite sides: v = p·e(φ) ∓ 2·e⊥(φ)).
//   * CCC: the middle circle touches both end circles, so its centre is at distance 2 from both;
//     both solutions are built and the shorter kept.
// Turn angles follow from tangent-point headings modulo 2π. Lengths and headings are derived
// from the same centre differences, so a rounding error in one is compensated in the other and
// the integrated end state matches the goal to rounding (to first order the tangent conditions
// hold exactly). Each candidate is integrated in the normalised frame and dropped if its end
// state misses the goal; the world path is the normalised one scaled by R from the real start.
//
// Tolerances (normalised units, so relative to R):
//   kSnapAngle      a turn angle within this of 2π is a full loop and becomes 0 (e.g. a tangent
//                   heading computed 1 ulp behind the start heading must not add a loop);
//   kCoincident     circle centres closer than this are treated as the same circle;
//   kRootTolerance  negative arguments of sqrt no larger than this (times the magnitude of the
//                   terms) are rounding and clamped to 0; larger ones mean the word is infeasible;
//   kResidual       the end-state miss at which a candidate is discarded (a safety net; the
//                   construction errors are below 1e-11 in practice), plus kResidualPerUnit·d
//                   for the rounding of far goals.

namespace ezlift::geometry {
namespace {

using Vec2 = Eigen::Vector2d;

constexpr double kSnapAngle = 1e-10;
constexpr double kCoincident = 1e-10;
constexpr double kRootTolerance = 1e-12;
constexpr double kResidual = 1e-8;
constexpr double kResidualPerUnit = 1e-13;
constexpr double kHalfPi = 0.5 * kPi;

Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
/// Rotated +90°.
Vec2 perp(const Vec2& v) { return {-v.y(), v.x()}; }
double angleOf(const Vec2& v) { return std::atan2(v.y(), v.x()); }

/// An angle mod 2π as a turn amount in [0, 2π − kSnapAngle]; near-full loops become 0.
double turnAmount(double angle) {
  const double a = wrapToTwoPi(angle);
  return (a > kTwoPi - kSnapAngle) ? 0.0 : a;
}

/// Square root of an argument that may be negative by rounding only; nullopt if truly negative.
/// `scale` is the magnitude of the terms the argument was computed from.
std::optional<double> robustSqrt(double arg, double scale) {
  if (arg >= 0.0) return std::sqrt(arg);
  if (arg >= -kRootTolerance * std::max(1.0, scale)) return 0.0;
  return std::nullopt;
}

/// Centre of the left (+1) or right (−1) turning circle of a state, normalised (R = 1).
Vec2 circleCentre(const Vec2& position, double psi, double side) {
  return position + side * perp(unit(psi));
}

/// The problem in the normalised frame.
struct Normalised {
  double d = 0.0;      ///< chord length / R
  double theta = 0.0;  ///< chord direction in the world (rad)
  double alpha = 0.0;  ///< start heading relative to the chord, in [0, 2π)
  double beta = 0.0;   ///< goal heading relative to the chord, in [0, 2π)
  Vec2 goal() const { return {d, 0.0}; }
};

Normalised normalise(const LiftedState& from, const Vec2& to, double to_psi, double radius) {
  Normalised n;
  const double dx = to.x() - from.x;
  const double dy = to.y() - from.y;
  n.d = std::hypot(dx, dy) / radius;
  if (!std::isfinite(n.d)) {
    throw std::invalid_argument("Dubins: distance / turn radius overflows");
  }
  n.theta = (dx == 0.0 && dy == 0.0) ? 0.0 : std::atan2(dy, dx);
  n.alpha = wrapToTwoPi(from.psi - n.theta);
  n.beta = wrapToTwoPi(to_psi - n.theta);
  return n;
}

/// A candidate in normalised units: the angles / lengths of its three pieces for R = 1.
struct Candidate {
  DubinsWord word;
  std::array<double, 3> lengths;
};

double total(const Candidate& c) { return c.lengths[0] + c.lengths[1] + c.lengths[2]; }

LiftedState integrate(const LiftedState& start, DubinsWord word,
                      const std::array<double, 3>& lengths, double radius) {
  const std::array<Turn, 3> turns = turnsOf(word);
  LiftedState state = start;
  for (int i = 0; i < 3; ++i) {
    MotionPiece piece;
    piece.start = state;
    piece.turn = turns[i];
    piece.length = lengths[i];
    piece.turn_radius = radius;
    state = piece.end();
  }
  return state;
}

/// End-state miss of a normalised candidate (position, and heading unless free).
double residual(const Normalised& n, const Candidate& c, bool free_heading) {
  const LiftedState end = integrate({0.0, 0.0, n.alpha}, c.word, c.lengths, 1.0);
  double miss = std::hypot(end.x - n.d, end.y);
  if (!free_heading) miss = std::max(miss, std::abs(angleDifference(end.psi, n.beta)));
  return miss;
}

/// Whether a residual is small enough for the candidate to be kept.
bool accepted(const Normalised& n, double miss) {
  return miss <= kResidual + kResidualPerUnit * n.d;
}

// ---- CSC ---------------------------------------------------------------------------------

/// LSL (side = +1) or RSR (side = −1).
Candidate sameSideCsc(const Normalised& n, double side) {
  const Vec2 c0 = circleCentre({0.0, 0.0}, n.alpha, side);
  const Vec2 c1 = circleCentre(n.goal(), n.beta, side);
  const Vec2 v = c1 - c0;
  const double dist = v.norm();
  const DubinsWord word = side > 0 ? DubinsWord::LSL : DubinsWord::RSR;
  if (dist < kCoincident) {
    // Same circle: a single turn; the tangent direction is undefined (and irrelevant).
    return {word, {0.0, 0.0, turnAmount(side * (n.beta - n.alpha))}};
  }
  const double phi = angleOf(v);
  return {word, {turnAmount(side * (phi - n.alpha)), dist, turnAmount(side * (n.beta - phi))}};
}

/// LSR (side = +1) or RSL (side = −1): the inner tangent of the two circles.
std::optional<Candidate> oppositeSideCsc(const Normalised& n, double side) {
  const Vec2 c0 = circleCentre({0.0, 0.0}, n.alpha, side);
  const Vec2 c1 = circleCentre(n.goal(), n.beta, -side);
  const Vec2 v = c1 - c0;
  const double dist2 = v.squaredNorm();
  // v = p·e(φ) − side·2·e⊥(φ), so |v|² = p² + 4 and φ = angle(v) + side·atan2(2, p).
  const std::optional<double> p = robustSqrt(dist2 - 4.0, dist2);
  if (!p) return std::nullopt;
  const double phi = angleOf(v) + side * std::atan2(2.0, *p);
  const DubinsWord word = side > 0 ? DubinsWord::LSR : DubinsWord::RSL;
  return Candidate{word, {turnAmount(side * (phi - n.alpha)), *p, turnAmount(side * (phi - n.beta))}};
}

// ---- CCC ---------------------------------------------------------------------------------

/// Angles of the CCC path whose outer circles (turning `side`) have centres c0, c1 and whose
/// middle circle (turning −side) has centre cm, with |cm − c0| = |cm − c1| = 2 (to rounding),
/// starting at heading `alpha` and ending at the goal heading `beta`.
std::array<double, 3> cccAngles(const Vec2& c0, const Vec2& cm, const Vec2& c1, double alpha,
                                double beta, double side) {
  // At a tangency point P between a circle turning `side` at centre c and one turning −side at
  // centre c', the heading φ satisfies e⊥(φ) = side·(c − P) = side·(c − c')/2.
  const double phi1 = angleOf(side * (c0 - cm)) - kHalfPi;
  const double phi2 = angleOf(side * (c1 - cm)) - kHalfPi;
  return {turnAmount(side * (phi1 - alpha)), turnAmount(-side * (phi2 - phi1)),
          turnAmount(side * (beta - phi2))};
}

/// LRL (side = +1) or RLR (side = −1); the shorter of the two middle circles.
std::optional<Candidate> ccc(const Normalised& n, double side) {
  const Vec2 c0 = circleCentre({0.0, 0.0}, n.alpha, side);
  const Vec2 c1 = circleCentre(n.goal(), n.beta, side);
  const Vec2 v = c1 - c0;
  const double dist2 = v.squaredNorm();
  const std::optional<double> h = robustSqrt(4.0 - 0.25 * dist2, 4.0);
  if (!h) return std::nullopt;
  const double dist = std::sqrt(dist2);
  // Any direction will do when the outer circles coincide.
  const Vec2 normal = dist < kCoincident ? perp(unit(n.alpha)) : Vec2(perp(v) / dist);
  const Vec2 mid = 0.5 * (c0 + c1);
  const DubinsWord word = side > 0 ? DubinsWord::LRL : DubinsWord::RLR;
  std::optional<Candidate> best;
  for (double sign : {1.0, -1.0}) {
    const Vec2 cm = mid + sign * *h * normal;
    const Candidate c{word, cccAngles(c0, cm, c1, n.alpha, n.beta, side)};
    if (!accepted(n, residual(n, c, false))) continue;
    if (!best || total(c) < total(*best)) best = c;
  }
  return best;
}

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

// ---- assembly ----------------------------------------------------------------------------

void checkInput(const LiftedState& from, double to_x, double to_y, double to_psi,
                double radius) {
  if (!isFinite(from)) throw std::invalid_argument("Dubins: start state is not finite");
  if (!std::isfinite(to_x) || !std::isfinite(to_y) || !std::isfinite(to_psi)) {
    throw std::invalid_argument("Dubins: goal is not finite");
  }
  if (!std::isfinite(radius) || !(radius > 0.0)) {
    throw std::invalid_argument("Dubins: turn radius must be finite and > 0");
  }
}

DubinsPath toWorld(const LiftedState& from, const Candidate& c, double radius) {
  DubinsPath path;
  path.start = {from.x, from.y, wrapToTwoPi(from.psi)};
  path.word = c.word;
  path.turn_radius = radius;
  for (int i = 0; i < 3; ++i) path.lengths[i] = c.lengths[i] * radius;
  return path;
}

/// The normalised candidates of all words that pass the end-state check, in enum order. If
/// (against expectation) none passes, the least-missing candidate is kept so that a path is
/// always returned.
std::vector<Candidate> candidates(const Normalised& n) {
  std::vector<std::optional<Candidate>> raw;
  raw.push_back(sameSideCsc(n, 1.0));
  raw.push_back(sameSideCsc(n, -1.0));
  raw.push_back(oppositeSideCsc(n, 1.0));
  raw.push_back(oppositeSideCsc(n, -1.0));
  raw.push_back(ccc(n, -1.0));
  raw.push_back(ccc(n, 1.0));
  std::vector<Candidate> out;
  std::optional<Candidate> least_missing;
  double least_miss = std::numeric_limits<double>::infinity();
  for (const auto& c : raw) {
    if (!c) continue;
    const double miss = residual(n, *c, false);
    if (accepted(n, miss)) {
      out.push_back(*c);
    } else if (miss < least_miss) {
      least_miss = miss;
      least_missing = c;
    }
  }
  if (out.empty() && least_missing) out.push_back(*least_missing);
  return out;
}

}  // namespace

std::string toString(DubinsWord word) {
  switch (word) {
    case DubinsWord::LSL: return "LSL";
    case DubinsWord::RSR: return "RSR";
    case DubinsWord::LSR: return "LSR";
    case DubinsWord::RSL: return "RSL";
    case DubinsWord::RLR: return "RLR";
    case DubinsWord::LRL: return "LRL";
  }
  return "?";
}

std::array<Turn, 3> turnsOf(DubinsWord word) {
  switch (word) {
    case DubinsWord::LSL: return {Turn::Left, Turn::Straight, Turn::Left};
    case DubinsWord::RSR: return {Turn::Right, Turn::Straight, Turn::Right};
    case DubinsWord::LSR: return {Turn::Left, Turn::Straight, Turn::Right};
    case DubinsWord::RSL: return {Turn::Right, Turn::Straight, Turn::Left};
    case DubinsWord::RLR: return {Turn::Right, Turn::Left, Turn::Right};
    case DubinsWord::LRL: return {Turn::Left, Turn::Right, Turn::Left};
  }
  return {Turn::Straight, Turn::Straight, Turn::Straight};
}

double DubinsPath::length() const { return lengths[0] + lengths[1] + lengths[2]; }

std::vector<MotionPiece> DubinsPath::pieces() const {
  const std::array<Turn, 3> turns = turnsOf(word);
  std::vector<MotionPiece> out;
  LiftedState state = start;
  for (int i = 0; i < 3; ++i) {
    if (!(lengths[i] > 0.0)) continue;
    MotionPiece piece;
    piece.start = state;
    piece.turn = turns[i];
    piece.length = lengths[i];
    piece.turn_radius = turn_radius;
    state = piece.end();
    out.push_back(piece);
  }
  return out;
}

LiftedState DubinsPath::stateAt(double s) const {
  if (!(s > 0.0)) s = 0.0;  // also maps NaN to the start
  if (s >= length()) return end();
  const std::array<Turn, 3> turns = turnsOf(word);
  LiftedState state = start;
  for (int i = 0; i < 3; ++i) {
    MotionPiece piece;
    piece.start = state;
    piece.turn = turns[i];
    piece.length = lengths[i];
    piece.turn_radius = turn_radius;
    if (s <= lengths[i] || i == 2) {
      LiftedState at = piece.stateAt(std::min(s, lengths[i]));
      at.psi = wrapToTwoPi(at.psi);
      return at;
    }
    s -= lengths[i];
    state = piece.end();
  }
  return end();  // not reached
}

LiftedState DubinsPath::end() const {
  LiftedState state = integrate(start, word, lengths, turn_radius);
  state.psi = wrapToTwoPi(state.psi);
  return state;
}

std::vector<DubinsPath> allDubinsPaths(const LiftedState& from, const LiftedState& to,
                                       double turn_radius) {
  checkInput(from, to.x, to.y, to.psi, turn_radius);
  const Normalised n = normalise(from, to.position(), to.psi, turn_radius);
  std::vector<DubinsPath> out;
  for (const Candidate& c : candidates(n)) out.push_back(toWorld(from, c, turn_radius));
  return out;
}

DubinsPath shortestDubinsPath(const LiftedState& from, const LiftedState& to, double turn_radius) {
  checkInput(from, to.x, to.y, to.psi, turn_radius);
  const Normalised n = normalise(from, to.position(), to.psi, turn_radius);
  const std::vector<Candidate> all = candidates(n);
  // LSL and RSR always exist, so `all` is never empty; guard anyway.
  if (all.empty()) return toWorld(from, sameSideCsc(n, 1.0), turn_radius);
  const Candidate* best = &all.front();
  for (const Candidate& c : all) {
    if (total(c) < total(*best)) best = &c;
  }
  return toWorld(from, *best, turn_radius);
}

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
