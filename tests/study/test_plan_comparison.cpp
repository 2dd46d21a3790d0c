// The plan-level comparison of `ezlift compare --plan` (ezlift/study/plan_comparison.h): every
// run in a child process of its own, reproducible from its seed, every path verified; a mesh
// that is not conservative makes paths fail verification and the report exit 4.
#include <csignal>
#include <cstdlib>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ezlift/compare/checker_comparison.h"
#include "ezlift/compare/comparison_report.h"
#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/meshes/checker_factory.h"
#include "ezlift/study/plan_comparison.h"
#include "compare/shrunk_mesh_world.h"

using namespace ezlift;
using namespace ezlift::compare;

namespace {
// A checker whose process dies (as OMPL does on an internal assertion) on its first query.
class AbortingChecker : public geometry::CollisionChecker {
 public:
  geometry::CollisionResult checkState(const geometry::LiftedState&) const override { die(); }
  geometry::CollisionResult checkPiece(const geometry::MotionPiece&) const override { die(); }
  std::string name() const override { return "aborting"; }

 private:
  [[noreturn]] static void die() {
    std::signal(SIGABRT, SIG_DFL);
    std::abort();
  }
};

// A checker that reports every query in collision: planPath refuses the start (an InputError
// raised in the child process).
class BlockedChecker : public geometry::CollisionChecker {
 public:
  geometry::CollisionResult checkState(const geometry::LiftedState&) const override { return blocked(); }
  geometry::CollisionResult checkPiece(const geometry::MotionPiece&) const override { return blocked(); }
  std::string name() const override { return "blocked"; }

 private:
  static geometry::CollisionResult blocked() {
    geometry::CollisionResult r;
    r.free = false;
    r.reason = geometry::CollisionResult::Reason::kZone;
    r.zone = 0;
    return r;
  }
};
}  // namespace

TEST(PlanComparison, SameSeedSameRunAndEveryPathVerified) {
  const geometry::Scenario scenario = geometry::defaultScenario();
  const geometry::AnalyticChecker analytic(scenario.zones, scenario.domain);
  PlanCompareOptions o;
  o.iterations = 1500;
  o.runs = 2;
  o.first_seed = 5;
  const PlanRunsSummary first = study::planRuns(scenario, analytic, o);
  const PlanRunsSummary again = study::planRuns(scenario, analytic, o);
  ASSERT_EQ(first.runs.size(), 2u);
  EXPECT_EQ(first.checker, "analytic");
  EXPECT_EQ(first.runs[0].seed, 5u);
  EXPECT_EQ(first.runs[1].seed, 6u);
  for (std::size_t k = 0; k < 2; ++k) {
    // Each run plans in its own process with its own seed: reproducible in one process.
    EXPECT_EQ(first.runs[k].solved, again.runs[k].solved);
    EXPECT_EQ(first.runs[k].length, again.runs[k].length);
    EXPECT_EQ(first.runs[k].state_checks, again.runs[k].state_checks);
    if (first.runs[k].has_path) {
      EXPECT_TRUE(first.runs[k].verified) << first.runs[k].message;
    }
    EXPECT_GT(first.runs[k].checks_per_s, 0.0);
  }
  EXPECT_EQ(first.verification_failures, 0);
  EXPECT_GT(first.solved, 0);

  const auto world = meshes::makeMeshWorld(scenario.zones, scenario.domain, meshes::MeshWorldOptions{1e-2}, "<scenario>");
  const PlanRunsSummary mesh = study::planRuns(scenario, *world, o, 1e-2);
  EXPECT_EQ(mesh.checker, "mesh");
  EXPECT_EQ(mesh.verification_failures, 0);

  o.planner = "nosuch";
  EXPECT_THROW(study::planRuns(scenario, analytic, o), InputError);
  o.planner = "rrtstar";
  o.runs = 0;
  EXPECT_THROW(study::planRuns(scenario, analytic, o), InputError);
}

TEST(PlanComparison, ShrunkMeshPathsFailVerificationAndTheReportExitsFour) {
  const geometry::Scenario scenario = geometry::defaultScenario();
  PlanCompareOptions o;
  o.iterations = 3000;
  o.runs = 1;
  const auto world = test::shrunkMeshWorld(scenario.zones, scenario.domain, meshes::MeshWorldOptions{1e-2}, 0.6);
  PlanSection section;
  section.options = o;
  section.checkers.push_back(study::planRuns(scenario, *world, o, 1e-2));
  const PlanRun& run = section.checkers[0].runs.at(0);
  ASSERT_TRUE(run.has_path) << run.message;
  EXPECT_FALSE(run.verified);
  EXPECT_FALSE(run.solved);  // planPath never reports a path the verifier rejects as solved
  EXPECT_NE(run.message.find("verification"), std::string::npos) << run.message;
  EXPECT_EQ(section.checkers[0].verification_failures, 1);
  ComparisonReport report;
  report.plan = section;  // no query entries: the plan alone decides
  EXPECT_FALSE(report.meshMissedNothing());
  const nlohmann::json j = nlohmann::json::parse(reportToJson(report, 4));
  EXPECT_EQ(j.at("plan").at("checkers")[0].at("runs")[0].at("verified").get<bool>(), false);
}

TEST(PlanComparison, ARunWhoseProcessDiesIsRecordedNotFatal) {
  const geometry::Scenario scenario = geometry::defaultScenario();
  PlanCompareOptions o;
  o.iterations = 100;
  o.runs = 2;
  const PlanRunsSummary s = study::planRuns(scenario, AbortingChecker(), o);
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_EQ(s.checker, "aborting");
  EXPECT_EQ(s.solved, 0);
  for (const PlanRun& run : s.runs) {
    EXPECT_FALSE(run.solved);
    EXPECT_FALSE(run.has_path);
    EXPECT_EQ(run.message, "the planning process died with signal 6 (abort, e.g. an OMPL assertion)");
  }
}

TEST(PlanComparison, AnInputErrorOfTheChildIsRethrownWhole) {
  const geometry::Scenario scenario = geometry::defaultScenario();
  PlanCompareOptions o;
  o.iterations = 100;
  o.runs = 1;
  try {
    study::planRuns(scenario, BlockedChecker(), o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_FALSE(e.field().empty());
    EXPECT_FALSE(e.reason().empty());
    EXPECT_NE(std::string(e.what()).find(e.reason()), std::string::npos) << e.what();
  }
}
