#include "ezlift/planner/planner_factory.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>

#include "ezlift/io/input_error.h"
#include "ezlift/planner/connect_then_rrtstar.h"
#include "ezlift/planner/dubins_hybrid_astar.h"
#include "ezlift/planner/dubins_rrt_connect.h"
#include "ezlift/planner/planner_param_bounds.h"
#include "ezlift/planner/robust_dubins_state_space.h"
#include "dubins_nearest_neighbors.h"

namespace ezlift::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// An OMPL RRT* planner whose neighbour structure, on a RobustDubinsStateSpace, is ezlift's exact
// one on the grid of that space (OMPL's default re-solves O(n log k) Dubins paths per query on
// this non-metric space). Installed at the first setup(), as OMPL's setNearestNeighbors() would.
template <typename Base>
class WithDubinsNeighbors : public Base {
 public:
  using Base::Base;
  void setup() override {
    if (!this->nn_) {
      if (const auto grid = neighborGridFor(*this->si_)) {
        Base::clear();
        auto nn = std::make_shared<DubinsNearestNeighbors<typename Base::Motion*>>(*grid);
        // OMPL's RRT* measures distanceFunction(a, b) = si->distance(a->state, b->state).
        nn->setDubinsDistance(RobustDubinsStateSpace::of(this->si_, "RRT*").turnRadius(), /*reversed=*/false);
        this->nn_ = nn;
      }
    }
    Base::setup();
  }
};

ob::PlannerPtr newPlanner(PlannerKind kind, const ob::SpaceInformationPtr& si) {
  switch (kind) {
    case PlannerKind::kRrtStar: return std::make_shared<WithDubinsNeighbors<og::RRTstar>>(si);
    case PlannerKind::kInformedRrtStar: return std::make_shared<WithDubinsNeighbors<og::InformedRRTstar>>(si);
    case PlannerKind::kSorrtStar: return std::make_shared<WithDubinsNeighbors<og::SORRTstar>>(si);
    case PlannerKind::kBitStar: return std::make_shared<og::BITstar>(si);
    case PlannerKind::kAbitStar: return std::make_shared<og::ABITstar>(si);
    case PlannerKind::kAitStar: return std::make_shared<og::AITstar>(si);
    case PlannerKind::kFmtStar: return std::make_shared<og::FMT>(si);
    case PlannerKind::kPrmStar: return std::make_shared<og::PRMstar>(si);
    case PlannerKind::kRrtConnect: return std::make_shared<DubinsRRTConnect>(si);
    case PlannerKind::kConnectRrtStar: return std::make_shared<ConnectThenRRTstar>(si);
    case PlannerKind::kHybridAStar: return std::make_shared<DubinsHybridAStar>(si);
  }
  throw std::logic_error("makePlanner: a planner kind without a constructor");
}

// ezlift's defaults for the Dubins problem (applied before the user's parameters).
std::vector<PlannerParam> defaultsFor(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::kRrtStar:
    case PlannerKind::kInformedRrtStar:
    case PlannerKind::kSorrtStar:
    case PlannerKind::kConnectRrtStar:
      // r-disc neighbours: with k-nearest, OMPL's RRT* only rewires a neighbour whose distance
      // *to* the new state is below the range, which on the forward-only Dubins space rules out
      // rewiring anything only reachable from the new state (the goal among them).
      return {{"range", "0.3"}, {"goal_bias", "0.05"}, {"delay_collision_checking", "1"}, {"use_k_nearest", "0"}};
    case PlannerKind::kRrtConnect: return {{"range", "0.3"}};
    default: return {};
  }
}

bool isFalseValue(const std::string& v) { return v == "0" || v == "false" || v == "False" || v == "FALSE"; }

// RRT*'s sampling switches depend on each other; OMPL 1.5.2 prints an error for a bad
// combination (in the setter itself) and then runs on, or dereferences a sampler it never made:
// ordered_sampling=1 alone, and pruned_measure=1 with tree_pruning=1, crashed with SIGSEGV. So
// the combination the assignments would make is checked before any is applied.
void requireConsistentSampling(const std::string& name, const ob::Planner& planner,
                               const std::vector<PlannerParam>& assignments) {
  const ob::ParamSet& params = planner.params();
  std::map<std::string, std::string> value;
  for (const auto& [key, param] : params.getParams()) value[key] = param->getValue();
  for (const auto& [key, v] : assignments) {
    if (value.count(key)) value[key] = (v == "true") ? "1" : (v == "false") ? "0" : v;
  }
  const auto on = [&](const char* key) { return value.count(key) && value.at(key) == "1"; };
  // Informed RRT*, SORRT* and connect-rrtstar's optimiser are informed by construction and do
  // not declare the switch.
  const bool informed = on("informed_sampling") || !params.hasParam("informed_sampling");
  const auto refuse = [&](const std::string& why) {
    throw InputError("<argument>", "--param", "planner '" + name + "': " + why);
  };
  if (on("informed_sampling") && on("sample_rejection")) {
    refuse("informed_sampling=1 and sample_rejection=1 are mutually exclusive");
  }
  if (on("ordered_sampling") && !informed && !on("sample_rejection")) {
    refuse("ordered_sampling=1 needs informed_sampling=1 or sample_rejection=1");
  }
  if (on("pruned_measure") && !(informed && on("tree_pruning"))) {
    refuse("pruned_measure=1 needs informed_sampling=1 and tree_pruning=1");
  }
}

}  // namespace

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& row : plannerKinds()) out.emplace_back(row.name);
    return out;
  }();
  return names;
}

bool isAnytimePlanner(const std::string& name) {
  const PlannerKindInfo* row = findPlannerKind(name);
  return row && row->anytime;
}

bool needsPlanarCostHeuristic(const std::string& name) {
  const PlannerKindInfo* row = findPlannerKind(name);
  return row && row->planar_cost_heuristic;
}

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si,
                           const std::vector<PlannerParam>& params) {
  const PlannerKind kind = parsePlannerKind(name).kind;
  ob::PlannerPtr planner = newPlanner(kind, si);
  std::vector<PlannerParam> all = defaultsFor(kind);
  all.insert(all.end(), params.begin(), params.end());
  requireConsistentSampling(name, *planner, all);
  // OMPL's setters of the dependent switches check the others as they are at that moment:
  // apply what they depend on first (the order is otherwise the user's).
  const auto rank = [](const std::string& key) {
    if (key == "ordered_sampling" || key == "pruned_measure") return 2;
    if (key == "informed_sampling" || key == "sample_rejection" || key == "tree_pruning") return 1;
    return 0;
  };
  std::stable_sort(all.begin(), all.end(), [&](const PlannerParam& a, const PlannerParam& b) { return rank(a.first) < rank(b.first); });
  for (const auto& [key, value] : all) {
    if (key == "delay_collision_checking" && isFalseValue(value)) {
      throw InputError("<argument>", "--param",
                       "delay_collision_checking=" + value +
                           " is unsound on the forward-only Dubins space (RRT* would accept rewired edges "
                           "checked only in the opposite direction)");
    }
    if (!planner->params().hasParam(key)) {
      std::string known;
      std::vector<std::string> keys;
      planner->params().getParamNames(keys);
      for (const auto& k : keys) known += (known.empty() ? "" : ", ") + k;
      throw InputError("<argument>", "--param",
                       "planner '" + name + "' has no parameter '" + key + "' (" + (known.empty() ? "it has none" : "has: " + known) + ")");
    }
    // Every numeric parameter has a declared range (planner_param_bounds.h); OMPL's booleans
    // (range suggestion "0,1") read any text but "1"/"true" as false: no silent false.
    const auto param = planner->params().getParams().find(key);
    const bool boolean = param != planner->params().getParams().end() && param->second->getRangeSuggestion() == "0,1";
    if (boolean) {
      if (value != "0" && value != "1" && value != "true" && value != "false") {
        throw InputError("<argument>", "--param", key + "=" + value + ": must be 0, 1, true or false");
      }
    } else if (plannerParamBound(key)) {
      checkPlannerParamValue(key, value);
    } else {
      throw InputError("<argument>", "--param",
                       "planner '" + name + "' parameter '" + key + "' has no declared range in ezlift (not settable)");
    }
    bool accepted = false;
    try {
      accepted = planner->params().setParam(key, value);
    } catch (const std::exception&) {
      accepted = false;  // OMPL's string conversion throws std::runtime_error for e.g. "nan" or "abc"
    }
    if (!accepted) {
      throw InputError("<argument>", "--param", "planner '" + name + "' rejected " + key + "=" + value);
    }
  }
  return planner;
}

void checkPlannerParams(const std::string& name, const std::vector<PlannerParam>& params) {
  auto space = std::make_shared<RobustDubinsStateSpace>(0.1);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(1.0);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State*) { return true; });
  (void)makePlanner(name, si, params);
}

}  // namespace ezlift::planner
