// An OMPL user who keeps their own ompl::geometric::SimpleSetup and planner, and plugs in three
// ezlift pieces: the robust forward Dubins state space, the zone validity checker and the sound
// (piece-by-piece) motion validator. The solution is converted to a control sequence and checked
// by ezlift's independent verifier.
//
//   usage: example_ompl_simple_setup [seconds]   exit 0 = exact solution that passes the verifier
#include <cstdlib>
#include <iostream>
#include <memory>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <ezlift/geometry/analytic_checker.h>
#include <ezlift/geometry/control_path.h>
#include <ezlift/geometry/default_scenario.h>
#include <ezlift/geometry/path_verifier.h>
#include <ezlift/planner/dubins_motion_validator.h>
#include <ezlift/planner/robust_dubins_state_space.h>
#include <ezlift/planner/zone_validity_checker.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace geo = ezlift::geometry;
using ezlift::planner::RobustDubinsStateSpace;

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 1.0;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const geo::Scenario scenario = geo::defaultScenario();
  // Any ezlift::geometry::CollisionChecker works here, e.g. ezlift::meshes::MeshWorld.
  const geo::AnalyticChecker checker(scenario.zones, scenario.domain);

  // 1. ezlift's state space: SE(2) states (x, y in LU, yaw = psi in rad), Dubins distance.
  auto space = std::make_shared<RobustDubinsStateSpace>(scenario.vehicle.turn_radius);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, scenario.domain.x_min);
  bounds.setHigh(0, scenario.domain.x_max);
  bounds.setLow(1, scenario.domain.y_min);
  bounds.setHigh(1, scenario.domain.y_max);
  space->setBounds(bounds);

  // 2. Your SimpleSetup, with ezlift's validity checker and motion validator. The checker must
  //    outlive the setup.
  og::SimpleSetup setup(space);
  const ob::SpaceInformationPtr si = setup.getSpaceInformation();
  setup.setStateValidityChecker(std::make_shared<ezlift::planner::ZoneValidityChecker>(si, checker));
  si->setMotionValidator(std::make_shared<ezlift::planner::DubinsMotionValidator>(si, checker));

  // 3. Your problem and your planner. The goal tolerance is tiny: the goal is a state.
  ob::ScopedState<> start(space), goal(space);
  RobustDubinsStateSpace::fromLifted(scenario.start, start.get());
  RobustDubinsStateSpace::fromLifted(scenario.goal.state(), goal.get());
  setup.setStartAndGoalStates(start, goal, 1e-9);
  setup.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  auto planner = std::make_shared<og::RRTstar>(si);
  planner->setRange(0.3);  // LU
  setup.setPlanner(planner);

  if (setup.solve(seconds) != ob::PlannerStatus::EXACT_SOLUTION) {
    std::cerr << "OMPL example: no exact solution in " << seconds << " s\n";
    return 3;
  }

  // 4. The solution's states, joined by the forward Dubins paths the motion validator checked,
  //    as a control sequence; the verifier re-checks it independently of OMPL.
  const og::PathGeometric& solution = setup.getSolutionPath();
  geo::ControlPath path;
  path.start = scenario.start;
  path.turn_radius = scenario.vehicle.turn_radius;
  for (std::size_t i = 1; i < solution.getStateCount(); ++i) {
    path.append(space->path(solution.getState(i - 1), solution.getState(i)).pieces());
  }
  const geo::VerificationReport report = geo::verifyPath(path, scenario);
  std::cout << "OMPL example: " << solution.getStateCount() << " states, length " << path.length()
            << " LU, verifier: " << (report.valid ? "valid" : "INVALID") << "\n";
  for (const auto& problem : report.problems) std::cerr << "  " << problem << "\n";
  return report.valid ? 0 : 5;
}
