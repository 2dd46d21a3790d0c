# ezlift::planner — OMPL integration: robust Dubins state space, validity checking, sound motion
# validation, planners by name, exact goal, verified results, path files. Links geometry and OMPL
# only (the studies that run many plans, with mesh checkers too, are ezlift::study).
ezlift_add_module(planner
  src/robust_dubins_state_space.cpp
  src/zone_validity_checker.cpp
  src/dubins_motion_validator.cpp
  src/dubins_hybrid_astar.cpp
  src/lifted_cost_to_go.cpp
  src/dubins_rrt_connect.cpp
  src/connect_then_rrtstar.cpp
  src/publish_solution.cpp
  src/seeded_informed_rrtstar.cpp
  src/path_shortcut.cpp
  src/waypoint_perturbation.cpp
  src/planner_param_bounds.cpp
  src/planner_kind.cpp
  src/planner_factory.cpp
  src/free_heading_goal.cpp
  src/problem_setup.cpp
  src/ompl_seed.cpp
  src/plan.cpp
  src/plan_portfolio.cpp
  src/plan_steps.cpp
  src/plan_option_names.cpp
  src/locally_seeded_sampler.cpp
  src/run_concurrently.cpp
  src/risk_level.cpp
  src/path_io.cpp
  src/path_record_check.cpp
)
target_link_libraries(ezlift_planner PUBLIC ezlift::geometry ezlift_ompl PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
# Precompiled headers (build speed only; see the top-level CMakeLists.txt); ezlift::compare
# and ezlift::study reuse them.
target_precompile_headers(ezlift_planner PRIVATE
  <algorithm> <cmath> <functional> <limits> <map> <memory> <optional> <set> <sstream>
  <stdexcept> <string> <utility> <vector>
  <Eigen/Core> <nlohmann/json.hpp>
  <ompl/base/OptimizationObjective.h> <ompl/base/Planner.h> <ompl/base/PlannerData.h>
  <ompl/base/ProblemDefinition.h> <ompl/base/SpaceInformation.h>
  <ompl/base/goals/GoalSampleableRegion.h> <ompl/geometric/PathGeometric.h>
  <ompl/util/RandomNumbers.h>)
