// The path verifier (geometry/path_verifier.h): hand-made bad paths, its broadphase against
// every zone, the capped problem list. Part of the test_plan program (tests/CMakeLists.txt).
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_piece_check.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario_generator.h"
#include "planner/plan_test_support.h"

using namespace ezlift;
using namespace ezlift::geometry;
using namespace ezlift::planner;
using namespace ezlift::plan_test;

TEST(Verifier, RejectsHandMadeBadPaths) {
  const Scenario s = smallScenario();
  ControlPath straight;  // (0,0,0) straight: along the bottom edge, misses the goal
  straight.turn_radius = 0.1;
  straight.append(Turn::Straight, 1.0);
  auto r = verifyPath(straight, s);
  EXPECT_FALSE(r.valid);
  ASSERT_FALSE(r.problems.empty());
  EXPECT_NE(r.problems.front().find("goal"), std::string::npos);

  ControlPath out = straight;  // a right turn leaves the domain at once
  out.segments = {{Turn::Right, 0.1}};
  r = verifyPath(out, s);
  EXPECT_FALSE(r.valid);
  bool domain = false;
  for (const auto& p : r.problems) domain |= p.find("leaves the domain") != std::string::npos;
  EXPECT_TRUE(domain);

  // Through the middle zone: the diagonal from a state in the middle.
  Scenario through = s;
  through.start = {0.2, 0.2, kPi / 4};
  ControlPath diag;
  diag.start = through.start;
  diag.turn_radius = 0.1;
  diag.append(Turn::Straight, std::sqrt(2.0) * 0.8);
  through.goal.position = {1.0, 1.0};
  through.goal.heading = kPi / 4;
  r = verifyPath(diag, through);
  EXPECT_FALSE(r.valid);
  bool zone = false;
  for (const auto& p : r.problems) zone |= p.find("enters zone 0") != std::string::npos;
  EXPECT_TRUE(zone);
  // Turning tighter than the vehicle can.
  ControlPath tight = diag;
  tight.turn_radius = 0.05;
  EXPECT_FALSE(verifyPath(tight, through).valid);
}

// The verifier checks each piece against the zones of the analytic checker's grid near it: the
// same verdict and the same problems as checking every zone (brute force, below) on random paths
// through a dense field, including pieces that leave the domain.
TEST(Verifier, BroadphaseAgreesWithEveryZone) {
  GeneratorOptions g;
  g.zones = 300;
  g.seed = 7;
  g.r_max = 0.05;
  const Scenario s = generateScenario(g);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  VerificationOptions opt;
  opt.max_problems = 100000;
  int with_hits = 0;
  for (int trial = 0; trial < 40; ++trial) {
    ControlPath path;
    path.start = s.start;
    path.turn_radius = s.vehicle.turn_radius;
    for (int k = 0; k < 12; ++k) path.segments.push_back({static_cast<Turn>(std::min(2, static_cast<int>(u(rng) * 3))), 0.3 * u(rng)});
    const VerificationReport fast = verifyPath(path, s, opt);
    // Brute force: every zone against every piece, up to where the piece leaves the domain.
    Domain domain = s.domain;
    domain.x_min -= opt.domain_tolerance;
    domain.x_max += opt.domain_tolerance;
    domain.y_min -= opt.domain_tolerance;
    domain.y_max += opt.domain_tolerance;
    std::size_t zone_hits = 0;
    for (const MotionPiece& p : path.pieces()) {
      MotionPiece inside = p;
      const double exit = firstDomainExitArcLength(p, domain, 0.0);
      if (exit >= 0.0) inside.length = exit;
      for (const auto& z : s.zones) zone_hits += firstThreatArcLength(inside, z, opt.check) >= 0.0 ? 1 : 0;
    }
    std::size_t fast_zone_hits = 0;
    for (const auto& p : fast.problems) fast_zone_hits += p.find("enters zone") != std::string::npos ? 1 : 0;
    EXPECT_EQ(fast_zone_hits, zone_hits) << "trial " << trial;
    with_hits += zone_hits > 0 ? 1 : 0;
  }
  EXPECT_GT(with_hits, 10);  // the comparison saw hits
}

TEST(Verifier, CapsTheProblemListAndCountsEveryProblem) {
  Scenario s;
  s.domain = {0.0, 1.0, -0.5, 0.5};
  s.start = {0.0, 0.0, 0.0};
  s.goal.position = {1.0, 0.0};
  s.goal.heading = 0.0;
  s.zones = {EngagementZone::cardioid({0.5, 0.0}, 0.3)};
  ControlPath path;
  path.turn_radius = 0.1;
  for (int k = 0; k < 1000; ++k) path.segments.push_back({Turn::Straight, 1e-3});
  const VerificationReport r = verifyPath(path, s);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.problems.size(), VerificationOptions{}.max_problems);
  EXPECT_GT(r.problem_count, 300u);
}
