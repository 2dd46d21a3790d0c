#include "ezlift/planner/waypoint_perturbation.h"

#include <stdexcept>
#include <vector>

#include "ezlift/geometry/lifted_state.h"
#include "ezlift/planner/robust_dubins_state_space.h"

namespace ezlift::planner {

namespace ob = ompl::base;

std::size_t perturbWaypoints(const ob::SpaceInformation& si, const ob::OptimizationObjective& objective,
                             ompl::geometric::PathGeometric& path, ompl::RNG& rng, unsigned int rounds, double step_xy,
                             double turn_radius, const ob::PlannerTerminationCondition* ptc) {
  if (!(step_xy > 0.0) || !(turn_radius > 0.0)) {
    throw std::invalid_argument("perturbWaypoints: step_xy and turn_radius must be > 0");
  }
  std::vector<ob::State*>& states = path.getStates();
  if (states.size() < 3) return 0;
  ob::State* candidate = si.allocState();
  std::size_t accepted = 0;
  double step = step_xy;
  for (unsigned int round = 0; round < rounds && !(ptc && (*ptc)()); ++round) {
    std::size_t accepted_now = 0;
    for (std::size_t i = 1; i + 1 < states.size(); ++i) {
      const double now = objective.combineCosts(objective.motionCost(states[i - 1], states[i]),
                                                objective.motionCost(states[i], states[i + 1])).value();
      geometry::LiftedState s = RobustDubinsStateSpace::toLifted(states[i]);
      s.x += rng.gaussian(0.0, step);
      s.y += rng.gaussian(0.0, step);
      s.psi += rng.gaussian(0.0, step / turn_radius);
      RobustDubinsStateSpace::fromLifted(s, candidate);
      const double moved = objective.combineCosts(objective.motionCost(states[i - 1], candidate),
                                                  objective.motionCost(candidate, states[i + 1])).value();
      if (moved < now && si.checkMotion(states[i - 1], candidate) && si.checkMotion(candidate, states[i + 1])) {
        si.copyState(states[i], candidate);
        ++accepted_now;
      }
    }
    accepted += accepted_now;
    if (10 * accepted_now < states.size() - 2) step *= 0.5;
  }
  si.freeState(candidate);
  return accepted;
}

}  // namespace ezlift::planner
