// Planners by name and their parameters: every numeric parameter of every planner has a
// declared range (planner_param_bounds.h), values outside it are refused, its ends accepted.
#include <gtest/gtest.h>

#include <cfloat>
#include <map>
#include <string>

#include <ompl/base/SpaceInformation.h>
#include <ompl/util/Console.h>

#include "ezlift/io/input_error.h"
#include "ezlift/planner/planner_factory.h"
#include "ezlift/planner/planner_param_bounds.h"
#include "ezlift/planner/robust_dubins_state_space.h"

namespace ezlift::planner {
namespace {

ompl::base::SpaceInformationPtr unitSquare() {
  auto space = std::make_shared<RobustDubinsStateSpace>(0.1);
  ompl::base::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(1.0);
  space->setBounds(bounds);
  auto si = std::make_shared<ompl::base::SpaceInformation>(space);
  si->setStateValidityChecker([](const ompl::base::State*) { return true; });
  si->setup();
  return si;
}

std::string text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool accepted(const std::string& planner, const std::string& key, const std::string& value) {
  try {
    makePlanner(planner, unitSquare(), {{key, value}});
    return true;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--param"), std::string::npos) << e.what();
    return false;
  }
}

TEST(PlannerParams, EveryNumericParameterOfEveryPlannerHasARange) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  int numeric = 0;
  for (const auto& name : plannerNames()) {
    const auto planner = makePlanner(name, unitSquare());
    for (const auto& [key, param] : planner->params().getParams()) {
      if (param->getRangeSuggestion() == "0,1") continue;  // a boolean
      ++numeric;
      const auto bound = plannerParamBound(key);
      ASSERT_TRUE(bound.has_value()) << name << ": parameter " << key << " has no declared range";
      // Its current (default) value lies in it.
      EXPECT_TRUE(accepted(name, key, param->getValue())) << name << " " << key << "=" << param->getValue();
      // The ends: lo accepted unless open, hi accepted; beyond both refused.
      if (!bound->lo_open) {
        EXPECT_TRUE(accepted(name, key, text(bound->lo))) << name << " " << key;
      }
      EXPECT_FALSE(accepted(name, key, text(bound->lo - (bound->lo == 0.0 ? 1.0 : std::abs(bound->lo))))) << key;
      if (bound->hi < DBL_MAX) {
        EXPECT_TRUE(accepted(name, key, text(bound->hi))) << name << " " << key;
        EXPECT_FALSE(accepted(name, key, text(bound->hi * 2 + 1))) << name << " " << key;
      }
      for (const char* junk : {"", "nan", "inf", "-inf", "1e999", "abc", " 1", "0x10"}) {
        EXPECT_FALSE(accepted(name, key, junk)) << name << " " << key << "=" << junk;
      }
      if (bound->integer) {
        EXPECT_FALSE(accepted(name, key, "1.5")) << name << " " << key;
        EXPECT_FALSE(accepted(name, key, "1e2")) << name << " " << key;
      }
    }
  }
  EXPECT_GT(numeric, 40);
}

TEST(PlannerParams, BatchSizesThatAllocateBeforeTheBudgetIsCheckedAreCapped) {
  // bitstar with samples_per_batch=10^9 ran 32 s and reached 6.8 GB on a 0.2 s budget.
  for (const char* planner : {"bitstar", "abitstar", "aitstar"}) {
    EXPECT_FALSE(accepted(planner, "samples_per_batch", "1000000000")) << planner;
    EXPECT_TRUE(accepted(planner, "samples_per_batch", "10000")) << planner;
    EXPECT_FALSE(accepted(planner, "samples_per_batch", "100000")) << planner;
  }
  EXPECT_FALSE(accepted("fmtstar", "num_samples", "100000"));
  EXPECT_TRUE(accepted("fmtstar", "num_samples", "10000"));
  EXPECT_FALSE(accepted("sorrtstar", "ordering_batch_size", "100000"));
  EXPECT_FALSE(accepted("rrtstar", "number_sampling_attempts", "1000000"));
  // Prefixed parameters of connect-rrtstar are bounded as their planners' own.
  EXPECT_FALSE(accepted("connect-rrtstar", "astar.headings", "5000"));
  EXPECT_FALSE(accepted("connect-rrtstar", "connect.range", "0"));
  EXPECT_TRUE(accepted("connect-rrtstar", "connect.range", "0.5"));
}

TEST(PlannerParams, DependentSamplingSwitchesAreConsistent) {
  // OMPL 1.5.2 printed an error for each and then crashed (the first two) or ran on.
  const auto refused = [](std::vector<PlannerParam> params) {
    try {
      makePlanner("rrtstar", unitSquare(), params);
      return false;
    } catch (const InputError& e) {
      return std::string(e.what()).find("--param") != std::string::npos;
    }
  };
  EXPECT_TRUE(refused({{"ordered_sampling", "1"}}));
  EXPECT_TRUE(refused({{"tree_pruning", "1"}, {"pruned_measure", "1"}}));
  EXPECT_TRUE(refused({{"pruned_measure", "1"}, {"tree_pruning", "1"}}));
  EXPECT_TRUE(refused({{"informed_sampling", "1"}, {"sample_rejection", "1"}}));
  EXPECT_FALSE(refused({{"informed_sampling", "1"}, {"ordered_sampling", "1"}}));
  EXPECT_FALSE(refused({{"informed_sampling", "1"}, {"tree_pruning", "1"}, {"pruned_measure", "1"}}));
  // The informed planners are informed by construction: their ordered sampling is consistent.
  EXPECT_NO_THROW(makePlanner("sorrtstar", unitSquare()));
  EXPECT_NO_THROW(makePlanner("informed-rrtstar", unitSquare(), {{"ordered_sampling", "1"}}));
}

TEST(PlannerParams, MessagesNameTheParameterAndItsRange) {
  try {
    makePlanner("bitstar", unitSquare(), {{"samples_per_batch", "0"}});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("samples_per_batch=0: must be an integer in [1, 10000]"), std::string::npos)
        << e.what();
  }
  try {
    makePlanner("rrtstar", unitSquare(), {{"range", "-1"}});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("range=-1: must be a number in [1e-12, 1e+300] (LU)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ezlift::planner
