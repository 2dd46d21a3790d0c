// The planner-kind table (ezlift/planner/planner_kind.h): every row names a planner the factory
// knows, and the texts built from it are the ones the command line has always shown.
#include <string>

#include <gtest/gtest.h>

#include "ezlift/io/input_error.h"
#include "ezlift/planner/planner_factory.h"
#include "ezlift/planner/planner_kind.h"

using namespace ezlift::planner;

TEST(PlannerKind, EveryRowParsesBackAndIsInPlannerNames) {
  ASSERT_EQ(plannerKinds().size(), plannerNames().size());
  for (std::size_t i = 0; i < plannerKinds().size(); ++i) {
    const PlannerKindInfo& row = plannerKinds()[i];
    EXPECT_EQ(plannerNames()[i], row.name);
    EXPECT_EQ(&parsePlannerKind(row.name), &row);
    EXPECT_EQ(plannerKindName(row.kind), row.name);
    EXPECT_EQ(&plannerKindInfo(row.kind), &row);
    EXPECT_EQ(isAnytimePlanner(row.name), row.anytime);
    EXPECT_EQ(needsPlanarCostHeuristic(row.name), row.planar_cost_heuristic);
  }
  EXPECT_EQ(plannerKindName(kDefaultPlannerKind), "connect-rrtstar");
  EXPECT_FALSE(isAnytimePlanner("rrtconnect"));
  EXPECT_TRUE(needsPlanarCostHeuristic("aitstar"));
}

TEST(PlannerKind, MessagesAndHelpAreTheDocumentedOnes) {
  const std::string known =
      "rrtstar, informed-rrtstar, sorrtstar, bitstar, abitstar, aitstar, fmtstar, prmstar, rrtconnect, "
      "connect-rrtstar, hybrid-astar";
  EXPECT_EQ(plannerNameList(), known);
  try {
    (void)parsePlannerKind("rrt");
    ADD_FAILURE() << "parsed an unknown planner";
  } catch (const ezlift::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "<argument>: --planner: unknown planner 'rrt' (known: " + known + ")");
  }
  EXPECT_EQ(plannerHelp(),
            "connect-rrtstar (default: RRT-Connect's first path, then informed RRT*), rrtstar (the paper's), "
            "informed-rrtstar, sorrtstar, bitstar, abitstar, aitstar, fmtstar, prmstar, rrtconnect, hybrid-astar");
}
