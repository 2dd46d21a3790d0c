// Tests of the robust Dubins solver: end-state exactness and optimality over 10^6 mixed and
// adversarial pairs, an independent root-finding brute force, the lazy selection against the
// exhaustive one, shortestDubinsDistance against the path length (bitwise), known values, the
// free-heading variant and the DubinsPath accessors.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"
#include "test_case_count.h"

using namespace ezlift::geometry;

namespace {

using Vec2 = Eigen::Vector2d;

constexpr double kEndTolerance = 1e-9;  // position (LU) and heading (rad)

std::string describe(const LiftedState& a, const LiftedState& b, double radius) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "from (%.17g, %.17g, %.17g) to (%.17g, %.17g, %.17g) R %.17g",
                a.x, a.y, a.psi, b.x, b.y, b.psi, radius);
  return buf;
}

double positionError(const LiftedState& a, const LiftedState& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

double headingError(const LiftedState& a, const LiftedState& b) {
  return std::abs(angleDifference(a.psi, b.psi));
}

// ---- pair generators ---------------------------------------------------------------------

class PairGenerator {
 public:
  explicit PairGenerator(unsigned seed) : rng_(seed) {}

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  double heading() { return uniform(0.0, kTwoPi); }
  double radius() {
    static constexpr std::array<double, 6> kRadii{{0.01, 0.05, 0.1, 0.3, 1.0, 3.0}};
    return kRadii[pick(static_cast<int>(kRadii.size()))];
  }
  LiftedState randomState() { return {uniform(-2.0, 2.0), uniform(-2.0, 2.0), heading()}; }

  /// Centre of the left (side +1) or right (−1) turning circle of a state.
  static Vec2 centre(const LiftedState& s, double side, double radius) {
    return s.position() + side * radius * Vec2(-std::sin(s.psi), std::cos(s.psi));
  }
  /// The state on the circle of centre c turning `side` with heading psi.
  static LiftedState onCircle(const Vec2& c, double side, double radius, double psi) {
    const Vec2 p = c - side * radius * Vec2(-std::sin(psi), std::cos(psi));
    return {p.x(), p.y(), psi};
  }

  /// One pair of a category; returns its name.
  const char* make(int category, LiftedState& from, LiftedState& to, double& radius) {
    radius = this->radius();
    from = randomState();
    switch (category) {
      case 0:  // uniform random
        to = randomState();
        return "random";
      case 1:  // coincident
        to = from;
        return "coincident";
      case 2:  // same position, different heading (sometimes ±1e-12 or ±π)
        to = from;
        to.psi = from.psi + std::array<double, 5>{{uniform(-kPi, kPi), 1e-12, -1e-12, kPi,
                                                   -kPi}}[pick(5)];
        return "same position";
      case 3: {  // colinear: goal on the start's heading line, ahead or behind
        const double s = uniform(-3.0, 3.0);
        to = {from.x + s * std::cos(from.psi), from.y + s * std::sin(from.psi), from.psi};
        to.psi += std::array<double, 4>{{0.0, kPi, 1e-12, -1e-12}}[pick(4)];
        return "colinear";
      }
      case 4:  // headings ±1e-12 apart, random positions
        to = randomState();
        to.psi = from.psi + (pick(2) ? 1e-12 : -1e-12);
        return "headings 1e-12 apart";
      case 5: {  // distance ~1e-12
        const double a = heading();
        const double dist = uniform(0.1e-12, 3e-12);
        to = {from.x + dist * std::cos(a), from.y + dist * std::sin(a),
              std::array<double, 3>{{from.psi, heading(), from.psi + 1e-12}}[pick(3)]};
        return "distance 1e-12";
      }
      case 6: {  // chord exactly 4R (± rounding), random headings
        const double a = heading();
        const double dist = 4.0 * radius * (1.0 + std::array<double, 3>{{0.0, 1e-15, -1e-15}}[pick(3)]);
        to = {from.x + dist * std::cos(a), from.y + dist * std::sin(a), heading()};
        if (pick(2)) {  // headings making the chord the line of centres
          from.psi = a + kPi / 2;
          to.psi = from.psi;
        }
        return "chord 4R";
      }
      case 7: {  // centres of same-side circles exactly 4R or 2R apart (CCC/CSC switches)
        const double side = pick(2) ? 1.0 : -1.0;
        const double other = pick(2) ? side : -side;  // opposite sides: 2R is the LSR/RSL switch
        const Vec2 c0 = centre(from, side, radius);
        const double dist = (other == side ? 4.0 : 2.0) * radius;
        const Vec2 c1 = c0 + dist * Vec2(std::cos(heading()), std::sin(heading()));
        to = onCircle(c1, other, radius, heading());
        return "centres 4R/2R";
      }
      case 8: {  // goal on one of the start's turning circles (tangent or random heading)
        const double side = pick(2) ? 1.0 : -1.0;
        const double psi = heading();
        to = onCircle(centre(from, side, radius), side, radius, psi);
        if (pick(2)) to.psi = heading();
        return "goal on start circle";
      }
      case 9: {  // start on one of the goal's turning circles
        to = randomState();
        const double side = pick(2) ? 1.0 : -1.0;
        from = onCircle(centre(to, side, radius), side, radius, heading());
        if (pick(2)) from.psi = heading();
        return "start on goal circle";
      }
      case 10: {  // unwrapped headings far from [0, 2π)
        to = randomState();
        from.psi += kTwoPi * (pick(2001) - 1000);
        to.psi -= kTwoPi * pick(1000);
        return "unwrapped headings";
      }
      default: {  // tiny or huge radius relative to the distances
        radius = pick(2) ? 1e-4 : 50.0;
        to = randomState();
        return "extreme radius";
      }
    }
  }

 private:
  std::mt19937_64 rng_;
};

constexpr int kCategories = 12;

void checkPathShape(const DubinsPath& path, std::string& why) {
  const std::array<Turn, 3> turns = turnsOf(path.word);
  for (int i = 0; i < 3; ++i) {
    const double l = path.lengths[i];
    if (!(l >= 0.0) || !std::isfinite(l)) why += " negative/non-finite length;";
    if (turns[i] != Turn::Straight && !(l < kTwoPi * path.turn_radius)) why += " turn >= 2piR;";
  }
}

// ---- independent brute force -------------------------------------------------------------
// For each word, the first arc length t is scanned densely over one full turn and the
// condition that makes the rest of the word close is solved by bisection:
//   CSC: the line leaving the state after t must be tangent (with the right orientation) to
//        the goal's final circle: signed distance of that centre from the line = ±R;
//   CCC: the middle circle after t must touch the goal's final circle: centre distance = 2R.
// The remaining lengths follow from the tangency point; every candidate is integrated with a
// closed form written here and kept only if it reaches the goal.

struct BruteState {
  Vec2 p;
  double psi;
};

double sideOf(Turn t) { return t == Turn::Left ? 1.0 : (t == Turn::Right ? -1.0 : 0.0); }
Vec2 heading(double psi) { return {std::cos(psi), std::sin(psi)}; }
Vec2 leftNormal(double psi) { return {-std::sin(psi), std::cos(psi)}; }

BruteState advance(const BruteState& s, double side, double len, double radius) {
  if (side == 0.0) return {s.p + len * heading(s.psi), s.psi};
  const Vec2 c = s.p + side * radius * leftNormal(s.psi);
  const double psi = s.psi + side * len / radius;
  return {c - side * radius * leftNormal(psi), psi};
}

double mod2pi(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}

/// Roots of f on [0, span] by sampling and bisection.
std::vector<double> roots(const std::function<double(double)>& f, double span, int samples) {
  std::vector<double> out;
  double x0 = 0.0;
  double f0 = f(x0);
  for (int k = 1; k <= samples; ++k) {
    const double x1 = span * k / samples;
    const double f1 = f(x1);
    if (f0 == 0.0) out.push_back(x0);
    if ((f0 < 0.0 && f1 > 0.0) || (f0 > 0.0 && f1 < 0.0)) {
      double lo = x0, hi = x1, flo = f0;
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        const double fm = f(mid);
        if ((fm < 0.0) == (flo < 0.0)) {
          lo = mid;
          flo = fm;
        } else {
          hi = mid;
        }
      }
      out.push_back(0.5 * (lo + hi));
    }
    x0 = x1;
    f0 = f1;
  }
  return out;
}

/// Brute-force shortest length over all six words (infinity if nothing was found).
double bruteForceLength(const LiftedState& from, const LiftedState& to, double radius,
                        int samples = 720) {
  const BruteState start{from.position(), from.psi};
  double best = std::numeric_limits<double>::infinity();
  const double span = kTwoPi * radius;
  for (DubinsWord word : {DubinsWord::LSL, DubinsWord::RSR, DubinsWord::LSR, DubinsWord::RSL,
                          DubinsWord::RLR, DubinsWord::LRL}) {
    const std::array<Turn, 3> turns = turnsOf(word);
    const double sa = sideOf(turns[0]);
    const double sb = sideOf(turns[1]);
    const double sc = sideOf(turns[2]);
    const Vec2 c_goal = to.position() + sc * radius * leftNormal(to.psi);
    // Completes the word from first arc t: the remaining two lengths, or false.
    auto complete = [&](double t, double& second, double& third) {
      const BruteState s1 = advance(start, sa, t, radius);
      if (sb == 0.0) {
        second = heading(s1.psi).dot(c_goal - s1.p);
        if (second < -1e-9) return false;
        second = std::max(second, 0.0);
        third = mod2pi(sc * (to.psi - s1.psi)) * radius;
      } else {
        const Vec2 cm = s1.p + sb * radius * leftNormal(s1.psi);
        const Vec2 touch = 0.5 * (cm + c_goal);
        // Velocity on the middle circle at the touching point.
        const Vec2 r = touch - cm;
        const Vec2 vel = sb * Vec2(-r.y(), r.x());
        const double psi2 = std::atan2(vel.y(), vel.x());
        second = mod2pi(sb * (psi2 - s1.psi)) * radius;
        third = mod2pi(sc * (to.psi - psi2)) * radius;
      }
      return true;
    };
    std::function<double(double)> condition;
    if (sb == 0.0) {
      condition = [&](double t) {
        const BruteState s1 = advance(start, sa, t, radius);
        const Vec2 e = heading(s1.psi);
        const Vec2 w = c_goal - s1.p;
        return (e.x() * w.y() - e.y() * w.x()) - sc * radius;
      };
    } else {
      condition = [&](double t) {
        const BruteState s1 = advance(start, sa, t, radius);
        const Vec2 cm = s1.p + sb * radius * leftNormal(s1.psi);
        return (cm - c_goal).norm() - 2.0 * radius;
      };
    }
    for (double t : roots(condition, span, samples)) {
      double second = 0.0, third = 0.0;
      if (!complete(t, second, third)) continue;
      BruteState s = advance(start, sa, t, radius);
      s = advance(s, sb, second, radius);
      s = advance(s, sc, third, radius);
      const double pos_err = (s.p - to.position()).norm();
      const double head_err = std::abs(std::remainder(s.psi - to.psi, kTwoPi));
      if (pos_err > 1e-9 || head_err > 1e-9) continue;
      best = std::min(best, t + second + third);
    }
  }
  return best;
}

}  // namespace

// ---- (1) a million pairs -----------------------------------------------------------------

TEST(Dubins, MillionPairsReachGoalAndAreShortestOverWords) {
  PairGenerator gen(20240611u);
  const int kPairs = ezlift::test::caseCount(1000000);
  long failures = 0;
  std::array<long, kCategories> per_category{};
  double max_pos_err = 0.0;
  double max_head_err = 0.0;
  for (int i = 0; i < kPairs; ++i) {
    LiftedState from, to;
    double radius = 1.0;
    const int category = i % kCategories;
    const char* name = gen.make(category, from, to, radius);
    ++per_category[category];
    std::string why;
    const DubinsPath best = shortestDubinsPath(from, to, radius);
    const std::vector<DubinsPath> all = allDubinsPaths(from, to, radius);
    checkPathShape(best, why);
    const LiftedState end = best.end();
    const double pos_err = positionError(end, to);
    const double head_err = headingError(end, to);
    max_pos_err = std::max(max_pos_err, pos_err);
    max_head_err = std::max(max_head_err, head_err);
    if (!(pos_err <= kEndTolerance) || !(head_err <= kEndTolerance)) why += " end state misses goal;";
    double min_all = std::numeric_limits<double>::infinity();
    for (const DubinsPath& p : all) {
      checkPathShape(p, why);
      const LiftedState e = p.end();
      if (!(positionError(e, to) <= kEndTolerance) || !(headingError(e, to) <= kEndTolerance)) {
        why += " " + toString(p.word) + " misses goal;";
      }
      min_all = std::min(min_all, p.length());
    }
    if (all.size() < 2) why += " fewer than two words;";
    if (!(std::abs(best.length() - min_all) <= 1e-12 * std::max(1.0, min_all))) {
      why += " not the minimum over allDubinsPaths;";
    }
    if (!why.empty()) {
      if (++failures <= 10) {
        ADD_FAILURE() << name << ": " << describe(from, to, radius) << ":" << why
                      << " word " << toString(best.word) << " length " << best.length();
      }
    }
  }
  EXPECT_EQ(failures, 0);
  std::printf("[ info ] max end error: position %.3g LU, heading %.3g rad\n", max_pos_err,
              max_head_err);
}

// ---- (2) independent brute force ---------------------------------------------------------

TEST(Dubins, NeverLongerThanIndependentBruteForce) {
  PairGenerator gen(77u);
  const int kPairs = ezlift::test::caseCount(12000);
  int worse = 0;
  int brute_missed = 0;  // brute force found nothing as short (tangential roots): only counted
  int checked = 0;
  for (int i = 0; i < kPairs; ++i) {
    LiftedState from, to;
    double radius = 1.0;
    // Two thirds uniform random pairs, the rest adversarial categories.
    const int category = (i % 3 == 0) ? 1 + (i / 3) % (kCategories - 1) : 0;
    const char* name = gen.make(category, from, to, radius);
    const double brute = bruteForceLength(from, to, radius);
    if (!std::isfinite(brute)) continue;
    ++checked;
    const double solver = shortestDubinsPath(from, to, radius).length();
    const double tol = 1e-7 * std::max(1.0, radius);
    if (solver > brute + tol) {
      if (++worse <= 10) {
        ADD_FAILURE() << name << ": " << describe(from, to, radius) << ": solver " << solver
                      << " > brute force " << brute;
      }
    } else if (solver < brute - tol) {
      ++brute_missed;
    }
  }
  EXPECT_EQ(worse, 0);
  EXPECT_GT(checked, kPairs * 9 / 10);
  // The brute force may miss tangential (double) roots, mostly in the adversarial categories.
  EXPECT_LT(brute_missed, kPairs / 20);
  std::printf("[ info ] brute force: %d pairs checked, %d where it found no path as short\n",
              checked, brute_missed);
}

// ---- (2b) the fast paths: lazy selection and the distance function --------------------------

TEST(Dubins, ShortestIsExactlyTheBestOfAllPaths) {
  // shortestDubinsPath builds only the candidates whose lower bound could beat the best one
  // found and checks only the winner; allDubinsPaths builds and checks all. The winner must be
  // bitwise one of allDubinsPaths' paths and none of those may be shorter (beyond the rounding
  // of the world lengths: the selection compares lengths in units of R).
  PairGenerator gen(31337u);
  const int kPairs = ezlift::test::caseCount(200000);
  int failures = 0;
  for (int i = 0; i < kPairs; ++i) {
    LiftedState from, to;
    double radius = 1.0;
    const char* name = gen.make(i % kCategories, from, to, radius);
    const DubinsPath best = shortestDubinsPath(from, to, radius);
    bool found = false;
    double min_all = std::numeric_limits<double>::infinity();
    for (const DubinsPath& p : allDubinsPaths(from, to, radius)) {
      found = found || (p.word == best.word && p.lengths == best.lengths);
      min_all = std::min(min_all, p.length());
    }
    const bool shortest = best.length() <= min_all + 4e-16 * std::max(radius, min_all);
    if ((!found || !shortest) && ++failures <= 10) {
      ADD_FAILURE() << name << ": " << describe(from, to, radius) << ": "
                    << (found ? "" : "not among allDubinsPaths; ") << "length " << best.length()
                    << " vs " << min_all;
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(Dubins, DistanceEqualsPathLengthBitwise) {
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  int failures = 0;
  auto check = [&](const LiftedState& from, const LiftedState& to, double radius,
                   const char* name) {
    const double distance = shortestDubinsDistance(from, to, radius);
    const double length = shortestDubinsPath(from, to, radius).length();
    if (!same(distance, length) && ++failures <= 10) {
      ADD_FAILURE() << name << ": " << describe(from, to, radius) << ": distance "
                    << distance << " != length " << length;
    }
  };
  // 10^5 uniform random pairs at the planner's scale and 10^5 over every adversarial category.
  PairGenerator gen(4242u);
  for (int i = 0; i < 100000; ++i) {
    const LiftedState from = gen.randomState();
    const LiftedState to = gen.randomState();
    check(from, to, 0.1, "random R 0.1");
  }
  for (int i = 0; i < 100000; ++i) {
    LiftedState from, to;
    double radius = 1.0;
    const char* name = gen.make(i % kCategories, from, to, radius);
    check(from, to, radius, name);
  }
  // Hand-picked degenerate pairs.
  const double r = 0.3;
  const std::vector<std::pair<LiftedState, LiftedState>> cases{
      {{0, 0, 0}, {0, 0, 0}},                  // coincident
      {{1, 2, 3}, {1, 2, 3 + kTwoPi}},         // coincident, unwrapped
      {{0, 0, 0}, {1, 0, 0}},                  // straight ahead
      {{0, 0, 0}, {-1, 0, 0}},                 // straight behind
      {{0, 0, 0}, {0, 0, kPi}},                // turn on the spot
      {{0, 0, 0}, {r, r, kPi / 2}},            // a quarter turn
      {{0, 0, 0}, {4 * r, 0, 0}},              // chord 4R
      {{0, 0, kPi / 2}, {4 * r, 0, kPi / 2}},  // line of centres, chord 4R
      {{0, 0, 0}, {0, 2 * r, kPi}},            // goal on the start's left circle
      {{0, 0, 0}, {1e-13, 0, 1e-13}},          // distance 1e-13
      {{0, 0, 1e5}, {0.5, 0.5, -1e5}},         // huge unwrapped headings
      {{1e6, -1e6, 1.0}, {1e6 + 0.3, -1e6 - 0.2, 5.0}},
      {{0, 0, 0.3}, {1e200, -5e199, 2.0}},     // beyond kBig
  };
  for (const auto& [from, to] : cases) {
    for (double radius : {r, 1e-6, 1.0, 1e6}) check(from, to, radius, "hand-picked");
  }
  EXPECT_EQ(failures, 0);
  // Invalid input throws as shortestDubinsPath does.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(shortestDubinsDistance({0, 0, 0}, {1, 0, 0}, 0.0), std::invalid_argument);
  EXPECT_THROW(shortestDubinsDistance({nan, 0, 0}, {1, 0, 0}, 1.0), std::invalid_argument);
  EXPECT_THROW(shortestDubinsDistance({0, 0, 0}, {1, 0, nan}, 1.0), std::invalid_argument);
  EXPECT_THROW(shortestDubinsDistance({0, 0, 0}, {1, 0, 0}, 1e-310), std::invalid_argument);
}

TEST(Dubins, DistanceBelowACutoffIsTheDistanceOrInfinity) {
  // shortestDubinsDistanceBelow: bitwise the distance whenever that is at most the cutoff; above
  // it, the distance or +infinity (pruned by the word bounds). A NaN or infinite cutoff prunes
  // nothing, and pruning does happen well below the distance.
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  int failures = 0, pruned = 0, cases = 0;
  auto check = [&](const LiftedState& from, const LiftedState& to, double radius, const char* name) {
    const double d = shortestDubinsDistance(from, to, radius);
    for (const double cutoff : {inf, nan, d, std::nextafter(d, 0.0), d * (1.0 - 1e-7), 0.5 * d, 0.0, -1.0}) {
      const double got = shortestDubinsDistanceBelow(from, to, radius, cutoff);
      const bool ok = (std::isnan(cutoff) || d <= cutoff) ? same(got, d) : (same(got, d) || got == inf);
      if (!ok && ++failures <= 10) {
        ADD_FAILURE() << name << ": " << describe(from, to, radius) << ": cutoff " << cutoff << " gave " << got
                      << " for the distance " << d;
      }
      pruned += got == inf && d < inf;
      ++cases;
    }
  };
  PairGenerator gen(4243u);
  for (int i = 0; i < 50000; ++i) check(gen.randomState(), gen.randomState(), 0.1, "random R 0.1");
  for (int i = 0; i < 50000; ++i) {
    LiftedState from, to;
    double radius = 1.0;
    const char* name = gen.make(i % kCategories, from, to, radius);
    check(from, to, radius, name);
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(pruned, cases / 4);
  EXPECT_THROW(shortestDubinsDistanceBelow({nan, 0, 0}, {1, 0, 0}, 1.0, 5.0), std::invalid_argument);
  EXPECT_THROW(shortestDubinsDistanceBelow({0, 0, 0}, {1, 0, 0}, 0.0, 5.0), std::invalid_argument);
}

TEST(Dubins, HugeDistancesGiveFiniteExactPaths) {
  // Distances / R beyond 1e150 would overflow when squared; the solver switches to hypot.
  for (double d : {1e100, 1e160, 1e200, 1e300}) {
    const LiftedState from{0, 0, 0.3};
    const LiftedState to{d, -0.5 * d, 2.0};
    const DubinsPath p = shortestDubinsPath(from, to, 1.0);
    EXPECT_TRUE(std::isfinite(p.length())) << d;
    EXPECT_NEAR(p.length(), std::hypot(to.x, to.y), 1e-12 * d) << d;
    EXPECT_LE(positionError(p.end(), to), 1e-12 * d) << d;
    EXPECT_LE(headingError(p.end(), to), 1e-9) << d;
  }
}

// ---- (3) known values --------------------------------------------------------------------

TEST(Dubins, KnownValueFromDependenciesNotes) {
  const DubinsPath p = shortestDubinsPath({0, 0, 0}, {1, 1, 0}, 0.1);
  EXPECT_NEAR(p.length(), 1.4312, 1e-4);
  EXPECT_NEAR(bruteForceLength({0, 0, 0}, {1, 1, 0}, 0.1), p.length(), 1e-9);
}

TEST(Dubins, StraightAhead) {
  const DubinsPath p = shortestDubinsPath({0, 0, 0}, {1, 0, 0}, 1.0);
  EXPECT_DOUBLE_EQ(p.length(), 1.0);
  EXPECT_TRUE(p.word == DubinsWord::LSL || p.word == DubinsWord::RSR) << toString(p.word);
  EXPECT_EQ(p.lengths[0], 0.0);
  EXPECT_DOUBLE_EQ(p.lengths[1], 1.0);
  EXPECT_EQ(p.lengths[2], 0.0);
  ASSERT_EQ(p.pieces().size(), 1u);
  EXPECT_EQ(p.pieces()[0].turn, Turn::Straight);
  // Straight ahead on an arbitrary heading: the tangent heading may round 1 ulp behind ψ, which
  // must not turn into a full loop.
  for (double psi : {0.3, 1.0, 2.5, -2.0, 4.0, 100.0}) {
    const LiftedState from{0.2, -0.7, psi};
    const LiftedState to{0.2 + 1.7 * std::cos(psi), -0.7 + 1.7 * std::sin(psi), psi};
    EXPECT_NEAR(shortestDubinsPath(from, to, 0.5).length(), 1.7, 1e-9) << psi;
  }
}

TEST(Dubins, SimpleClosedForms) {
  // Coincident: zero length, no pieces.
  const DubinsPath zero = shortestDubinsPath({1, 2, 3}, {1, 2, 3 + kTwoPi}, 0.2);
  EXPECT_EQ(zero.length(), 0.0);
  EXPECT_TRUE(zero.pieces().empty());
  // A quarter left turn: (0,0,0) -> (R, R, π/2).
  const double r = 0.7;
  const DubinsPath quarter = shortestDubinsPath({0, 0, 0}, {r, r, kPi / 2}, r);
  EXPECT_NEAR(quarter.length(), kPi / 2 * r, 1e-12);
  ASSERT_EQ(quarter.pieces().size(), 1u);
  EXPECT_EQ(quarter.pieces()[0].turn, Turn::Left);
  // Turning around on the spot and a goal straight behind: checked against a denser brute force.
  for (const LiftedState& goal : {LiftedState{0, 0, kPi}, LiftedState{-1, 0, 0},
                                  LiftedState{0, 0.5, kPi}, LiftedState{4, 0, kPi}}) {
    const DubinsPath p = shortestDubinsPath({0, 0, 0}, goal, 1.0);
    EXPECT_NEAR(bruteForceLength({0, 0, 0}, goal, 1.0, 4000), p.length(), 1e-7)
        << goal.x << " " << goal.y << " " << goal.psi;
  }
}

TEST(Dubins, InvalidInputThrows) {
  const LiftedState ok{0, 0, 0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(shortestDubinsPath(ok, ok, 0.0), std::invalid_argument);
  EXPECT_THROW(shortestDubinsPath(ok, ok, -1.0), std::invalid_argument);
  EXPECT_THROW(shortestDubinsPath(ok, ok, nan), std::invalid_argument);
  EXPECT_THROW(shortestDubinsPath(ok, ok, inf), std::invalid_argument);
  EXPECT_THROW(shortestDubinsPath({nan, 0, 0}, ok, 1.0), std::invalid_argument);
  EXPECT_THROW(shortestDubinsPath(ok, {0, inf, 0}, 1.0), std::invalid_argument);
  EXPECT_THROW(shortestDubinsPath(ok, {0, 0, nan}, 1.0), std::invalid_argument);
  EXPECT_THROW(allDubinsPaths(ok, {0, 0, inf}, 1.0), std::invalid_argument);
  EXPECT_THROW(shortestDubinsPathToPoint(ok, Vec2(nan, 0), 1.0), std::invalid_argument);
  EXPECT_THROW(shortestDubinsPathToPoint({0, 0, inf}, Vec2(1, 0), 1.0), std::invalid_argument);
  EXPECT_THROW(shortestDubinsPathToPoint(ok, Vec2(1, 0), 0.0), std::invalid_argument);
}

TEST(Dubins, WordNames) {
  EXPECT_EQ(toString(DubinsWord::LSL), "LSL");
  EXPECT_EQ(toString(DubinsWord::RSR), "RSR");
  EXPECT_EQ(toString(DubinsWord::LSR), "LSR");
  EXPECT_EQ(toString(DubinsWord::RSL), "RSL");
  EXPECT_EQ(toString(DubinsWord::RLR), "RLR");
  EXPECT_EQ(toString(DubinsWord::LRL), "LRL");
  for (DubinsWord w : {DubinsWord::LSL, DubinsWord::RSR, DubinsWord::LSR, DubinsWord::RSL,
                       DubinsWord::RLR, DubinsWord::LRL}) {
    const std::string name = toString(w);
    const std::array<Turn, 3> turns = turnsOf(w);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(turnLetter(turns[i]), name[i]);
  }
}

// ---- DubinsPath accessors ----------------------------------------------------------------

TEST(Dubins, PiecesAndStateAtAreConsistent) {
  PairGenerator gen(5u);
  for (int i = 0; i < 2000; ++i) {
    LiftedState from, to;
    double radius = 1.0;
    gen.make(i % kCategories, from, to, radius);
    const DubinsPath path = shortestDubinsPath(from, to, radius);
    const std::vector<MotionPiece> pieces = path.pieces();
    EXPECT_EQ(path.start.x, from.x);
    EXPECT_EQ(path.start.y, from.y);
    EXPECT_EQ(path.start.psi, wrapToTwoPi(from.psi));
    double sum = 0.0;
    LiftedState cursor = path.start;
    for (const MotionPiece& piece : pieces) {
      EXPECT_GT(piece.length, 0.0);
      EXPECT_EQ(piece.turn_radius, radius);
      EXPECT_NEAR(piece.start.x, cursor.x, 1e-12);
      EXPECT_NEAR(piece.start.y, cursor.y, 1e-12);
      EXPECT_NEAR(piece.start.psi, cursor.psi, 1e-12);  // continuous, unwrapped
      // stateAt at the piece boundaries and in the middle agrees with the piece.
      const LiftedState mid_piece = piece.stateAt(0.5 * piece.length);
      const LiftedState mid_path = path.stateAt(sum + 0.5 * piece.length);
      EXPECT_NEAR(mid_path.x, mid_piece.x, 1e-9);
      EXPECT_NEAR(mid_path.y, mid_piece.y, 1e-9);
      EXPECT_NEAR(headingError(mid_path, mid_piece), 0.0, 1e-9);
      EXPECT_GE(mid_path.psi, 0.0);
      EXPECT_LT(mid_path.psi, kTwoPi);
      sum += piece.length;
      cursor = piece.end();
    }
    EXPECT_NEAR(sum, path.length(), 1e-12 * std::max(1.0, sum));
    // Clamping.
    const LiftedState before = path.stateAt(-1.0);
    EXPECT_EQ(before.x, from.x);
    EXPECT_EQ(before.y, from.y);
    EXPECT_DOUBLE_EQ(before.psi, wrapToTwoPi(from.psi));
    const LiftedState after = path.stateAt(path.length() + 5.0);
    const LiftedState end = path.end();
    EXPECT_EQ(after.x, end.x);
    EXPECT_EQ(after.y, end.y);
    EXPECT_EQ(after.psi, end.psi);
    EXPECT_GE(end.psi, 0.0);
    EXPECT_LT(end.psi, kTwoPi);
    // The path is continuous and flown at unit speed: samples 1e-3·L apart are at most that far.
    const int n = 50;
    LiftedState prev = path.stateAt(0.0);
    for (int k = 1; k <= n; ++k) {
      const double s = path.length() * k / n;
      const LiftedState cur = path.stateAt(s);
      EXPECT_LE(positionError(cur, prev), path.length() / n + 1e-9);
      prev = cur;
    }
  }
}

TEST(Dubins, ExtremeScales) {
  // Far goals relative to R, huge R, far-away coordinates and huge unwrapped headings: a path is
  // returned and reaches the goal to rounding relative to the coordinates' size.
  struct Case {
    LiftedState from, to;
    double radius;
    double tolerance = 1e-12;  // relative to the coordinates' size
  };
  const std::vector<Case> cases{
      {{0, 0, 0.3}, {1e3, -2e3, 2.0}, 1e-6},
      {{0, 0, 0.3}, {1.0, 0.5, 2.0}, 1e6},
      {{1e6, -1e6, 1.0}, {1e6 + 0.3, -1e6 - 0.2, 5.0}, 0.1},
      // ψ = ±1e5 is known to ~1e-11 rad only (and its wrap differs from libm's by as much).
      {{0, 0, 1e5}, {0.5, 0.5, -1e5}, 0.2, 1e-9},
      {{0, 0, 0}, {1e-300, 0, 0}, 1e-300},
      {{0, 0, 0}, {0, 0, 1e-300}, 1.0},
  };
  for (const Case& c : cases) {
    const DubinsPath p = shortestDubinsPath(c.from, c.to, c.radius);
    const LiftedState end = p.end();
    const double scale = std::max({1.0, std::abs(c.to.x), std::abs(c.to.y), c.radius});
    EXPECT_LE(positionError(end, c.to), c.tolerance * scale) << describe(c.from, c.to, c.radius);
    EXPECT_LE(headingError(end, c.to), 1e-9) << describe(c.from, c.to, c.radius);
    const DubinsPath f = shortestDubinsPathToPoint(c.from, c.to.position(), c.radius);
    EXPECT_LE(positionError(f.end(), c.to), c.tolerance * scale)
        << describe(c.from, c.to, c.radius);
    EXPECT_LE(f.length(), p.length() + 1e-12 * scale);
  }
  // A distance / R that overflows is rejected rather than answered with NaN.
  EXPECT_THROW(shortestDubinsPath({0, 0, 0}, {1, 0, 0}, 1e-310), std::invalid_argument);
  EXPECT_THROW(shortestDubinsPath({-1e308, 0, 0}, {1e308, 0, 0}, 1.0), std::invalid_argument);
}

// ---- (4) free terminal heading -----------------------------------------------------------

TEST(Dubins, FreeHeadingIsShortestToPoint) {
  PairGenerator gen(99u);
  const int kPairs = ezlift::test::caseCount(1500);  // 150 under the sanitizers: all 12 categories
  constexpr int kHeadings = 720;
  int failures = 0;
  for (int i = 0; i < kPairs; ++i) {
    LiftedState from, to;
    double radius = 1.0;
    gen.make(i % kCategories, from, to, radius);
    // Some goals inside or on a start turning circle (where CC paths are needed).
    if (i % 4 == 1) {
      const double side = gen.pick(2) ? 1.0 : -1.0;
      const Vec2 c = PairGenerator::centre(from, side, radius);
      const double a = gen.heading();
      const double rho = radius * std::array<double, 4>{{gen.uniform(0.0, 1.0), 1.0, 1e-13, 2.0}}[gen.pick(4)];
      to.x = c.x() + rho * std::cos(a);
      to.y = c.y() + rho * std::sin(a);
    }
    const Vec2 goal = to.position();
    const DubinsPath free = shortestDubinsPathToPoint(from, goal, radius);
    std::string why;
    checkPathShape(free, why);
    const LiftedState end = free.end();
    if (!(std::hypot(end.x - goal.x(), end.y - goal.y()) <= kEndTolerance)) why += " misses point;";
    if (free.lengths[2] != 0.0) why += " third length not zero;";
    // Its own end heading: the fixed-heading solver must agree (free is a path to that state).
    const double fixed_same = shortestDubinsPath(from, {goal.x(), goal.y(), end.psi}, radius).length();
    if (std::abs(fixed_same - free.length()) > 1e-8 * std::max(1.0, radius)) {
      why += " differs from fixed solve at its end heading (" + std::to_string(fixed_same) + ");";
    }
    // No fixed terminal heading gives a shorter path.
    for (int k = 0; k < kHeadings; ++k) {
      const double psi = kTwoPi * k / kHeadings;
      const double fixed = shortestDubinsPath(from, {goal.x(), goal.y(), psi}, radius).length();
      if (fixed < free.length() - 1e-9 * std::max(1.0, radius)) {
        why += " fixed heading " + std::to_string(psi) + " shorter (" + std::to_string(fixed) + ");";
        break;
      }
    }
    if (!why.empty() && ++failures <= 10) {
      ADD_FAILURE() << describe(from, to, radius) << ":" << why << " free " << toString(free.word)
                    << " length " << free.length();
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(Dubins, FreeHeadingSimpleCases) {
  // Point straight ahead: a straight line.
  const DubinsPath ahead = shortestDubinsPathToPoint({0, 0, 0}, Vec2(2, 0), 0.5);
  EXPECT_NEAR(ahead.length(), 2.0, 1e-12);
  // The start position itself: zero length.
  EXPECT_EQ(shortestDubinsPathToPoint({0.3, 0.4, 1.0}, Vec2(0.3, 0.4), 0.5).length(), 0.0);
  // The centre of the left circle: inside both... needs a CC path (RL or LR).
  const DubinsPath centre = shortestDubinsPathToPoint({0, 0, 0}, Vec2(0, 1), 1.0);
  EXPECT_TRUE(centre.word == DubinsWord::LRL || centre.word == DubinsWord::RLR)
      << toString(centre.word);
  EXPECT_NEAR(centre.end().x, 0.0, 1e-12);
  EXPECT_NEAR(centre.end().y, 1.0, 1e-12);
}
