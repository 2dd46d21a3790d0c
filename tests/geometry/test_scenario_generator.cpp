#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "ezlift/geometry/bez_range.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/geometry/scenario_io.h"

using namespace ezlift::geometry;
using ezlift::InputError;

namespace {

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void expectOptionError(const GeneratorOptions& o, const std::string& field,
                       const std::string& reason_part) {
  try {
    generateScenario(o);
    ADD_FAILURE() << "no InputError; expected field " << field;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "<argument>") << what;
    EXPECT_EQ(e.field(), field) << what;
    EXPECT_NE(e.reason().find(reason_part), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_EQ(what, e.file() + ": " + e.field() + ": " + e.reason());
  }
}

struct Stats {
  double mean_x = 0, mean_y = 0, sd_x = 0, sd_y = 0;
  double central = 0;  ///< fraction with |x − cx| < 0.1 w and |y − cy| < 0.1 h
};

Stats stats(const Scenario& s, std::size_t begin, std::size_t end) {
  Stats st;
  const double n = static_cast<double>(end - begin);
  const Eigen::Vector2d c = s.domain.center();
  for (std::size_t i = begin; i < end; ++i) {
    const Eigen::Vector2d p = s.zones[i].center();
    st.mean_x += p.x() / n;
    st.mean_y += p.y() / n;
    if (std::abs(p.x() - c.x()) < 0.1 * s.domain.width() &&
        std::abs(p.y() - c.y()) < 0.1 * s.domain.height()) {
      st.central += 1.0 / n;
    }
  }
  for (std::size_t i = begin; i < end; ++i) {
    const Eigen::Vector2d p = s.zones[i].center();
    st.sd_x += (p.x() - st.mean_x) * (p.x() - st.mean_x) / n;
    st.sd_y += (p.y() - st.mean_y) * (p.y() - st.mean_y) / n;
  }
  st.sd_x = std::sqrt(st.sd_x);
  st.sd_y = std::sqrt(st.sd_y);
  return st;
}

}  // namespace

TEST(ScenarioGenerator, PaperDefaults) {
  const GeneratorOptions o;
  EXPECT_EQ(o.zones, 16);
  EXPECT_EQ(o.r_max, 0.15);
  EXPECT_EQ(o.gaussian_sigma, 0.2);
  const Scenario s = generateScenario(o);
  ASSERT_EQ(s.zones.size(), 16u);
  EXPECT_EQ(s.vehicle.speed, 1.0);
  EXPECT_EQ(s.vehicle.turn_radius, 0.1);
  EXPECT_EQ(s.start.x, 0.0);
  EXPECT_EQ(s.start.psi, 0.0);
  EXPECT_EQ(s.goal.position, Eigen::Vector2d(1.0, 1.0));
  EXPECT_EQ(s.goal.heading, std::optional<double>(0.0));
  for (const auto& z : s.zones) {
    EXPECT_TRUE(s.domain.contains(z.center()));
    EXPECT_EQ(z.maxRange(), 0.15);
    EXPECT_EQ(z.range().minRange(), 0.0);
    EXPECT_EQ(z.range().name(), "cardioid");
  }
  EXPECT_NO_THROW(validateScenario(s, "t"));
}

// A change of algorithm (generator, bit extraction, Gaussian transform, draw order) must be a
// deliberate decision: these are the exact numbers for seed 1.
TEST(ScenarioGenerator, GoldenNumbersForSeed1) {
  const Scenario s = generateScenario(GeneratorOptions{});
  ASSERT_EQ(s.zones.size(), 16u);
  // Zone 0, the first uniform zone: the first two SplitMix64(1) outputs' top 53 bits · 2^-53.
  EXPECT_EQ(bits(s.zones[0].center().x()), bits(0x1.22145bd91204bp-1));  // 0.5665615751722809
  EXPECT_EQ(bits(s.zones[0].center().y()), bits(0x1.7dd71b42cb1ddp-1));  // 0.74578175726270113
  EXPECT_EQ(bits(s.zones[1].center().x()), bits(0x1.f12745ddf664ap-1));  // 0.97100275358679622
  EXPECT_EQ(bits(s.zones[1].center().y()), bits(0x1.c7061a43b90b2p-2));  // 0.44435921705577208
  // Zone 8, the first Gaussian zone (polar Box–Muller, reproducible log).
  EXPECT_EQ(bits(s.zones[8].center().x()), bits(0x1.33c2e153a6e4ep-1));  // 0.60109619279996607
  EXPECT_EQ(bits(s.zones[8].center().y()), bits(0x1.705013c3864fep-1));  // 0.71936094056869115
  EXPECT_EQ(bits(s.zones[15].center().x()), bits(0x1.57f96da151b81p-3));  // 0.16795621536786245
  EXPECT_EQ(bits(s.zones[15].center().y()), bits(0x1.148115fc176b9p-1));  // 0.54004734709061275

  // The whole 24-zone scenario of seed 1, as committed.
  GeneratorOptions o;
  o.zones = 24;
  EXPECT_EQ(scenarioToJson(generateScenario(o)),
            readText(std::string(EZLIFT_TEST_DATA_DIR) + "/generated_seed1_n24.json"));
}

TEST(ScenarioGenerator, SameSeedSameScenarioBitForBit) {
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL, 42ULL, 0xFFFFFFFFFFFFFFFFULL}) {
    GeneratorOptions o;
    o.seed = seed;
    o.zones = 50;
    const Scenario a = generateScenario(o);
    const Scenario b = generateScenario(o);
    ASSERT_EQ(a.zones.size(), b.zones.size());
    for (std::size_t i = 0; i < a.zones.size(); ++i) {
      EXPECT_EQ(bits(a.zones[i].center().x()), bits(b.zones[i].center().x()));
      EXPECT_EQ(bits(a.zones[i].center().y()), bits(b.zones[i].center().y()));
    }
    EXPECT_EQ(scenarioToJson(a), scenarioToJson(b));
    o.seed = seed + 1;
    EXPECT_NE(scenarioToJson(generateScenario(o)), scenarioToJson(a));
  }
}

TEST(ScenarioGenerator, CeilHalfUniformThenFloorHalfGaussian) {
  // With σ = 0 every Gaussian zone sits exactly at the domain centre.
  for (int n : {0, 1, 2, 5, 8}) {
    GeneratorOptions o;
    o.zones = n;
    o.gaussian_sigma = 0.0;
    o.reject_start_goal_inside = false;
    const Scenario s = generateScenario(o);
    ASSERT_EQ(s.zones.size(), static_cast<std::size_t>(n));
    const int n_uniform = (n + 1) / 2;
    for (int i = 0; i < n; ++i) {
      const bool at_centre = s.zones[i].center() == Eigen::Vector2d(0.5, 0.5);
      EXPECT_EQ(at_centre, i >= n_uniform) << "n = " << n << ", zone " << i;
    }
  }
}

TEST(ScenarioGenerator, GaussianHalfConcentratesAtTheCentre) {
  GeneratorOptions o;
  o.zones = 40000;
  o.seed = 7;
  o.reject_start_goal_inside = false;
  const Scenario s = generateScenario(o);
  const Stats u = stats(s, 0, 20000);
  const Stats g = stats(s, 20000, 40000);
  // Uniform on [0, 1]: mean 1/2, sd 1/√12 = 0.2887, central box holds 0.04.
  EXPECT_NEAR(u.mean_x, 0.5, 0.01);
  EXPECT_NEAR(u.mean_y, 0.5, 0.01);
  EXPECT_NEAR(u.sd_x, 0.2887, 0.005);
  EXPECT_NEAR(u.sd_y, 0.2887, 0.005);
  EXPECT_NEAR(u.central, 0.04, 0.008);
  // N(1/2, 0.2²) truncated to [0, 1] (±2.5σ): sd 0.2 √(1 − 5φ(2.5)/(2Φ(2.5) − 1)) = 0.1909;
  // central box (±0.5σ per axis) holds (0.38292 / 0.98758)² = 0.1503.
  EXPECT_NEAR(g.mean_x, 0.5, 0.01);
  EXPECT_NEAR(g.mean_y, 0.5, 0.01);
  EXPECT_NEAR(g.sd_x, 0.1909, 0.004);
  EXPECT_NEAR(g.sd_y, 0.1909, 0.004);
  EXPECT_NEAR(g.central, 0.1503, 0.012);
  EXPECT_GT(g.central, 3.0 * u.central);
}

TEST(ScenarioGenerator, GaussianIsNormalAndScalesWithTheDomain) {
  // A small σ on a wide, offset domain: truncation is negligible, so the Gaussian half should
  // be N(centre, (σ·width)²) in both axes (isotropic).
  GeneratorOptions o;
  o.zones = 40000;
  o.seed = 3;
  o.gaussian_sigma = 0.02;
  o.domain = Domain{10.0, 14.0, -3.0, 1.0};
  o.start = LiftedState{10.0, -3.0, 0.0};
  o.goal.position = Eigen::Vector2d(14.0, 1.0);
  o.reject_start_goal_inside = false;
  const Scenario s = generateScenario(o);
  const Stats g = stats(s, 20000, 40000);
  EXPECT_NEAR(g.mean_x, 12.0, 0.003);
  EXPECT_NEAR(g.mean_y, -1.0, 0.003);
  EXPECT_NEAR(g.sd_x, 0.08, 0.0016);
  EXPECT_NEAR(g.sd_y, 0.08, 0.0016);
  int within_1sd = 0;
  int within_2sd = 0;
  for (std::size_t i = 20000; i < 40000; ++i) {
    const double z = (s.zones[i].center().x() - 12.0) / 0.08;
    within_1sd += std::abs(z) < 1.0;
    within_2sd += std::abs(z) < 2.0;
  }
  EXPECT_NEAR(within_1sd / 20000.0, 0.6827, 0.01);
  EXPECT_NEAR(within_2sd / 20000.0, 0.9545, 0.005);
  for (const auto& z : s.zones) EXPECT_TRUE(s.domain.contains(z.center()));
  const Stats u = stats(s, 0, 20000);
  EXPECT_NEAR(u.mean_x, 12.0, 0.05);
  EXPECT_NEAR(u.sd_x, 4.0 / std::sqrt(12.0), 0.02);
}

TEST(ScenarioGenerator, RejectionKeepsStartAndGoalFree) {
  int zones_checked = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    GeneratorOptions o;
    o.seed = seed;
    o.zones = 24;
    const Scenario s = generateScenario(o);
    for (const auto& z : s.zones) {
      ASSERT_FALSE(z.contains(s.start)) << "seed " << seed;
      ASSERT_FALSE(z.contains(s.goal.state())) << "seed " << seed;
      ++zones_checked;
    }
  }
  EXPECT_EQ(zones_checked, 300 * 24);

  // Many zones: without rejection some zone threatens the start or goal, with it none does.
  GeneratorOptions o;
  o.zones = 5000;
  o.reject_start_goal_inside = false;
  int threatened = 0;
  for (const auto& z : generateScenario(o).zones) {
    threatened += z.contains(o.start) || z.contains(o.goal.state());
  }
  EXPECT_GT(threatened, 0);
  o.reject_start_goal_inside = true;
  for (const auto& z : generateScenario(o).zones) {
    EXPECT_FALSE(z.contains(o.start));
    EXPECT_FALSE(z.contains(o.goal.state()));
  }
}

TEST(ScenarioGenerator, FreeGoalHeadingKeepsTheWholeDiscClear) {
  GeneratorOptions o;
  o.zones = 5000;
  o.goal.heading.reset();
  o.goal.position = Eigen::Vector2d(0.5, 0.5);  // in the Gaussian cluster
  const Scenario s = generateScenario(o);
  EXPECT_FALSE(s.goal.heading.has_value());
  for (const auto& z : s.zones) {
    EXPECT_GT(z.distance(s.goal.state()), z.maxRange());
    EXPECT_FALSE(z.contains(s.start));
  }
}

TEST(ScenarioGenerator, RMinPassesThrough) {
  GeneratorOptions o;
  o.r_max = 0.2;
  o.r_min = 0.05;
  for (const auto& z : generateScenario(o).zones) {
    EXPECT_EQ(z.maxRange(), 0.2);
    EXPECT_EQ(z.range().minRange(), 0.05);
  }
}

TEST(ScenarioGenerator, OtherRangeModelsUseThePaperPlacement) {
  // --model bez: the same centres as the cardioid run where the rejection does not differ, every
  // zone sharing the given model, written and read back with its own keys.
  GeneratorOptions o;
  o.zones = 24;
  o.seed = 3;
  o.range = std::make_shared<const BezRange>(0.1, 0.5, 0.02);
  const Scenario s = generateScenario(o);
  ASSERT_EQ(s.zones.size(), 24u);
  for (const auto& z : s.zones) {
    EXPECT_EQ(z.rangePtr(), o.range);
    EXPECT_FALSE(z.contains(s.start));
    EXPECT_FALSE(z.contains(s.goal.state()));
  }
  const Scenario back = parseScenario(scenarioToJson(s), "back");
  for (std::size_t i = 0; i < s.zones.size(); ++i) {
    EXPECT_EQ(back.zones[i].center(), s.zones[i].center());
    EXPECT_TRUE(sameRangeFunction(back.zones[i].range(), *o.range));
  }
  GeneratorOptions huge = o;
  huge.zones = 1;
  huge.range = std::make_shared<const BezRange>(5.0, 0.5);
  expectOptionError(huge, "range", "reduce the zone range");
}

TEST(ScenarioGenerator, ImpossiblePlacementThrowsInsteadOfLooping) {
  GeneratorOptions huge;
  huge.r_max = 5.0;  // every zone would cover the start: nothing can be placed
  huge.zones = 1;
  const auto t0 = std::chrono::steady_clock::now();
  expectOptionError(huge, "r_max", "could not place zone 0 (uniform) after 100000 attempts");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  huge.reject_start_goal_inside = false;  // then it is fine
  EXPECT_EQ(generateScenario(huge).zones.size(), 1u);

  GeneratorOptions wide;
  wide.zones = 2;  // zone 1 is Gaussian
  wide.gaussian_sigma = 1e6;
  expectOptionError(wide, "gaussian_sigma", "could not place zone 1 (Gaussian)");
}

TEST(ScenarioGenerator, OptionsAreValidated) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto with = [](const std::function<void(GeneratorOptions&)>& f) {
    GeneratorOptions o;
    f(o);
    return o;
  };
  expectOptionError(with([](GeneratorOptions& o) { o.zones = -1; }), "zones", ">= 0");
  expectOptionError(with([](GeneratorOptions& o) { o.zones = 100001; }), "zones",
                    "too many zones: 100001 (limit 100000)");
  expectOptionError(with([](GeneratorOptions& o) { o.r_max = 0.0; }), "r_max", "> 0");
  expectOptionError(with([](GeneratorOptions& o) { o.r_max = -0.1; }), "r_max", "> 0");
  expectOptionError(with([&](GeneratorOptions& o) { o.r_max = nan; }), "r_max", "finite");
  expectOptionError(with([&](GeneratorOptions& o) { o.r_max = inf; }), "r_max", "finite");
  expectOptionError(with([](GeneratorOptions& o) { o.r_min = -0.01; }), "r_min", ">= 0");
  expectOptionError(with([](GeneratorOptions& o) { o.r_min = 0.2; }), "r_min",
                    "must not exceed r_max");
  expectOptionError(with([&](GeneratorOptions& o) { o.r_min = nan; }), "r_min", "finite");
  expectOptionError(with([](GeneratorOptions& o) { o.gaussian_sigma = -0.2; }), "gaussian_sigma",
                    ">= 0");
  expectOptionError(with([&](GeneratorOptions& o) { o.gaussian_sigma = nan; }),
                    "gaussian_sigma", "finite");
  expectOptionError(with([](GeneratorOptions& o) {
                      o.gaussian_sigma = 1e308;
                      o.domain.x_max = 10.0;
                    }),
                    "gaussian_sigma", "overflows");
  expectOptionError(with([](GeneratorOptions& o) { o.domain.x_max = -1.0; }), "domain.x",
                    "positive area");
  expectOptionError(with([&](GeneratorOptions& o) { o.domain.y_max = inf; }), "domain.y",
                    "finite");
  expectOptionError(with([](GeneratorOptions& o) { o.vehicle.speed = 0.0; }), "vehicle.speed",
                    "> 0");
  expectOptionError(with([](GeneratorOptions& o) { o.vehicle.turn_radius = -1.0; }),
                    "vehicle.turn_radius", "> 0");
  expectOptionError(with([](GeneratorOptions& o) { o.start.x = -0.5; }), "start",
                    "outside the domain");
  expectOptionError(with([&](GeneratorOptions& o) { o.start.psi = nan; }), "start[2]", "finite");
  expectOptionError(with([](GeneratorOptions& o) { o.goal.position.y() = 1.5; }), "goal",
                    "outside the domain");
  expectOptionError(with([&](GeneratorOptions& o) { o.goal.heading = inf; }), "goal[2]",
                    "finite");
}

TEST(ScenarioGenerator, EdgeCounts) {
  GeneratorOptions o;
  o.zones = 0;
  EXPECT_TRUE(generateScenario(o).zones.empty());
  o.zones = static_cast<int>(kMaxScenarioZones);
  o.reject_start_goal_inside = false;
  EXPECT_EQ(generateScenario(o).zones.size(), kMaxScenarioZones);
}

TEST(ScenarioGenerator, DefaultScenarioIsSeed937) {
  GeneratorOptions o;
  o.seed = kDefaultScenarioSeed;
  EXPECT_EQ(kDefaultScenarioSeed, 937u);
  EXPECT_EQ(scenarioToJson(generateScenario(o)), defaultScenarioJson());
}
