// ezlift compare's engine: sampling, clearances, the confusion matrix on a fixed scenario, the
// trade-off against max_error, the non-conservative test hook, the report (plan-level runs: tests/study/test_plan_comparison.cpp).
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ezlift/compare/analytic_clearance.h"
#include "ezlift/compare/checker_comparison.h"
#include "ezlift/compare/comparison_report.h"
#include "ezlift/compare/query_sampling.h"
#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/bez_range.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/geometry/table_range.h"
#include "ezlift/io/input_error.h"
#include "ezlift/meshes/zone_meshes.h"
#include "shrunk_mesh_world.h"

using namespace ezlift;
using namespace ezlift::compare;
using geometry::EngagementZone;
using geometry::kTwoPi;
using geometry::LiftedState;
using geometry::MotionPiece;
using geometry::Turn;

namespace {

// The fixed scenario of these tests: the default one, and a sweep over two tolerances, computed
// once (about a second).
const std::vector<ComparisonEntry>& fixedSweep() {
  static const std::vector<ComparisonEntry> entries = [] {
    CompareOptions o;
    o.max_errors = {1e-2, 2e-3};
    o.states = 4000;
    o.motions = 800;
    o.seed = 7;
    return compareCheckers(geometry::defaultScenario(), o);
  }();
  return entries;
}

// Brute-force heading-plane distance from a point to one cross-section.
double bruteDistance(const LiftedState& s, const EngagementZone& z) {
  if (z.contains(s)) return 0.0;
  double best = INFINITY;
  for (int k = 0; k < 200000; ++k) {
    const double lambda = kTwoPi * k / 200000;
    const double rho = z.range().range(s.psi - lambda);
    best = std::min(best, std::hypot(s.x - z.center().x() - rho * std::cos(lambda),
                                     s.y - z.center().y() - rho * std::sin(lambda)));
  }
  return best;
}

}  // namespace

TEST(QuerySampling, DeterministicInsideTheDomainAndAcrossTheSeam) {
  const geometry::Domain domain{0.0, 2.0, -1.0, 1.0};
  const auto a = sampleStates(domain, 500, 3), b = sampleStates(domain, 500, 3), c = sampleStates(domain, 500, 4);
  ASSERT_EQ(a.size(), 500u);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].psi, b[i].psi);
    differs |= a[i].x != c[i].x;
    EXPECT_TRUE(domain.contains(a[i].x, a[i].y));
    EXPECT_GE(a[i].psi, 0.0);
    EXPECT_LT(a[i].psi, kTwoPi);
  }
  EXPECT_TRUE(differs);

  MotionSamplingOptions mo;
  mo.max_length = 0.4;
  mo.turn_radius = 0.1;
  const auto m = sampleMotions(domain, 2000, 3, mo), m2 = sampleMotions(domain, 2000, 3, mo);
  int turns[3] = {0, 0, 0}, seam = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    EXPECT_EQ(m[i].start.x, m2[i].start.x);
    EXPECT_EQ(m[i].length, m2[i].length);
    EXPECT_GT(m[i].length, 0.0);
    EXPECT_LE(m[i].length, 0.4);
    EXPECT_LT(geometry::firstDomainExitArcLength(m[i], domain), 0.0) << "piece " << i << " leaves the domain";
    ++turns[static_cast<int>(m[i].turn)];
    seam += onHeadingSeam(m[i]);
  }
  for (int t : turns) EXPECT_GT(t, 500);
  EXPECT_GT(seam, 2000 / 8);  // the deliberate ones plus the chance crossings

  // onHeadingSeam on hand-made pieces.
  EXPECT_TRUE(onHeadingSeam({{0.5, 0.5, kTwoPi - 0.1}, Turn::Left, 0.02, 0.1}));
  EXPECT_TRUE(onHeadingSeam({{0.5, 0.5, 0.1}, Turn::Right, 0.02, 0.1}));
  EXPECT_FALSE(onHeadingSeam({{0.5, 0.5, 0.1}, Turn::Left, 0.02, 0.1}));
  EXPECT_TRUE(onHeadingSeam({{0.5, 0.5, 0.0}, Turn::Straight, 0.2, 0.1}));
  EXPECT_FALSE(onHeadingSeam({{0.5, 0.5, 1.0}, Turn::Straight, 0.2, 0.1}));
  EXPECT_THROW(sampleMotions(domain, 1, 1, {0.0, 0.1, 0.1}), std::invalid_argument);
}

TEST(AnalyticClearance, MatchesBruteForceAndNeverUndershoots) {
  const EngagementZone z = EngagementZone::cardioid({0.5, 0.5}, 0.15);
  // Flying straight at the centre from 0.3 away: the far side of the cardioid, 0.15 away.
  EXPECT_NEAR(headingPlaneDistance({0.8, 0.5, geometry::kPi}, z), 0.15, 1e-9);
  EXPECT_EQ(headingPlaneDistance({0.55, 0.5, geometry::kPi}, z), 0.0);  // inside
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.2, 0.8), h(-1.0, 8.0);
  for (int i = 0; i < 40; ++i) {
    const LiftedState s{u(rng), u(rng), h(rng)};
    const double fast = headingPlaneDistance(s, z), brute = bruteDistance(s, z);
    // The boundary moves ≤ (ρ + |ρ'|)·2π/200000 ≈ 7.1e-6 LU between brute-force samples, so the
    // true distance is ≥ brute − 3.6e-6; the fast value must not go below it (it measures actual
    // boundary points) nor miss the minimum by more than the brute-force grid does.
    EXPECT_GE(fast, brute - 3.6e-6) << s.x << " " << s.y << " " << s.psi;
    EXPECT_LE(fast, brute + 1e-7) << s.x << " " << s.y << " " << s.psi;
    EXPECT_LE(fast, std::max(0.0, z.distance(s) - z.threatRange(s)) + 1e-15);  // ≤ the radial gap
  }
  // A piece's clearance is the minimum over its states.
  const MotionPiece p{{0.2, 0.2, 0.3}, Turn::Left, 0.25, 0.1};
  double sampled = INFINITY;
  for (int k = 0; k <= 2000; ++k) sampled = std::min(sampled, headingPlaneDistance(p.stateAt(p.length * k / 2000), z));
  EXPECT_GE(pieceClearance(p, {z}), sampled - 1e-4);  // golden refinement may beat the grid slightly
  EXPECT_LE(pieceClearance(p, {z}), sampled + 1e-9);
  EXPECT_EQ(pieceClearance({{0.3, 0.5, 0.0}, Turn::Straight, 0.4, 0.1}, {z}), 0.0);  // through the zone
  EXPECT_TRUE(std::isinf(stateClearance({0.1, 0.1, 0.0}, {})));
}

TEST(CheckerComparison, CountsAddUpAndTheMeshMissesNothing) {
  for (const ComparisonEntry& e : fixedSweep()) {
    EXPECT_EQ(e.states.count, 4000u);
    EXPECT_EQ(e.states.confusion.total(), 4000u);
    EXPECT_EQ(e.motions.confusion.total(), 800u);
    EXPECT_EQ(e.states.confusion.analytic_only, 0u) << "max_error " << e.mesh.max_error;
    EXPECT_EQ(e.motions.confusion.analytic_only, 0u) << "max_error " << e.mesh.max_error;
    EXPECT_TRUE(e.states.analytic_only_cases.empty());
    // Mesh-only hits lie within the proven bound of the analytic solid.
    ASSERT_TRUE(e.states.max_mesh_only_clearance);
    EXPECT_GT(*e.states.max_mesh_only_clearance, 0.0);
    EXPECT_TRUE(e.states.clearance_within_bound()) << *e.states.max_mesh_only_clearance;
    EXPECT_TRUE(e.motions.clearance_within_bound());
    EXPECT_LE(e.mesh.error_bound, e.mesh.max_error);
    EXPECT_EQ(e.states.clearance_bound, e.mesh.error_bound);
    EXPECT_GT(e.motions.clearance_bound, e.mesh.error_bound);
    EXPECT_GT(e.mesh.triangles, 0u);
    EXPECT_GT(e.mesh.build_s, 0.0);
    EXPECT_GT(e.states.analytic_ns.median, 0.0);
    EXPECT_GE(e.states.mesh_ns.p95, e.states.mesh_ns.median);
    EXPECT_GT(e.states.analytic_ns.batch_mean, 0.0);
    EXPECT_GT(e.motions.mesh_ns.batch_mean, 0.0);
    EXPECT_GT(e.motions.seam_pieces, 800u / 8);
    EXPECT_EQ(e.motions.seam_confusion.total(), e.motions.seam_pieces);
    EXPECT_EQ(e.motions.seam_confusion.analytic_only, 0u);
    EXPECT_GT(e.motions.seam_confusion.both_hit + e.motions.seam_confusion.mesh_only, 0u);
    EXPECT_EQ(e.motions.by_turn[0].total() + e.motions.by_turn[1].total() + e.motions.by_turn[2].total(), 800u);
    // Straight pieces are swept with 1e-6 LU capsules: their clearance stays within error_bound.
    if (e.motions.by_turn_max_mesh_only_clearance[1]) {
      EXPECT_LE(*e.motions.by_turn_max_mesh_only_clearance[1], e.mesh.error_bound + 2e-6);
    }
  }
  // The queries are the same for every max_error, so the analytic answers are too.
  const auto& a = fixedSweep()[0];
  const auto& b = fixedSweep()[1];
  EXPECT_EQ(a.states.confusion.both_hit + a.states.confusion.analytic_only,
            b.states.confusion.both_hit + b.states.confusion.analytic_only);
  EXPECT_EQ(a.motions.confusion.both_hit, b.motions.confusion.both_hit);
}

TEST(CheckerComparison, MeshOnlyHitsShrinkWithMaxError) {
  const auto& coarse = fixedSweep()[0];
  const auto& fine = fixedSweep()[1];
  EXPECT_GT(coarse.states.confusion.mesh_only, fine.states.confusion.mesh_only);
  EXPECT_GT(coarse.motions.confusion.mesh_only, fine.motions.confusion.mesh_only);
  EXPECT_GT(*coarse.states.max_mesh_only_clearance, *fine.states.max_mesh_only_clearance);
  EXPECT_LT(coarse.mesh.triangles, fine.mesh.triangles);
}

TEST(CheckerComparison, InjectedShrunkMeshWorldMakesAnalyticOnlyHitsAndExitFour) {
  CompareOptions o;
  o.max_errors = {1e-2};
  o.states = 1500;
  o.motions = 300;
  ComparisonReport report;
  report.scenario = "<default>";
  report.options = o;
  const geometry::Scenario scenario = geometry::defaultScenario();
  report.entries = compareCheckers(scenario, o, test::shrunkMeshWorlds(0.8));
  const ComparisonEntry& e = report.entries.at(0);
  EXPECT_GT(e.states.confusion.analytic_only, 0u);
  EXPECT_GT(e.motions.confusion.analytic_only, 0u);
  EXPECT_EQ(e.states.analytic_only_cases.size(), e.states.confusion.analytic_only);
  // The world compared is the injected one (each zone's own mesh); the bound it is held to stays
  // that of the conservative meshes at the max-error.
  std::size_t triangles = 0;
  double error_bound = 0.0;
  for (const auto& z : scenario.zones) {
    const meshes::ZoneMesh zm = meshes::meshZone(z, meshes::ZoneMeshOptions{1e-2});
    triangles += zm.mesh.triangles.size();
    error_bound = std::max(error_bound, zm.error_bound);
  }
  EXPECT_EQ(e.mesh.triangles, triangles);
  EXPECT_EQ(e.mesh.error_bound, error_bound);
  // Each listed case is a real analytic hit at the listed coordinates.
  const geometry::AnalyticChecker analytic(scenario.zones, scenario.domain);
  for (const auto& c : e.states.analytic_only_cases) {
    EXPECT_FALSE(analytic.checkState(c.query.start).free);
    EXPECT_EQ(analytic.zoneContaining(c.query.start), c.analytic.zone);
  }
  for (const auto& c : e.motions.analytic_only_cases) EXPECT_FALSE(analytic.checkPiece(c.query).free);
  EXPECT_FALSE(report.meshMissedNothing());
  EXPECT_NE(reportToText(report, 4).find("ANALYTIC-ONLY"), std::string::npos);

  // The listing is capped, the count is not.
  o.max_listed_cases = 3;
  const auto capped = compareCheckers(scenario, o, test::shrunkMeshWorlds(0.8));
  EXPECT_EQ(capped[0].states.analytic_only_cases.size(), 3u);
  EXPECT_EQ(capped[0].states.confusion.analytic_only, e.states.confusion.analytic_only);
}

// Meshes of the caller's (givenMeshWorlds, `compare --meshes`): ez_<i> for zone i, as given; a
// zone without its mesh is the file's input error.
TEST(CheckerComparison, GivenMeshesAreComparedAsGiven) {
  const geometry::Scenario scenario = geometry::defaultScenario();
  CompareOptions o;
  o.max_errors = {1e-2};
  o.states = 500;
  o.motions = 100;
  std::vector<meshes::NamedMesh> given = meshes::meshZones(scenario.zones, meshes::ZoneMeshOptions{1e-2});
  std::size_t triangles = 0;
  for (const auto& m : given) triangles += m.mesh.triangles.size();
  ComparisonReport report;
  report.options = o;
  report.meshes = "zones.obj";
  report.entries = compareCheckers(scenario, o, givenMeshWorlds(given, "zones.obj"));
  EXPECT_EQ(report.entries.at(0).mesh.triangles, triangles);
  EXPECT_TRUE(report.meshMissedNothing());
  EXPECT_EQ(nlohmann::json::parse(reportToJson(report, 0)).at("meshes").get<std::string>(), "zones.obj");

  given.pop_back();
  try {
    compareCheckers(scenario, o, givenMeshWorlds(given, "zones.obj"));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "zones.obj");
    EXPECT_EQ(e.field(), "<file>");
  }
}

TEST(ComparisonReport, JsonHasTheDocumentedFields) {
  ComparisonReport report;
  report.scenario = "<default>";
  report.options.max_errors = {1e-2, 2e-3};
  report.entries = fixedSweep();
  EXPECT_TRUE(report.meshMissedNothing());
  const nlohmann::json j = nlohmann::json::parse(reportToJson(report, 0));
  ASSERT_EQ(j.at("entries").size(), 2u);
  for (const auto& e : j.at("entries")) {
    for (const char* kind : {"states", "motions"}) {
      const auto& s = e.at(kind);
      for (const char* f : {"both_free", "both_hit", "mesh_only", "analytic_only"}) {
        EXPECT_TRUE(s.at("confusion").at(f).is_number_unsigned()) << kind << " " << f;
      }
      EXPECT_TRUE(s.at("max_mesh_only_clearance").is_number());
      EXPECT_TRUE(s.at("analytic_only_cases").is_array());
      for (const char* c : {"analytic", "mesh"}) {
        EXPECT_TRUE(s.at("timing_ns").at(c).at("median").is_number());
        EXPECT_TRUE(s.at("timing_ns").at(c).at("p95").is_number());
        EXPECT_TRUE(s.at("timing_ns").at(c).at("batch_mean").is_number());
      }
      EXPECT_TRUE(s.at("clearance_bound").is_number());
    }
    EXPECT_TRUE(e.at("mesh").at("max_error").is_number());
    EXPECT_TRUE(e.at("mesh").at("triangles").is_number_unsigned());
    EXPECT_TRUE(e.at("mesh").at("build_s").is_number());
  }
  EXPECT_EQ(j.at("entries")[0].at("mesh").at("max_error").get<double>(), 1e-2);
  EXPECT_EQ(j.at("exit_code").get<int>(), 0);
  EXPECT_TRUE(j.at("plan").is_null());
  EXPECT_FALSE(j.contains("meshes"));  // only when the meshes are given
}

TEST(CheckerComparison, BadOptionsAreInputErrors) {
  const auto bad = [](auto mutate) {
    CompareOptions o;
    o.states = 10;
    o.motions = 10;
    mutate(o);
    return o;
  };
  const geometry::Scenario s = geometry::defaultScenario();
  EXPECT_THROW(compareCheckers(s, bad([](CompareOptions& o) { o.max_errors.clear(); })), InputError);
  EXPECT_THROW(compareCheckers(s, bad([](CompareOptions& o) { o.max_errors = {1e-2, -1.0}; })), InputError);
  EXPECT_THROW(compareCheckers(s, bad([](CompareOptions& o) { o.max_errors = {NAN}; })), InputError);
  EXPECT_THROW(compareCheckers(s, bad([](CompareOptions& o) { o.max_errors = {1e-9}; })), InputError);  // mesher cap
  EXPECT_THROW(compareCheckers(s, bad([](CompareOptions& o) { o.max_motion_length = 0.0; })), InputError);
  EXPECT_THROW(compareCheckers(s, bad([](CompareOptions& o) { o.states = 1000000000; })), InputError);
  EXPECT_THROW(compareCheckers(s, bad([](CompareOptions& o) { o.seam_fraction = 2.0; })), InputError);
}

TEST(CheckerComparison, EveryZoneModelHasNoAnalyticOnlyHit) {
  // Issue 16: scenarios of BEZ zones, of kinked tables and the mixed example: the mesh world never
  // misses what the certified analytic checks report, and its extra hits stay within the bound.
  std::vector<geometry::Scenario> scenarios;
  scenarios.push_back(geometry::loadScenario(std::string(EZLIFT_TEST_DATA_DIR) + "/example_mixed_models.json"));
  geometry::Scenario bez = scenarios[0], table = scenarios[0];
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.05, 0.95), r(0.0, 0.15);
  bez.zones.clear();
  table.zones.clear();
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector2d c(u(rng), u(rng));
    bez.zones.emplace_back(c, std::make_shared<geometry::BezRange>(0.06 + 0.04 * u(rng), 0.9 * u(rng), 0.02 * u(rng)));
    std::vector<double> v(3 + i % 5);
    for (auto& x : v) x = 0.02 + r(rng);
    table.zones.emplace_back(c, std::make_shared<geometry::TableRange>(v));
  }
  scenarios.push_back(bez);
  scenarios.push_back(table);
  for (const auto& s : scenarios) {
    CompareOptions o;
    o.max_errors = {1e-2};
    o.states = 20000;
    o.motions = 3000;
    o.seed = 3;
    for (const auto& e : compareCheckers(s, o)) {
      EXPECT_EQ(e.states.confusion.analytic_only, 0u);
      EXPECT_EQ(e.motions.confusion.analytic_only, 0u);
      EXPECT_TRUE(e.states.clearance_within_bound());
      EXPECT_TRUE(e.motions.clearance_within_bound());
      EXPECT_GT(e.states.confusion.both_hit, 100u);
      EXPECT_GT(e.motions.confusion.both_hit, 50u);
    }
  }
}
