#include "ezlift/geometry/dubins.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>

#include "ezlift/geometry/angle.h"

// Method. The problem is normalised: translate the start to the origin and scale by 1/R so that
// R = 1. The free-heading solver also rotates the chord onto +x as in Shkel & Lumelsky (2001),
// so the start is (0, 0, α) and the goal (d, 0, β); the fixed-heading solver keeps the world
// orientation (see "fixed terminal heading" below). Each word is built from the turning-circle
// centres:
//   * CSC: the straight is the common tangent of the two circles with the right orientation;
//     its heading and length come from the centre difference v (same side: v = p·e(φ);
//     opposite sides: v = p·e(φ) ∓ 2·e⊥(φ)).
//   * CCC: the middle circle touches both end circles, so its centre is at distance 2 from both;
//     both solutions are built and the shorter kept.
// Turn angles follow from tangent-point headings modulo 2π. Lengths and headings are derived
// from the same centre differences, so a rounding error in one is compensated in the other and
// the integrated end state matches the goal to rounding (to first order the tangent conditions
// hold exactly). A candidate is integrated in the normalised frame and dropped if its end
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

/// wrapToTwoPi with fast paths for angles in (−2π, 4π), bitwise the same result: there
/// fmod(angle, 2π) is angle or angle − 2π exactly.
double wrapFast(double angle) {
  if (angle >= 0.0) {
    if (angle < kTwoPi) return angle;
    if (angle < 2.0 * kTwoPi) return angle - kTwoPi;
  } else if (angle > -kTwoPi) {
    const double a = angle + kTwoPi;
    return a >= kTwoPi ? 0.0 : a;
  }
  return wrapToTwoPi(angle);
}

/// An angle mod 2π as a turn amount in [0, 2π − kSnapAngle]; near-full loops become 0.
double turnAmount(double angle) {
  const double a = wrapFast(angle);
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
  // Wrap the headings before subtracting θ: for a huge |ψ| (e.g. −3.1e231, found by fuzzing)
  // ψ − θ rounds to ψ and θ would be lost, while toWorld starts the path at wrapFast(ψ).
  n.alpha = wrapToTwoPi(wrapFast(from.psi) - n.theta);
  n.beta = wrapToTwoPi(wrapFast(to_psi) - n.theta);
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
  // A subnormal radius would make the curvature 1/R infinite (found by fuzzing: NaN end states).
  if (!std::isfinite(radius) || !(radius >= kMinDubinsTurnRadius)) {
    throw std::invalid_argument("Dubins: turn radius must be finite and at least 2.2e-308 (1/R finite)");
  }
  // A huge radius made a turn's length 2πR overflow to inf (found by fuzzing: R = 1.7e308).
  if (radius > kMaxDubinsTurnRadius) {
    throw std::invalid_argument("Dubins: turn radius must be at most 1.1e307 (2πR finite)");
  }
}

/// The world lengths (LU) of a normalised candidate flown from `from`. Not inlined so that the
/// products are rounded to double before anyone sums them: shortestDubinsDistance must equal
/// DubinsPath::length() bitwise even where the compiler could contract a*b + c into an FMA.
/// \throws std::invalid_argument if the path could leave the range of a double: every point of
/// the path lies within its length L of the start, so |start coordinate| + L must be finite,
/// with a margin for rounding. Distance / R can be finite while L is not (found by fuzzing: a
/// 1.9e308 LU chord with R = 2.2e296), and a start near −DBL_MAX turned an end state to −inf.
#if defined(__GNUC__)
__attribute__((noinline))
#endif
std::array<double, 3> worldLengths(const Candidate& c, double radius, const LiftedState& from) {
  const std::array<double, 3> l{{c.lengths[0] * radius, c.lengths[1] * radius, c.lengths[2] * radius}};
  const double reach = std::max(std::abs(from.x), std::abs(from.y)) + (l[0] + l[1] + l[2]);
  if (!std::isfinite(reach * (1.0 + 1e-9))) {
    throw std::invalid_argument("Dubins: the path would leave the range of a double (coordinates plus length overflow)");
  }
  return l;
}

DubinsPath toWorld(const LiftedState& from, const Candidate& c, double radius) {
  DubinsPath path;
  path.start = {from.x, from.y, wrapFast(from.psi)};
  path.word = c.word;
  path.turn_radius = radius;
  path.lengths = worldLengths(c, radius, from);
  return path;
}

// ---- fast sine/cosine and arctangent -----------------------------------------------------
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
#define EZLIFT_DUBINS_INLINE __attribute__((always_inline)) inline
#else
#define EZLIFT_DUBINS_INLINE inline
#endif

std::uint64_t bitsOf(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

double fromBits(std::uint64_t u) {
  double x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

/// cond ? a : b without a branch, for unpredictable conditions off the critical path.
double pick(bool cond, double a, double b) {
  const std::uint64_t mask = std::uint64_t{0} - static_cast<std::uint64_t>(cond);
  return fromBits((bitsOf(a) & mask) | (bitsOf(b) & ~mask));
}

/// s = sin x, c = cos x: reduced to r ∈ [−π/4, π/4] by the nearest multiple q of π/2
/// (Cody–Waite with π/2 in two parts; q·kPio2Hi is exact for |q| < 2^20).
EZLIFT_DUBINS_INLINE void sinCos(double x, double& s, double& c) {
  if (!(std::abs(x) < 1e5)) {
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
double fastAtan2(double y, double x) {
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
  r = swap ? kHalfPi - r : r;
  r = std::signbit(x) ? kPi - r : r;
  return std::signbit(y) ? -r : r;
}

/// An angle reduced to about [−π, π] without fmod (to rounding; for small differences).
double signedAngle(double d) {
  if (!(std::abs(d) < 1e3)) return angleDifference(0.0, d);
  constexpr double kInvTwoPi = 1.0 / kTwoPi;
  constexpr long kOffset = 1000;  // keeps the truncated value positive, so it is a floor
  const long turns = static_cast<long>(d * kInvTwoPi + (0.5 + kOffset)) - kOffset;
  return d - static_cast<double>(turns) * kTwoPi;
}

/// |angleDifference(a, b)|, without fmod (to rounding; it measures a miss).
double absAngleDifference(double a, double b) {
  constexpr double kInvTwoPi = 1.0 / kTwoPi;
  const double d = std::abs(b - a);
  if (!(d < 1e9)) return std::abs(angleDifference(a, b));
  const double turns = static_cast<double>(static_cast<long>(d * kInvTwoPi + 0.5));
  return std::abs(d - turns * kTwoPi);
}

// ---- fixed terminal heading --------------------------------------------------------------
//
// The fixed-heading solver is the planner's hot path (OMPL's nearest-neighbour search calls its
// distance thousands of times per iteration), so it keeps the construction above but spends as
// few transcendental calls as it can:
//   * it works in the world orientation, translated to the start and scaled by 1/R (rotating
//     onto the chord would cost an atan2 and buys no accuracy);
//   * one sine/cosine of each heading serves every word;
//   * each word's tangent headings are known algebraically as unit vectors: e(φ) = v/|v| for
//     the same-side straight, the complex product v·(p + 2i·side)/|v|² for the inner tangent,
//     and for CCC, with a = angle(v) and δ = atan2(h, |v|/2), the middle circle on side σ
//     touches the outer ones at φ1 = a + σδ + side·π/2 and φ2 = a − σδ − side·π/2, where
//     e(σδ) = (|v|/2, σh)/2. From these each candidate gets a cheap lower bound on its length
//     (sameSideTurns, turnLowerBound), the four CSC words side by side in Eigen arrays;
//   * candidates are built (their turn angles from atan2: one per CSC word, two per CCC word
//     shared by both middle circles) in order of their bounds, until no unbuilt bound is at or
//     below the best length built: about 1.05 builds per call on random pairs;
//   * only the shortest candidate is integrated and checked against the goal (quickMiss).
//     Should it miss (it never has in testing: this is the safety net), every candidate is
//     built and checked in order of length with endMiss; if all miss, the least-missing one is
//     returned.
// The result is the shortest candidate that passes the end-state check, ties broken in the enum
// order of DubinsWord and then σ = +1 before σ = −1: exactly what building and checking all of
// them gives (as allDubinsPaths does), because a bound is never above the length it bounds.

constexpr int kSlots = 8;  // candidates: one per CSC word, two (σ = +1, −1) per CCC word
constexpr std::array<DubinsWord, kSlots> kSlotWord{
    {DubinsWord::LSL, DubinsWord::RSR, DubinsWord::LSR, DubinsWord::RSL, DubinsWord::RLR,
     DubinsWord::RLR, DubinsWord::LRL, DubinsWord::LRL}};
/// Signed curvature of the three pieces of each slot (+1 left, 0 straight, −1 right; R = 1).
constexpr std::array<std::array<double, 3>, kSlots> kSlotCurvature{{{{1, 0, 1}},
                                                                   {{-1, 0, -1}},
                                                                   {{1, 0, -1}},
                                                                   {{-1, 0, 1}},
                                                                   {{-1, 1, -1}},
                                                                   {{-1, 1, -1}},
                                                                   {{1, -1, 1}},
                                                                   {{1, -1, 1}}}};
/// Normalised coordinates beyond this would overflow when squared: such problems use hypot and
/// skip the bounds (every candidate is built).
constexpr double kBig = 1e150;
/// A turn's lower bound is lowered by this (rad), far more than the rounding of the unit
/// vectors and of atan2 it has to cover...
constexpr double kBoundMargin = 1e-9;
/// ...and is 0 when the chord of the turn is below this, since the computed turn may then be
/// a snapped full loop (or ~2π where the vectors say ~0).
constexpr double kBoundChord = 1e-8;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Lower bound on the turn θ ∈ [0, 2π) that takes unit heading vector a to unit vector b in
/// sense `side` (+1 left, −1 right), from the chord c = |b − a|: for θ ≤ π,
/// θ = 2·asin(c/2) ≥ c·(1 + c²/24) (a truncated series of positive terms); for θ > π,
/// 2π − θ ≤ c·(1 + (π/2 − 1)·c²/4) since acos(1 − D)/√(2D) is convex in D = c²/2 with values
/// 1 and π/2 at D = 0 and 2.
double turnLowerBound(double ax, double ay, double bx, double by, double side) {
  const double dx = bx - ax;
  const double dy = by - ay;
  const double c2 = dx * dx + dy * dy;
  const double c = std::sqrt(c2);
  const bool at_most_pi = side * (ax * by - ay * bx) >= 0.0;
  const double bound = pick(at_most_pi, c * (1.0 + c2 * (1.0 / 24.0)),
                            kTwoPi - c * (1.0 + c2 * ((kHalfPi - 1.0) / 4.0)));
  return pick(c < kBoundChord, 0.0, bound - kBoundMargin);
}

/// The fixed-heading problem: goal relative to the start over R, world orientation.
struct FixedProblem {
  double x = 0.0, y = 0.0;        ///< goal position (normalised)
  double psi0 = 0.0, psi1 = 0.0;  ///< start and goal headings, wrapped to [0, 2π)
  double cos0 = 1.0, sin0 = 0.0, cos1 = 1.0, sin1 = 0.0;
  double chord = 0.0;             ///< |(x, y)|
  double tolerance = 0.0;         ///< accepted end-state miss
  bool big = false;               ///< a coordinate beyond kBig
};

FixedProblem setUp(const LiftedState& from, const LiftedState& to, double radius) {
  FixedProblem f;
  f.x = (to.x - from.x) / radius;
  f.y = (to.y - from.y) / radius;
  f.big = !(std::max(std::abs(f.x), std::abs(f.y)) < kBig);
  f.chord = f.big ? std::hypot(f.x, f.y) : std::sqrt(f.x * f.x + f.y * f.y);
  if (!std::isfinite(f.chord)) {
    throw std::invalid_argument("Dubins: distance / turn radius overflows");
  }
  f.psi0 = wrapFast(from.psi);
  f.psi1 = wrapFast(to.psi);
  sinCos(f.psi0, f.sin0, f.cos0);
  sinCos(f.psi1, f.sin1, f.cos1);
  f.tolerance = kResidual + kResidualPerUnit * f.chord;
  return f;
}

/// Lower bound on the two turns of LSL (side +1) or RSR (−1) whose straight has unit direction
/// u. The turns t1 (start heading to u) and t3 (u to the goal heading) add up to the heading
/// change w = side·(ψ1 − ψ0) mod 2π, plus 2π exactly when t1 > w. That case is taken only
/// when it is certain by a margin (so that neither turn is near a snapped full loop), from the
/// half-planes of u and e(ψ1) seen from e(ψ0) and, within one half-plane, their order.
double sameSideTurns(const FixedProblem& f, double ux, double uy, double side) {
  const double w = wrapFast(side * (f.psi1 - f.psi0));
  const double sin_t1 = side * (f.cos0 * uy - f.sin0 * ux);
  const double sin_w = side * (f.cos0 * f.sin1 - f.sin0 * f.cos1);
  const double sin_t1_minus_w = side * (f.cos1 * uy - f.sin1 * ux);
  constexpr double m = 2.0 * kBoundChord;
  const bool u_upper = sin_t1 > m, u_lower = sin_t1 < -m;
  const bool g_upper = sin_w > m, g_lower = sin_w < -m;
  const bool loop = (u_lower && g_upper) ||
                    (((u_upper && g_upper) || (u_lower && g_lower)) && sin_t1_minus_w > m);
  return pick(w > kTwoPi - kBoundChord, 0.0, w) + pick(loop, kTwoPi, 0.0) - kBoundChord;
}

/// An upper bound on the end-state miss (position plus heading) of a slot's normalised
/// lengths, integrated from the start in closed form: a turn from heading ψ to ψ' moves the
/// position by ±(e⊥(ψ) − e⊥(ψ')). The last turn is taken to end at e(goal heading) instead of
/// its own end heading, which moves the end position by at most the heading miss; so the
/// heading miss is added rather than compared.
double endMiss(const FixedProblem& f, int slot, const std::array<double, 3>& len) {
  const std::array<double, 3>& k = kSlotCurvature[slot];
  const double psi_a = f.psi0 + k[0] * len[0];
  const double psi_b = psi_a + k[1] * len[1];
  const double heading_miss = absAngleDifference(psi_b + k[2] * len[2], f.psi1);
  double sa, ca;
  sinCos(psi_a, sa, ca);
  double px = k[0] * (sa - f.sin0);
  double py = k[0] * (f.cos0 - ca);
  double sb = sa, cb = ca;
  if (k[1] == 0.0) {
    px += len[1] * ca;
    py += len[1] * sa;
  } else {
    sinCos(psi_b, sb, cb);
    px += k[1] * (sb - sa);
    py += k[1] * (ca - cb);
  }
  px += k[2] * (f.sin1 - sb);
  py += k[2] * (cb - f.cos1);
  const double dx = px - f.x;
  const double dy = py - f.y;
  const double position_miss = f.big ? std::hypot(dx, dy) : std::sqrt(dx * dx + dy * dy);
  return position_miss + heading_miss;
}

/// The candidates of one fixed-heading problem, built lazily in order of their lower bounds.
class FixedSolver {
 public:
  explicit FixedSolver(const FixedProblem& f) : f_(f) {
    // Turning-circle centres (left: +e⊥, right: −e⊥) and the centre differences.
    const double l0x = -f.sin0, l0y = f.cos0;
    const double r0x = f.sin0, r0y = -f.cos0;
    const double l1x = f.x - f.sin1, l1y = f.y + f.cos1;
    const double r1x = f.x + f.sin1, r1y = f.y - f.cos1;
    vx_ = {{l1x - l0x, r1x - r0x, r1x - l0x, l1x - r0x}};
    vy_ = {{l1y - l0y, r1y - r0y, r1y - l0y, l1y - r0y}};
    total_.fill(kInf);
    lb_.fill(0.0);
    feasible_ = 3u;  // LSL, RSR always exist
    if (f.big) {
      bigBounds();
    } else {
      cscBounds();
    }
    // RLR (right circles, v = 1), LRL (left, v = 0): the outer centres at most 4 apart. Any
    // accepted path is at least as long as the chord, less the end-state tolerance.
    const double chord_bound = f.chord - 2.0 * f.tolerance;
    for (int i = 0; i < 2; ++i) {
      const double side = i == 0 ? -1.0 : 1.0;
      const int v = 1 - i;
      const int slot = 4 + 2 * i;
      const std::optional<double> h =
          f.big ? std::nullopt : robustSqrt(4.0 - 0.25 * dist2_[v], 4.0);
      if (!h) {
        lb_[slot] = lb_[slot + 1] = kInf;
        continue;
      }
      feasible_ |= 3u << slot;
      h_[i] = *h;
      if (dist_[v] < kCoincident) continue;  // angle(v) undefined: the bounds stay 0
      const double ax = vx_[v] / dist_[v], ay = vy_[v] / dist_[v];
      for (int j = 0; j < 2; ++j) {
        const double sigma = j == 0 ? 1.0 : -1.0;
        const double dc = 0.25 * dist_[v], ds = 0.5 * sigma * *h;   // e(σδ)
        const double px = ax * dc - ay * ds, py = ax * ds + ay * dc;  // e(a + σδ)
        const double mx = ax * dc + ay * ds, my = ay * dc - ax * ds;  // e(a − σδ)
        const double e1x = -side * py, e1y = side * px;               // e(φ1)
        const double e2x = side * my, e2y = -side * mx;               // e(φ2)
        tx_[slot + j] = e1x;
        ty_[slot + j] = e1y;
        sx_[slot + j] = e2x;
        sy_[slot + j] = e2y;
        const double turns = turnLowerBound(f.cos0, f.sin0, e1x, e1y, side) +
                             turnLowerBound(e1x, e1y, e2x, e2y, -side) +
                             turnLowerBound(e2x, e2y, f.cos1, f.sin1, side);
        lb_[slot + j] = std::max(chord_bound, turns);
      }
    }
  }

  /// The shortest candidate that passes the end-state check (or the least-missing one).
  Candidate shortest() {
    // Build in order of the bounds until no unbuilt bound is at or below the best built length
    // (an equal bound might tie, and ties go to the lower slot).
    int best = -1;
    double best_total = kInf;
    for (;;) {
      // Argmin (lowest slot on ties) and the runner-up bound: built and infeasible slots
      // have kInf.
      int next = 0;
      double least = lb_[0];
      double second = kInf;
      for (int s = 1; s < kSlots; ++s) {
        const double l = lb_[s];
        if (l < least) {
          second = least;
          least = l;
          next = s;
        } else {
          second = std::min(second, l);
        }
      }
      if (!(least <= best_total) || least == kInf) break;
      const int first = build(next);
      for (int s = first; s < first + (first >= 4 ? 2 : 1); ++s) {
        if (total_[s] < best_total || (total_[s] == best_total && s < best)) {
          best_total = total_[s];
          best = s;
        }
      }
      // The other slot of a CCC word was consumed too; otherwise `second` is still exact.
      if (first < 4 && second > best_total) break;
    }
    if (best >= 0) {
      if (quickMiss(best) <= f_.tolerance) return {kSlotWord[best], len_[best]};
    }
    // The safety net: build everything and check in order of length.
    buildAll();
    unsigned checked = 0;
    int least_missing = 0;  // LSL always exists
    double least_miss = kInf;
    for (int s; (s = shortestUnchecked(checked)) >= 0;) {
      const double miss = endMiss(f_, s, len_[s]);
      if (miss <= f_.tolerance) return {kSlotWord[s], len_[s]};
      checked |= 1u << s;
      if (miss < least_miss) {
        least_miss = miss;
        least_missing = s;
      }
    }
    return {kSlotWord[least_missing], len_[least_missing]};
  }

  /// Every word's candidate that passes the end-state check (for a CCC word the shorter of
  /// its two), in enum order, into `out`; if none passes, the least-missing candidate. Returns
  /// the number written.
  int acceptedWords(std::array<Candidate, kSlots>& out) {
    buildAll();
    int n = 0;
    int least_missing = 0;
    double least_miss = kInf;
    for (int s = 0; s < kSlots; ++s) {
      if (!(total_[s] < kInf)) continue;
      const double miss = endMiss(f_, s, len_[s]);
      if (!(miss <= f_.tolerance)) {
        if (miss < least_miss) {
          least_miss = miss;
          least_missing = s;
        }
        continue;
      }
      // The second middle circle of a CCC word replaces the first only if shorter.
      if (n > 0 && out[n - 1].word == kSlotWord[s]) {
        if (total_[s] < total_[s - 1]) out[n - 1] = {kSlotWord[s], len_[s]};
        continue;
      }
      out[n++] = {kSlotWord[s], len_[s]};
    }
    if (n == 0) out[n++] = {kSlotWord[least_missing], len_[least_missing]};
    return n;
  }

 private:
  /// The CSC words' feasibility, straights, unit tangents and lower bounds. The square roots
  /// and divisions of the four words are done side by side in Eigen arrays (packed SIMD).
  void cscBounds() {
    using A4 = Eigen::Array4d;
    const FixedProblem& f = f_;
    const A4 vx = Eigen::Map<const A4>(vx_.data());
    const A4 vy = Eigen::Map<const A4>(vy_.data());
    const A4 d2 = vx * vx + vy * vy;
    Eigen::Map<A4>(dist2_.data()) = d2;
    // Same sides: the straight is |v|. Opposite sides: |v|² = p² + 4, negative p² up to the
    // rounding tolerance (see robustSqrt) clamped to 0.
    A4 arg = d2;
    arg.tail<2>() -= 4.0;
    const A4 root = arg.max(0.0).sqrt();
    dist_[0] = root[0];
    dist_[1] = root[1];
    p_[0] = root[2];
    p_[1] = root[3];
    A4 den;
    den << root[0], root[1], d2[2], d2[3];
    const A4 inv = den.inverse();
    // Unit tangents: v/|v| for the same sides, v·(p + 2i·side)/|v|² for the opposite sides.
    tx_[0] = vx[0] * inv[0];
    ty_[0] = vy[0] * inv[0];
    tx_[1] = vx[1] * inv[1];
    ty_[1] = vy[1] * inv[1];
    for (int i = 0; i < 2; ++i) {
      const double side = i == 0 ? 1.0 : -1.0;
      const int v = 2 + i;
      tx_[v] = (vx[v] * p_[i] - side * 2.0 * vy[v]) * inv[v];
      ty_[v] = (side * 2.0 * vx[v] + vy[v] * p_[i]) * inv[v];
    }
    // LSL, RSR: always feasible.
    for (int i = 0; i < 2; ++i) {
      const double side = i == 0 ? 1.0 : -1.0;
      lb_[i] = dist_[i] < kCoincident  // same circle: a single turn
                   ? turnLowerBound(f.cos0, f.sin0, f.cos1, f.sin1, side)
                   : dist_[i] + sameSideTurns(f, tx_[i], ty_[i], side);
    }
    // LSR, RSL: the chords of the four turns side by side (see turnLowerBound).
    A4 ax, ay, bx, by, sense;
    ax << f.cos0, tx_[2], f.cos0, tx_[3];
    ay << f.sin0, ty_[2], f.sin0, ty_[3];
    bx << tx_[2], f.cos1, tx_[3], f.cos1;
    by << ty_[2], f.sin1, ty_[3], f.sin1;
    sense << 1.0, -1.0, -1.0, 1.0;
    const A4 dx = bx - ax, dy = by - ay;
    const A4 c2 = dx * dx + dy * dy;
    const A4 c = c2.sqrt();
    const A4 at_most_pi = c * (1.0 + c2 * (1.0 / 24.0));
    const A4 beyond_pi = kTwoPi - c * (1.0 + c2 * ((kHalfPi - 1.0) / 4.0));
    const A4 bound = (sense * (ax * by - ay * bx) >= 0.0).select(at_most_pi, beyond_pi);
    const A4 turn = (c < kBoundChord).select(A4::Zero(), bound - kBoundMargin);
    for (int i = 0; i < 2; ++i) {
      const int v = 2 + i;
      if (arg[v] >= -kRootTolerance * std::max(1.0, d2[v])) {
        feasible_ |= 1u << v;
        lb_[v] = turn[2 * i] + p_[i] + turn[2 * i + 1];
      } else {
        lb_[v] = kInf;  // the circles overlap
      }
    }
  }

  /// For coordinates beyond kBig: hypot instead of squares, no bounds (all CSC words are
  /// built; the opposite-side straights equal |v| to rounding); no CCC.
  void bigBounds() {
    for (int i = 0; i < 4; ++i) {
      dist2_[i] = kInf;
      dist_[i] = std::hypot(vx_[i], vy_[i]);
    }
    p_[0] = dist_[2];
    p_[1] = dist_[3];
    feasible_ |= 3u << 2;
    tx_.fill(0.0);  // unused: quickMiss defers to endMiss for huge coordinates
    ty_.fill(0.0);
  }

  /// endMiss for a built slot, but taking the unit vectors at the tangent points from the
  /// construction (exact unit vectors of the centre geometry) turned by the tiny difference ε
  /// between the heading the lengths reach there and the constructed tangent heading, instead
  /// of a sine and cosine of the former. The geometry (every position and heading from the
  /// lengths alone, against the goal) is checked as in endMiss; only the atan2 of the tangent
  /// heading is trusted to match its vector. Falls back to endMiss when ε is not tiny, for the
  /// coincident-centre CCC case and for huge coordinates.
  double quickMiss(int slot) const {
    const FixedProblem& f = f_;
    const std::array<double, 3>& k = kSlotCurvature[slot];
    const std::array<double, 3>& len = len_[slot];
    if (f.big || ((slot >= 4) && !(dist_[slot < 6 ? 1 : 0] >= kCoincident))) {
      return endMiss(f, slot, len);
    }
    const double psi_a = f.psi0 + k[0] * len[0];
    const double psi_b = psi_a + k[1] * len[1];
    const double eps_a = signedAngle(psi_a - tangent_[slot]);
    const double eps_b = signedAngle(psi_b - second_[slot]);
    if (!(std::abs(eps_a) < 1e-6 && std::abs(eps_b) < 1e-6)) return endMiss(f, slot, len);
    // e(φ + ε) = e(φ) + ε·e⊥(φ) to O(ε²) < 1e-12.
    const double ca = tx_[slot] - eps_a * ty_[slot], sa = ty_[slot] + eps_a * tx_[slot];
    const double cb = sx_[slot] - eps_b * sy_[slot], sb = sy_[slot] + eps_b * sx_[slot];
    const double heading_miss = absAngleDifference(psi_b + k[2] * len[2], f.psi1);
    double px = k[0] * (sa - f.sin0);
    double py = k[0] * (f.cos0 - ca);
    if (k[1] == 0.0) {
      px += len[1] * ca;
      py += len[1] * sa;
    } else {
      px += k[1] * (sb - sa);
      py += k[1] * (ca - cb);
    }
    px += k[2] * (f.sin1 - sb);
    py += k[2] * (cb - f.cos1);
    const double dx = px - f.x;
    const double dy = py - f.y;
    return std::sqrt(dx * dx + dy * dy) + heading_miss;
  }

  void set(int slot, double a, double b, double c) {
    len_[slot] = {{a, b, c}};
    total_[slot] = a + b + c;
  }

  /// Builds the candidate(s) of `slot` (both slots of a CCC word), marks them built (bound
  /// kInf) and returns the first slot built. Infeasible slots are only marked.
  int build(int slot) {
    if (slot >= 4) {
      const int first = slot < 6 ? 4 : 6;
      built_ |= 3u << first;
      lb_[first] = lb_[first + 1] = kInf;
      if (feasible_ & (1u << first)) ccc(first);
      return first;
    }
    built_ |= 1u << slot;
    lb_[slot] = kInf;
    if (!(feasible_ & (1u << slot))) return slot;
    if (slot < 2) {
      sameSide(slot, slot == 0 ? 1.0 : -1.0);
    } else {
      opposite(slot, slot == 2 ? 1.0 : -1.0);
    }
    return slot;
  }

  void buildAll() {
    for (int s = 0; s < kSlots; ++s) {
      if (!(built_ & (1u << s))) build(s);
    }
  }

  /// LSL (slot 0, side +1) or RSR (slot 1, side −1).
  void sameSide(int slot, double side) {
    if (dist_[slot] < kCoincident) {
      // Same circle: a single turn; the tangent direction is undefined (and irrelevant).
      tangent_[slot] = second_[slot] = f_.psi0;
      tx_[slot] = sx_[slot] = f_.cos0;
      ty_[slot] = sy_[slot] = f_.sin0;
      return set(slot, 0.0, 0.0, turnAmount(side * (f_.psi1 - f_.psi0)));
    }
    const double phi = fastAtan2(vy_[slot], vx_[slot]);
    tangent_[slot] = second_[slot] = phi;
    sx_[slot] = tx_[slot];
    sy_[slot] = ty_[slot];
    set(slot, turnAmount(side * (phi - f_.psi0)), dist_[slot],
        turnAmount(side * (f_.psi1 - phi)));
  }

  /// LSR (slot 2, side +1) or RSL (slot 3, side −1): φ = angle(v) + side·atan2(2, p), one
  /// atan2 of the complex product v·(p + 2i·side).
  void opposite(int slot, double side) {
    const int i = slot - 2;
    const double p = p_[i];
    const double phi = f_.big ? std::atan2(vy_[slot], vx_[slot]) + side * std::atan2(2.0, p)
                              : fastAtan2(ty_[slot], tx_[slot]);
    tangent_[slot] = second_[slot] = phi;
    sx_[slot] = tx_[slot];
    sy_[slot] = ty_[slot];
    set(slot, turnAmount(side * (phi - f_.psi0)), p, turnAmount(side * (phi - f_.psi1)));
  }

  /// RLR (slots 4, 5; side −1) or LRL (slots 6, 7; side +1): both middle circles, centres
  /// mid ± h·e⊥(a) at distance 2 from the outer centres.
  void ccc(int first) {
    const int i = first == 4 ? 0 : 1;
    const double side = i == 0 ? -1.0 : 1.0;
    const int v = 1 - i;
    const double a = fastAtan2(vy_[v], vx_[v]);
    const double delta = fastAtan2(h_[i], 0.5 * dist_[v]);
    for (int j = 0; j < 2; ++j) {
      const double sigma = j == 0 ? 1.0 : -1.0;
      const double phi1 = a + sigma * delta + side * kHalfPi;
      const double phi2 = a - sigma * delta - side * kHalfPi;
      tangent_[first + j] = phi1;
      second_[first + j] = phi2;
      set(first + j, turnAmount(side * (phi1 - f_.psi0)), turnAmount(-side * (phi2 - phi1)),
          turnAmount(side * (f_.psi1 - phi2)));
    }
  }

  /// The shortest built, feasible, unchecked slot (the lowest slot on ties), or −1.
  int shortestUnchecked(unsigned checked) const {
    int best = -1;
    double least = kInf;
    for (int s = 0; s < kSlots; ++s) {
      if (!(checked & (1u << s)) && total_[s] < least) {
        least = total_[s];
        best = s;
      }
    }
    return best;
  }

  const FixedProblem& f_;
  // Set up in the constructor (where feasible) or built; read only where valid.
  std::array<double, 4> vx_, vy_, dist2_, dist_;  ///< LL, RR, LR, RL centre differences
  std::array<double, 2> p_;            ///< LSR, RSL straight lengths
  /// Per slot, for quickMiss: the heading after the first turn as constructed (tangent_) and
  /// its unit vector (tx_, ty_), and the same after the second piece (second_; sx_, sy_).
  std::array<double, kSlots> tangent_, second_, tx_, ty_, sx_, sy_;
  std::array<double, 2> h_;            ///< RLR, LRL middle-circle offsets
  std::array<double, kSlots> lb_;      ///< lower bounds on the lengths; kInf once built
  std::array<std::array<double, 3>, kSlots> len_;
  std::array<double, kSlots> total_;   ///< kInf: not built or infeasible
  unsigned feasible_ = 0;  ///< per slot
  unsigned built_ = 0;     ///< per slot
};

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
  for (const MotionPiece& piece : pieces()) {
    if (s <= piece.length) {
      LiftedState at = piece.stateAt(s);
      at.psi = wrapToTwoPi(at.psi);
      return at;
    }
    s -= piece.length;
  }
  return end();  // not reached: s < length()
}

LiftedState DubinsPath::end() const {
  LiftedState state = integrate(start, word, lengths, turn_radius);
  state.psi = wrapToTwoPi(state.psi);
  return state;
}

std::vector<DubinsPath> allDubinsPaths(const LiftedState& from, const LiftedState& to,
                                       double turn_radius) {
  checkInput(from, to.x, to.y, to.psi, turn_radius);
  const FixedProblem f = setUp(from, to, turn_radius);
  std::array<Candidate, kSlots> kept;
  const int n = FixedSolver(f).acceptedWords(kept);
  std::vector<DubinsPath> out;
  for (int i = 0; i < n; ++i) out.push_back(toWorld(from, kept[i], turn_radius));
  return out;
}

DubinsPath shortestDubinsPath(const LiftedState& from, const LiftedState& to, double turn_radius) {
  checkInput(from, to.x, to.y, to.psi, turn_radius);
  const FixedProblem f = setUp(from, to, turn_radius);
  return toWorld(from, FixedSolver(f).shortest(), turn_radius);
}

double shortestDubinsDistance(const LiftedState& from, const LiftedState& to,
                              double turn_radius) {
  checkInput(from, to.x, to.y, to.psi, turn_radius);
  const FixedProblem f = setUp(from, to, turn_radius);
  const std::array<double, 3> l = worldLengths(FixedSolver(f).shortest(), turn_radius, from);
  return l[0] + l[1] + l[2];  // as DubinsPath::length()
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
