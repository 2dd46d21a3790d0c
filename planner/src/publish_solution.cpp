#include "publish_solution.h"

#include <vector>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>

namespace ezlift::planner {

namespace ob = ompl::base;

void publishSolution(const ob::Planner& planner, ob::ProblemDefinition& pdef,
                     const std::shared_ptr<ompl::geometric::PathGeometric>& path) {
  const ob::OptimizationObjectivePtr& objective = pdef.getOptimizationObjective();
  const ob::Cost cost = objective ? path->cost(objective) : ob::Cost(path->length());
  if (const auto& report = pdef.getIntermediateSolutionCallback()) {
    report(&planner, std::vector<const ob::State*>(path->getStates().begin(), path->getStates().end()), cost);
  }
  ob::PlannerSolution solution(path);
  solution.setPlannerName(planner.getName());
  if (objective) solution.setOptimized(objective, cost, objective->isSatisfied(cost));
  pdef.addSolutionPath(solution);
}

}  // namespace ezlift::planner
