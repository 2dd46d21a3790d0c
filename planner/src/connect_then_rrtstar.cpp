#include "ezlift/planner/connect_then_rrtstar.h"

#include <cstdint>
#include <limits>
#include <vector>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>

#include "dubins_nearest_neighbors.h"

namespace ezlift::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {
/// Termination-condition evaluations in the first round of the alternation (about one
/// extension each).
constexpr std::uint64_t kFirstChunk = 256;
}  // namespace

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

  // Until one of them has a path, the two planners alternate in chunks of termination-condition
  // evaluations that double each round (RRT-Connect first): where RRT-Connect struggles, RRT*
  // still gets half the time, and the first path costs at most about twice the better planner's
  // time. The schedule depends only on the count of evaluations, never on the budget, so a run
  // with budget B passes through the state of a run with budget b < B. Both planners keep their
  // trees between solve() calls.
  std::uint64_t chunk = kFirstChunk;
  while (!pdef_->hasExactSolution() && !ptc) {
    std::uint64_t left = chunk;
    const ob::PlannerTerminationCondition part([&] { return ptc() || left-- == 0; });
    connect_->solve(part);
    if (pdef_->hasExactSolution() || ptc) break;
    left = chunk;
    optimiser_->solve(part);
    chunk *= 2;
  }
  if (!ptc) optimiser_->solve(ptc);
  return pdef_->hasExactSolution() ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::TIMEOUT;
}

void ConnectThenRRTstar::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  connect_->getPlannerData(data);
  optimiser_->getPlannerData(data);
}

}  // namespace ezlift::planner
