#include "ezlift/planner/connect_then_rrtstar.h"

#include <limits>
#include <vector>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>

#include "dubins_nearest_neighbors.h"

namespace ezlift::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

ConnectThenRRTstar::ConnectThenRRTstar(const ob::SpaceInformationPtr& si)
    : ob::Planner(si, "ConnectThenRRTstar"),
      connect_(std::make_shared<DubinsRRTConnect>(si)),
      optimiser_(std::make_shared<og::InformedRRTstar>(si)) {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  specs_.optimizingPaths = true;
  specs_.approximateSolutions = false;
  specs_.canReportIntermediateSolutions = true;
  params().include(optimiser_->params());
  params().include(connect_->params(), "connect");
}

void ConnectThenRRTstar::setProblemDefinition(const ob::ProblemDefinitionPtr& pdef) {
  ob::Planner::setProblemDefinition(pdef);
  connect_->setProblemDefinition(pdef);
  optimiser_->setProblemDefinition(pdef);
}

void ConnectThenRRTstar::setup() {
  ob::Planner::setup();
  // Exact Dubins neighbours (OMPL's default structure re-solves O(n log k) Dubins paths per
  // query); the planar grid comes from NearestNeighborGrid::forThisThread(), as for RRT*.
  optimiser_->setNearestNeighbors<DubinsNearestNeighbors>();
  connect_->setup();
  optimiser_->setup();
}

void ConnectThenRRTstar::clear() {
  ob::Planner::clear();
  connect_->clear();
  optimiser_->clear();
}

ob::PlannerStatus ConnectThenRRTstar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  // The caller's callback sees a decreasing sequence of costs: RRT-Connect's path, then RRT*'s
  // solutions only where they improve on the best so far.
  const ob::ReportIntermediateSolutionFn report = pdef_->getIntermediateSolutionCallback();
  double best = std::numeric_limits<double>::infinity();
  pdef_->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost cost) {
        if (!(cost.value() < best)) return;
        best = cost.value();
        if (report) report(this, states, cost);
      });
  struct Restore {
    ob::ProblemDefinition& pdef;
    const ob::ReportIntermediateSolutionFn& report;
    ~Restore() { pdef.setIntermediateSolutionCallback(report); }
  } restore{*pdef_, report};

  const ob::PlannerStatus first = connect_->solve(ptc);
  if (ptc) return first;
  const ob::PlannerStatus refined = optimiser_->solve(ptc);
  if (first == ob::PlannerStatus::EXACT_SOLUTION || refined == ob::PlannerStatus::EXACT_SOLUTION) {
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  return refined;
}

void ConnectThenRRTstar::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  connect_->getPlannerData(data);
  optimiser_->getPlannerData(data);
}

}  // namespace ezlift::planner
