#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
#include "test_case_count.h"

using namespace ezlift::geometry;

namespace {

MotionPiece randomPiece(std::mt19937_64& rng, const Eigen::Vector2d& around, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread), h(-kTwoPi, 2 * kTwoPi), len(0.0, 0.5);
  std::uniform_int_distribution<int> t(0, 2);
  MotionPiece p;
  p.start = {around.x() + u(rng), around.y() + u(rng), h(rng)};
  p.turn = static_cast<Turn>(t(rng));
  p.length = len(rng);
  p.turn_radius = 0.1;
  return p;
}

// Dense-sampling oracle: smallest sampled s at which the piece is threatened, or −1.
double sampledThreat(const MotionPiece& p, const EngagementZone& z, int samples) {
  for (int i = 0; i <= samples; ++i) {
    const double s = p.length * i / samples;
    if (z.contains(p.stateAt(s))) return s;
  }
  return -1.0;
}

}  // namespace

TEST(AnalyticPieceCheck, NeverMissesWhatDenseSamplingFinds) {
  std::mt19937_64 rng(11);
  const std::vector<EngagementZone> zones = {EngagementZone::cardioid({0, 0}, 0.15),
                                             EngagementZone::cardioid({0, 0}, 0.15, 0.05),
                                             EngagementZone::cardioid({0, 0}, 0.3, 0.0)};
  int hits = 0, frees = 0;
  for (int i = 0; i < ezlift::test::caseCount(30000); ++i) {
    const auto& z = zones[i % zones.size()];
    const MotionPiece p = randomPiece(rng, z.center(), 0.35);
    const double certified = firstThreatArcLength(p, z);
    const double sampled = sampledThreat(p, z, 1500);
    if (sampled >= 0.0) {
      ASSERT_GE(certified, 0.0) << "missed a collision at s=" << sampled;
      ASSERT_LE(certified, sampled + 1e-12);
      ++hits;
    } else {
      ++frees;
    }
    if (certified >= 0.0) {
      // A reported hit is at a point where G = d(d − ρ) is at most tolerance·r_max.
      const LiftedState st = p.stateAt(certified);
      EXPECT_LE(z.scaledClearance(st), AnalyticCheckOptions{}.tolerance * z.maxRange() + 1e-15);
    }
  }
  EXPECT_GT(hits, ezlift::test::caseCount(3000));
  EXPECT_GT(frees, ezlift::test::caseCount(3000));
}

TEST(AnalyticPieceCheck, YesNoAnswerAgreesWithTheFirstThreat) {
  // pieceAvoidsZone reports a hit from a probe past the certified steps; its verdict must be
  // firstThreatArcLength's on every piece: random ones, the short primitives of a hybrid A*
  // search, and pieces that enter a zone at a shallow angle or graze it (where the certified
  // steps shrink and the probes act).
  std::mt19937_64 rng(12);
  const std::vector<EngagementZone> zones = {EngagementZone::cardioid({0, 0}, 0.15),
                                             EngagementZone::cardioid({0, 0}, 0.15, 0.05),
                                             EngagementZone::cardioid({0, 0}, 0.3, 0.0)};
  std::uniform_real_distribution<double> unit(0.0, 1.0), angle(-kPi, kPi);
  int hits = 0, frees = 0;
  for (int i = 0; i < ezlift::test::caseCount(60000); ++i) {
    const EngagementZone& z = zones[static_cast<std::size_t>(i) % zones.size()];
    MotionPiece p = randomPiece(rng, z.center(), 0.35);
    if (i % 3 == 1) p.length = 0.005 + 0.025 * unit(rng);  // a primitive
    if (i % 3 == 2) {
      // Aimed past the zone at a distance near its range there: shallow entries and grazes.
      const double lambda = angle(rng), d = z.maxRange() * (0.3 + 0.8 * unit(rng));
      p.start = {d * std::cos(lambda), d * std::sin(lambda), lambda + 0.5 * kPi + 0.3 * angle(rng)};
      p.start.x -= 0.2 * std::cos(p.start.psi);
      p.start.y -= 0.2 * std::sin(p.start.psi);
      p.length = 0.4 * unit(rng);
    }
    const bool threatened = firstThreatArcLength(p, z) >= 0.0;
    ASSERT_EQ(pieceAvoidsZone(p, z), !threatened) << "case " << i;
    (threatened ? hits : frees) += 1;
  }
  EXPECT_GT(hits, ezlift::test::caseCount(10000));
  EXPECT_GT(frees, ezlift::test::caseCount(10000));
}

TEST(AnalyticPieceCheck, StraightTangentToCardioid) {
  // In the body frame the cardioid r = k(1 − cos u) reaches its largest lateral offset
  // r·sin u = (3√3/4)k at u = 2π/3. A straight line along the heading at that offset is tangent.
  const double r_max = 0.15, k = r_max / 2;
  const double b = 3.0 * std::sqrt(3.0) / 4.0 * k;
  const auto z = EngagementZone::cardioid({0.5, 0.5}, r_max);
  for (double psi : {0.0, 1.0, kPi, 4.0, kTwoPi - 1e-12}) {
    const Eigen::Vector2d h(std::cos(psi), std::sin(psi)), n(-std::sin(psi), std::cos(psi));
    const auto line = [&](double offset) {
      const Eigen::Vector2d p0 = z.center() - 0.4 * h + offset * n;
      return MotionPiece{{p0.x(), p0.y(), psi}, Turn::Straight, 0.8, 0.1};
    };
    EXPECT_LT(firstThreatArcLength(line(b + 1e-6), z), 0.0) << psi;
    EXPECT_GE(firstThreatArcLength(line(b - 1e-6), z), 0.0) << psi;
    EXPECT_LT(firstThreatArcLength(line(-b - 1e-6), z), 0.0) << psi;
    EXPECT_GE(firstThreatArcLength(line(-b + 1e-6), z), 0.0) << psi;
    // Exactly tangent terminates (either answer is sound within tolerance).
    (void)firstThreatArcLength(line(b), z);
  }
}

TEST(AnalyticPieceCheck, CuspLines) {
  const auto z = EngagementZone::cardioid({0.0, 0.0}, 0.15);
  // Through the centre along the heading: passes the centre, which is inside.
  EXPECT_GE(firstThreatArcLength({{-0.3, 0.0, 0.0}, Turn::Straight, 0.6, 0.1}, z), 0.0);
  // Starting exactly at the centre flying away: the start is inside.
  EXPECT_EQ(firstThreatArcLength({{0.0, 0.0, 0.0}, Turn::Straight, 0.3, 0.1}, z), 0.0);
  // Starting just ahead of the centre flying away: free (ρ ≈ 0 on the cusp line).
  EXPECT_LT(firstThreatArcLength({{1e-3, 0.0, 0.0}, Turn::Straight, 0.3, 0.1}, z), 0.0);
  // A hair off the cusp line, approaching from behind: the rear lobe is reached.
  EXPECT_GE(firstThreatArcLength({{-0.3, 1e-9, 0.0}, Turn::Straight, 0.6, 0.1}, z), 0.0);
}

TEST(AnalyticPieceCheck, HelixAcrossTheSeamIsPeriodic) {
  const auto z = EngagementZone::cardioid({0.5, 0.5}, 0.15);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 2000; ++i) {
    MotionPiece p = randomPiece(rng, z.center(), 0.3);
    p.turn = (i % 2) ? Turn::Left : Turn::Right;
    p.start.psi = (i % 2) ? kTwoPi - 0.05 : 0.05;  // the helix crosses ψ = 0 ≡ 2π
    MotionPiece shifted = p;
    shifted.start.psi += (i % 3 - 1) * kTwoPi;
    const double a = firstThreatArcLength(p, z), b = firstThreatArcLength(shifted, z);
    EXPECT_EQ(a < 0.0, b < 0.0);
    if (a >= 0.0) {
      EXPECT_NEAR(a, b, 1e-9);
    }
  }
}

TEST(AnalyticPieceCheck, DomainExits) {
  const Domain d;  // [0,1]²
  // From the corner (0,0,0): straight along the bottom edge stays in (closed domain).
  EXPECT_LT(firstDomainExitArcLength({{0, 0, 0}, Turn::Straight, 1.0, 0.1}, d), 0.0);
  EXPECT_NEAR(firstDomainExitArcLength({{0, 0, 0}, Turn::Straight, 1.5, 0.1}, d), 1.0, 1e-11);
  EXPECT_NEAR(firstDomainExitArcLength({{0, 0, 0}, Turn::Straight, 1.5, 0.1}, d, 0.0), 1.0, 1e-15);
  // Left turn from the corner goes up, inside; right turn goes out at once.
  EXPECT_LT(firstDomainExitArcLength({{0, 0, 0}, Turn::Left, 0.3, 0.1}, d), 0.0);
  EXPECT_EQ(firstDomainExitArcLength({{0, 0, 0}, Turn::Right, 0.3, 0.1}, d, 0.0), 0.0);
  EXPECT_LT(firstDomainExitArcLength({{0, 0, 0}, Turn::Right, 0.3, 0.1}, d), 1e-6);  // overshoot 1e-12 LU
  EXPECT_GE(firstDomainExitArcLength({{0, 0, 0}, Turn::Right, 0.3, 0.1}, d), 0.0);
  // Every path into the paper's corner goal (1, 1, 0) ends with a right turn tangent to both
  // edges; rounding of its centre must not turn that into an exit.
  for (int k = 1; k <= 200; ++k) {
    const double a = k * kPi / 400;  // arc angle before the corner
    const double r = 0.1;
    const LiftedState st{1.0 - r * std::sin(a), 0.9 + r * std::cos(a), a};
    EXPECT_LT(firstDomainExitArcLength({st, Turn::Right, r * a, r}, d), 0.0) << a;
  }
  // An arc that bulges over the top edge between inside end points.
  const MotionPiece bulge{{0.4, 0.95, 0.0}, Turn::Left, kPi * 0.1, 0.1};
  EXPECT_GE(firstDomainExitArcLength(bulge, d), 0.0);
  // Oracle against sampling.
  std::mt19937_64 rng(2);
  for (int i = 0; i < 20000; ++i) {
    MotionPiece p = randomPiece(rng, {0.5, 0.5}, 0.5);
    p.start.x = std::clamp(p.start.x, 0.0, 1.0);
    p.start.y = std::clamp(p.start.y, 0.0, 1.0);
    double sampled = -1.0;
    for (int k = 0; k <= 2000; ++k) {
      const LiftedState st = p.stateAt(p.length * k / 2000);
      if (!d.contains(st.x, st.y)) { sampled = p.length * k / 2000; break; }
    }
    const double exact = firstDomainExitArcLength(p, d);
    if (sampled >= 0.0) {
      ASSERT_GE(exact, 0.0);
      ASSERT_LE(exact, sampled + 1e-12);
    }
  }
}

TEST(AnalyticChecker, GridMatchesBruteForce) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 4.0), hdg(0, kTwoPi);
  std::vector<EngagementZone> zones;
  for (int i = 0; i < 300; ++i) zones.push_back(EngagementZone::cardioid({u(rng), u(rng)}, 0.15));
  const Domain domain{0, 4, 0, 4};
  const AnalyticChecker checker(zones, domain);
  for (int i = 0; i < 20000; ++i) {
    const LiftedState s{u(rng), u(rng), hdg(rng)};
    int brute = -1;
    for (int z = 0; z < static_cast<int>(zones.size()) && brute < 0; ++z) {
      if (zones[z].contains(s)) brute = z;
    }
    ASSERT_EQ(checker.zoneContaining(s), brute);
  }
  for (int i = 0; i < 5000; ++i) {
    const MotionPiece p = randomPiece(rng, {2, 2}, 2.0);
    const CollisionResult r = checker.checkPiece(p);
    double best = -1;
    const double exit = firstDomainExitArcLength(p, domain);
    MotionPiece t = p;
    if (exit >= 0) t.length = exit;
    for (const auto& z : zones) {
      const double s = firstThreatArcLength(t, z);
      if (s >= 0 && (best < 0 || s < best)) best = s;
    }
    ASSERT_EQ(r.free, best < 0 && exit < 0);
  }
}

TEST(AnalyticChecker, YesNoAnswerMatchesCheckPiece) {
  // isPieceFree (each zone asked with pieceAvoidsZone, a turn's candidates from its arc's box,
  // the first hit ends it) against checkPiece(...).free: random pieces over a field of zones
  // and beyond the domain, full circles, zero lengths and invalid pieces.
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(0.0, 2.0), unit(0.0, 1.0);
  std::vector<EngagementZone> zones;
  for (int i = 0; i < 60; ++i) zones.push_back(EngagementZone::cardioid({u(rng), u(rng)}, 0.15, i % 4 == 0 ? 0.03 : 0.0));
  const AnalyticChecker checker(zones, Domain{0, 2, 0, 2});
  int free = 0, blocked = 0;
  for (int i = 0; i < ezlift::test::caseCount(40000); ++i) {
    MotionPiece p = randomPiece(rng, {1, 1}, 1.1);
    if (i % 4 == 1) p.length = 0.005 + 0.025 * unit(rng);
    if (i % 50 == 2) p.length = (p.turn == Turn::Straight ? 1.0 : 2.0 * kPi * p.turn_radius) * (1.0 + unit(rng));
    if (i % 97 == 3) p.length = 0.0;
    const bool expected = checker.checkPiece(p).free;
    ASSERT_EQ(checker.isPieceFree(p), expected) << "case " << i;
    (expected ? free : blocked) += 1;
  }
  EXPECT_GT(free, ezlift::test::caseCount(4000));
  EXPECT_GT(blocked, ezlift::test::caseCount(4000));
  MotionPiece bad{{0.5, 0.5, 0.0}, Turn::Left, 0.1, -1.0};
  EXPECT_FALSE(checker.isPieceFree(bad));
  bad = {{std::nan(""), 0.5, 0.0}, Turn::Straight, 0.1, 0.1};
  EXPECT_FALSE(checker.isPieceFree(bad));
  bad = {{0.5, 0.5, 0.0}, Turn::Straight, -0.1, 0.1};
  EXPECT_FALSE(checker.isPieceFree(bad));
}

TEST(AnalyticChecker, StateQueries) {
  const AnalyticChecker checker({EngagementZone::cardioid({0.5, 0.5}, 0.15)}, Domain{});
  EXPECT_TRUE(checker.checkState({0, 0, 0}).free);   // the closed domain's corner
  EXPECT_FALSE(checker.checkState({-1e-12, 0, 0}).free);
  EXPECT_EQ(checker.checkState({0.6, 0.5, kPi}).zone, 0);
  EXPECT_EQ(checker.checkState({NAN, 0.5, 0}).reason, CollisionResult::Reason::kInvalidInput);
  const MotionPiece bad{{0.1, 0.1, 0}, Turn::Left, -1.0, 0.1};
  EXPECT_FALSE(checker.checkPiece(bad).free);
}
