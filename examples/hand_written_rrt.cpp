// A hand-written RRT (no OMPL) on ezlift's public API: the robust Dubins solver steers, the
// certified analytic checker validates every straight and helical piece, and the independent
// verifier accepts the result. Solves the default scenario (16 zones, (0, 0, 0) -> (1, 1, 0)).
//
//   usage: example_hand_written_rrt [seed]       exit 0 = solved and verified
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <random>
#include <vector>

#include <ezlift/geometry/analytic_checker.h>
#include <ezlift/geometry/angle.h>
#include <ezlift/geometry/control_path.h>
#include <ezlift/geometry/default_scenario.h>
#include <ezlift/geometry/dubins.h>
#include <ezlift/geometry/path_verifier.h>

namespace geo = ezlift::geometry;

namespace {

struct Node {
  geo::LiftedState state;
  int parent = -1;
  geo::DubinsPath edge;  // parent -> this node, exactly as it was checked
};

// A motion is free when every piece of its Dubins path is (pieces are checked whole, so nothing
// between samples can be missed).
bool motionFree(const geo::DubinsPath& path, const geo::CollisionChecker& checker) {
  for (const geo::MotionPiece& piece : path.pieces()) {
    if (!checker.checkPiece(piece).free) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t seed = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1;
  const geo::Scenario scenario = geo::defaultScenario();
  const geo::AnalyticChecker checker(scenario.zones, scenario.domain);
  const double radius = scenario.vehicle.turn_radius;  // LU
  const geo::LiftedState goal = scenario.goal.state();
  const double step = 0.3;         // LU of Dubins arc per extension
  const double goal_bias = 0.05;   // fraction of samples that are the goal itself
  const int max_iterations = 20000;

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Node> tree{{scenario.start, -1, {}}};
  int reached = -1;  // index of the node that connects to the goal
  geo::DubinsPath final_edge;

  for (int it = 0; it < max_iterations && reached < 0; ++it) {
    // Sample a lifted state (x, y in the domain, psi in [0, 2pi)), sometimes the goal.
    const geo::Domain& d = scenario.domain;
    const geo::LiftedState sample =
        unit(rng) < goal_bias ? goal
                              : geo::LiftedState{d.x_min + unit(rng) * d.width(), d.y_min + unit(rng) * d.height(),
                                                 unit(rng) * geo::kTwoPi};
    // Nearest node by Dubins length (node -> sample: the space is not symmetric).
    int nearest = 0;
    double best = geo::shortestDubinsDistance(tree[0].state, sample, radius);
    for (int i = 1; i < static_cast<int>(tree.size()); ++i) {
      const double len = geo::shortestDubinsDistance(tree[i].state, sample, radius);
      if (len < best) {
        best = len;
        nearest = i;
      }
    }
    // Steer: fly at most `step` along the shortest path, then re-solve to the new state.
    const geo::DubinsPath toward = geo::shortestDubinsPath(tree[nearest].state, sample, radius);
    const geo::LiftedState target = toward.length() <= step ? sample : toward.stateAt(step);
    const geo::DubinsPath edge = geo::shortestDubinsPath(tree[nearest].state, target, radius);
    if (!checker.checkState(target).free || !motionFree(edge, checker)) continue;
    tree.push_back({target, nearest, edge});
    // Try to finish: an exact Dubins connection from the new node to the goal.
    const geo::DubinsPath to_goal = geo::shortestDubinsPath(target, goal, radius);
    if (motionFree(to_goal, checker)) {
      reached = static_cast<int>(tree.size()) - 1;
      final_edge = to_goal;
    }
  }
  if (reached < 0) {
    std::cerr << "hand-written RRT: no path in " << max_iterations << " iterations\n";
    return 3;
  }

  // Collect the edges root -> goal and turn them into a control sequence (L/S/R + arc length).
  std::vector<const geo::DubinsPath*> edges{&final_edge};
  for (int i = reached; tree[i].parent >= 0; i = tree[i].parent) edges.push_back(&tree[i].edge);
  geo::ControlPath path;
  path.start = scenario.start;
  path.turn_radius = radius;
  for (auto e = edges.rbegin(); e != edges.rend(); ++e) path.append((*e)->pieces());

  // The verifier re-integrates the controls and checks dynamics, domain, goal and every zone.
  const geo::VerificationReport report = geo::verifyPath(path, scenario);
  std::cout << "hand-written RRT: " << tree.size() << " nodes, " << path.segments.size()
            << " segments, length " << path.length() << " LU (= " << path.length() / scenario.vehicle.speed
            << " TU), verifier: " << (report.valid ? "valid" : "INVALID") << "\n";
  for (const auto& problem : report.problems) std::cerr << "  " << problem << "\n";
  return report.valid ? 0 : 5;
}
