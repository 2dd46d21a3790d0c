// The fixed-heading Dubins solver: shortestDubinsPath, shortestDubinsDistance, allDubinsPaths.
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "dubins_construction.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"
#include "fast_trig.h"

namespace ezlift::geometry {
namespace {

using namespace detail;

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
  f.psi0 = wrapToTwoPi(from.psi);
  f.psi1 = wrapToTwoPi(to.psi);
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
  const double w = wrapToTwoPi(side * (f.psi1 - f.psi0));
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
  const double heading_miss = absAngleDifferenceFast(psi_b + k[2] * len[2], f.psi1);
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
    turn_lb_.fill(0.0);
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
        turn_lb_[slot] = turn_lb_[slot + 1] = kInf;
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
        turn_lb_[slot + j] = turns;
      }
    }
  }

  /// A lower bound (normalised length) on every candidate this solver can return, the safety
  /// net's included: the CSC words' bounds, and the CCC words' turn bounds without the chord
  /// bound (which holds only for a candidate that passes the end-state check).
  double leastBound() const {
    double least = std::min({lb_[0], lb_[1], lb_[2], lb_[3]});
    for (int s = 4; s < kSlots; ++s) least = std::min(least, turn_lb_[s]);
    return least;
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
    const double eps_a = wrapToPiFast(psi_a - tangent_[slot]);
    const double eps_b = wrapToPiFast(psi_b - second_[slot]);
    if (!(std::abs(eps_a) < 1e-6 && std::abs(eps_b) < 1e-6)) return endMiss(f, slot, len);
    // e(φ + ε) = e(φ) + ε·e⊥(φ) to O(ε²) < 1e-12.
    const double ca = tx_[slot] - eps_a * ty_[slot], sa = ty_[slot] + eps_a * tx_[slot];
    const double cb = sx_[slot] - eps_b * sy_[slot], sb = sy_[slot] + eps_b * sx_[slot];
    const double heading_miss = absAngleDifferenceFast(psi_b + k[2] * len[2], f.psi1);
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
  std::array<double, kSlots> turn_lb_;  ///< CCC slots: the turns' part of lb_ (constructor only)
  std::array<std::array<double, 3>, kSlots> len_;
  std::array<double, kSlots> total_;   ///< kInf: not built or infeasible
  unsigned feasible_ = 0;  ///< per slot
  unsigned built_ = 0;     ///< per slot
};

}  // namespace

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

double shortestDubinsDistanceBelow(const LiftedState& from, const LiftedState& to, double turn_radius,
                                   double cutoff) {
  checkInput(from, to.x, to.y, to.psi, turn_radius);
  const FixedProblem f = setUp(from, to, turn_radius);
  FixedSolver solver(f);
  // Every candidate's length is at least its bound, and the bounds sit ~1e-9 (normalised) below
  // the lengths, far more than the rounding of the scaling by R: the distance exceeds the cutoff.
  if (solver.leastBound() * turn_radius > cutoff) return kInf;
  const std::array<double, 3> l = worldLengths(solver.shortest(), turn_radius, from);
  return l[0] + l[1] + l[2];  // as shortestDubinsDistance
}

}  // namespace ezlift::geometry
