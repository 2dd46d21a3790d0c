#include "ezlift/planner/path_shortcut.h"

#include <utility>
#include <vector>

namespace ezlift::planner {

namespace ob = ompl::base;

namespace {
// The termination condition is evaluated before the first motion check and every 16th after it:
// about the motion checks of one RRT* iteration (its rewiring), so an iteration-counted budget
// charges the pass about what the same checks cost RRT*, and a time budget is overrun by at most
// 16 motion checks.
constexpr std::size_t kChecksPerEvaluation = 16;
}  // namespace

std::size_t shortcutPath(const ob::SpaceInformation& si, const ob::OptimizationObjective& objective,
                         ompl::geometric::PathGeometric& path, const ob::PlannerTerminationCondition* ptc) {
  std::vector<ob::State*>& states = path.getStates();
  const std::size_t n = states.size();
  if (n < 3) return 0;
  // cost_to[i]: the path's cost from states[0] to states[i] along its own motions.
  std::vector<double> cost_to(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    cost_to[i] = objective.combineCosts(ob::Cost(cost_to[i - 1]), objective.motionCost(states[i - 1], states[i])).value();
  }
  std::vector<std::size_t> kept{0};
  std::size_t i = 0;
  bool stopped = false;
  std::size_t candidates = 0;  // motion checks asked for so far
  while (i + 1 < n) {
    std::size_t next = i + 1;
    for (std::size_t j = n - 1; j > i + 1 && !stopped; --j) {
      const double along = cost_to[j] - cost_to[i];
      const double direct = objective.motionCost(states[i], states[j]).value();
      if (!(direct < along - 1e-9 * along)) continue;
      if (ptc && candidates++ % kChecksPerEvaluation == 0 && (*ptc)()) {
        stopped = true;
      } else if (si.checkMotion(states[i], states[j])) {
        next = j;
        break;
      }
    }
    kept.push_back(next);
    i = next;
  }
  const std::size_t removed = n - kept.size();
  if (removed == 0) return 0;
  std::vector<ob::State*> out;
  out.reserve(kept.size());
  std::size_t k = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (k < kept.size() && kept[k] == s) {
      out.push_back(states[s]);
      ++k;
    } else {
      si.freeState(states[s]);
    }
  }
  states = std::move(out);
  return removed;
}

}  // namespace ezlift::planner
