#include "ezlift/planner/robust_dubins_state_space.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <ompl/base/SpaceInformation.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"

namespace ezlift::planner {

namespace ob = ompl::base;

RobustDubinsStateSpace::RobustDubinsStateSpace(double turn_radius)
    : ob::DubinsStateSpace(turn_radius, /*isSymmetric=*/false) {
  if (!(turn_radius >= geometry::kMinDubinsTurnRadius && turn_radius <= geometry::kMaxDubinsTurnRadius)) {
    throw std::invalid_argument("RobustDubinsStateSpace: turn radius must be in [2.2e-308, 1.1e307] LU");
  }
  setName("RobustDubins" + getName());
}

geometry::LiftedState RobustDubinsStateSpace::toLifted(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

void RobustDubinsStateSpace::fromLifted(const geometry::LiftedState& lifted, ob::State* state) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  const geometry::LiftedState stored = asStored(lifted);
  s->setXY(stored.x, stored.y);
  s->setYaw(stored.psi);
}

geometry::LiftedState RobustDubinsStateSpace::asStored(const geometry::LiftedState& lifted) {
  // OMPL's SO(2) range is [−π, π): wrapToPi gives (−π, π], and π itself is out of bounds
  // (a goal sample with heading π was skipped as "invalid bounds").
  const double yaw = geometry::wrapToPi(lifted.psi);
  return {lifted.x, lifted.y, yaw >= geometry::kPi ? -geometry::kPi : yaw};
}

const RobustDubinsStateSpace& RobustDubinsStateSpace::of(const ob::SpaceInformationPtr& si, const char* user) {
  const auto* space = dynamic_cast<const RobustDubinsStateSpace*>(si->getStateSpace().get());
  if (space == nullptr) throw std::invalid_argument(std::string(user) + " needs a RobustDubinsStateSpace");
  return *space;
}

geometry::DubinsPath RobustDubinsStateSpace::path(const ob::State* from, const ob::State* to) const {
  return geometry::shortestDubinsPath(toLifted(from), toLifted(to), rho_);
}

double RobustDubinsStateSpace::distance(const ob::State* from, const ob::State* to) const {
  return geometry::shortestDubinsDistance(toLifted(from), toLifted(to), rho_);
}

void RobustDubinsStateSpace::interpolate(const ob::State* from, const ob::State* to, double t,
                                         ob::State* state) const {
  if (t <= 0.0) {
    copyState(state, from);
    return;
  }
  if (t >= 1.0) {
    copyState(state, to);  // exact end point
    return;
  }
  const geometry::DubinsPath p = path(from, to);
  fromLifted(p.stateAt(t * p.length()), state);
}

unsigned int RobustDubinsStateSpace::validSegmentCount(const ob::State* from, const ob::State* to) const {
  return ob::StateSpace::validSegmentCount(from, to);  // uses distance(): the Dubins arc length
}

}  // namespace ezlift::planner
