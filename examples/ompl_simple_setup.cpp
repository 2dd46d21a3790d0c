// An OMPL user who keeps their own planner and plugs it into ezlift's problem setup
// (ezlift::planner::ProblemSetup, in the style of OMPL's SimpleSetup): the robust forward Dubins
// state space, the zone validity checker, the sound (piece-by-piece) motion validator and the
// exact goal, built from a scenario and a collision checker. The solution is converted to a
// control sequence and checked by ezlift's independent verifier.
//
//   usage: example_ompl_simple_setup [seconds]   exit 0 = exact solution that passes the verifier
#include <cstdlib>
#include <iostream>
#include <memory>

#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <ezlift/geometry/analytic_checker.h>
#include <ezlift/geometry/control_path.h>
#include <ezlift/geometry/default_scenario.h>
#include <ezlift/geometry/path_verifier.h>
#include <ezlift/planner/problem_setup.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace geo = ezlift::geometry;

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 1.0;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const geo::Scenario scenario = geo::defaultScenario();
  // Any ezlift::geometry::CollisionChecker works here, e.g. ezlift::meshes::MeshWorld. The
  // checker must outlive the setup.
  const geo::AnalyticChecker checker(scenario.zones, scenario.domain);

  // 1. ezlift's problem: SE(2) states (x, y in LU, yaw = psi in rad) over the scenario's domain,
  //    Dubins distance, ezlift's validity checker and motion validator, the start and the exact
  //    goal (a state, tolerance 1e-9), path length as the objective.
  ezlift::planner::ProblemSetup setup(scenario, checker);

  // 2. Your planner on it (setup.makePlanner("rrtstar") would give ezlift's configuration of it).
  auto planner = std::make_shared<og::RRTstar>(setup.spaceInformation());
  planner->setRange(0.3);  // LU
  planner->setProblemDefinition(setup.problemDefinition());
  planner->setup();
  const ob::ProblemDefinitionPtr& pdef = setup.problemDefinition();
  if (planner->ob::Planner::solve(seconds) != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    std::cerr << "OMPL example: no exact solution in " << seconds << " s\n";
    return 3;
  }

  // 3. The solution's states, joined by the forward Dubins paths the motion validator checked,
  //    as a control sequence; the verifier re-checks it independently of OMPL.
  const auto& solution = *pdef->getSolutionPath()->as<og::PathGeometric>();
  geo::ControlPath path;
  path.start = scenario.start;
  path.turn_radius = scenario.vehicle.turn_radius;
  for (std::size_t i = 1; i < solution.getStateCount(); ++i) {
    path.append(setup.stateSpace()->path(solution.getState(i - 1), solution.getState(i)).pieces());
  }
  const geo::VerificationReport report = geo::verifyPath(path, scenario);
  std::cout << "OMPL example: " << solution.getStateCount() << " states, length " << path.length()
            << " LU, " << setup.counters().motions.load() << " motion checks, verifier: "
            << (report.valid ? "valid" : "INVALID") << "\n";
  for (const auto& problem : report.problems) std::cerr << "  " << problem << "\n";
  return report.valid ? 0 : 5;
}
