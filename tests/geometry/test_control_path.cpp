// Sampling a control path (geometry/control_path.h): statesAt against stateAt, sample counts.
// Part of the test_plan program (tests/CMakeLists.txt).
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/geometry/control_path.h"

using namespace ezlift::geometry;

TEST(ControlPathSampling, StatesAtWalksTheSegmentsLikeStateAt) {
  ControlPath path;
  path.start = {0.1, 0.2, 0.3};
  path.turn_radius = 0.1;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 500; ++k) path.segments.push_back({static_cast<Turn>(k % 3), 0.01 * u(rng)});
  std::vector<double> s;
  for (int k = 0; k <= 2000; ++k) s.push_back(path.length() * k / 2000.0);
  s.push_back(path.length() * 2.0);  // clamped to the end
  for (int k = 0; k < 200; ++k) s.push_back(path.length() * u(rng));  // out of order
  s.push_back(-1.0);                                                   // clamped to the start
  const std::vector<LiftedState> states = path.statesAt(s);
  ASSERT_EQ(states.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const LiftedState e = path.stateAt(s[i]);
    EXPECT_NEAR(states[i].x, e.x, 1e-12) << i;
    EXPECT_NEAR(states[i].y, e.y, 1e-12) << i;
    EXPECT_NEAR(states[i].psi, e.psi, 1e-10) << i;
  }
  EXPECT_EQ(path.sampleCount(0.004), path.sample(0.004).size());
  ControlPath huge;
  huge.segments = {{Turn::Left, 1e15}};
  EXPECT_GT(huge.sampleCount(0.004), kMaxPathSamples);
  huge.segments = {{Turn::Left, 1e308}, {Turn::Left, 1e308}};
  EXPECT_EQ(huge.sampleCount(1e-300), std::numeric_limits<std::size_t>::max());
}
