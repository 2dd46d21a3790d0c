#include "ezlift/geometry/path_verifier.h"

#include <cmath>
#include <sstream>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"

namespace ezlift::geometry {
namespace {

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(9);
  o << v;
  return o.str();
}

std::string stateText(const LiftedState& s) {
  return "(" + fmt(s.x) + ", " + fmt(s.y) + ", " + fmt(s.psi) + ")";
}

}  // namespace

VerificationReport verifyPath(const ControlPath& path, const Scenario& scenario,
                              const VerificationOptions& options) {
  VerificationReport report;
  const auto problem = [&report, &options](std::string text) {
    report.valid = false;
    ++report.problem_count;
    if (report.problems.size() < options.max_problems) report.problems.push_back(std::move(text));
  };
  if (!isFinite(path.start)) problem("start state is not finite");
  if (!(std::isfinite(path.turn_radius) && path.turn_radius > 0.0)) {
    problem("turn radius " + fmt(path.turn_radius) + " is not a positive number");
    return report;
  }
  if (path.turn_radius < scenario.vehicle.turn_radius * (1.0 - 1e-12)) {
    problem("turn radius " + fmt(path.turn_radius) + " is below the vehicle's " +
            fmt(scenario.vehicle.turn_radius) + " (turn rate above the limit)");
  }
  for (std::size_t i = 0; i < path.segments.size(); ++i) {
    const double l = path.segments[i].length;
    if (!std::isfinite(l) || l < 0.0) problem("segment " + std::to_string(i) + " has invalid length " + fmt(l));
  }
  if (!report.valid) return report;
  report.length = path.length();

  const LiftedState& s0 = scenario.start;
  if (std::hypot(path.start.x - s0.x, path.start.y - s0.y) > options.position_tolerance ||
      std::abs(angleDifference(path.start.psi, s0.psi)) > options.heading_tolerance) {
    problem("path starts at " + stateText(path.start) + ", not at the scenario start " + stateText(s0));
  }
  const LiftedState end = path.end();
  const double miss = std::hypot(end.x - scenario.goal.position.x(), end.y - scenario.goal.position.y());
  if (miss > options.position_tolerance) {
    problem("path ends at " + stateText(end) + ", " + fmt(miss) + " LU from the goal position");
  }
  if (scenario.goal.heading &&
      std::abs(angleDifference(end.psi, *scenario.goal.heading)) > options.heading_tolerance) {
    problem("path ends with heading " + fmt(wrapToTwoPi(end.psi)) + " rad, goal heading is " +
            fmt(*scenario.goal.heading));
  }

  Domain domain = scenario.domain;
  domain.x_min -= options.domain_tolerance;
  domain.x_max += options.domain_tolerance;
  domain.y_min -= options.domain_tolerance;
  domain.y_max += options.domain_tolerance;
  // The broadphase: only zones near a piece are checked. A zone threatens a point only inside
  // its conservative disc, and the certified check reports a hit only within its tolerance of
  // that disc (G ≤ tolerance·ρ_max needs d − ρ_max ≤ tolerance there), so the margin below keeps
  // the answers identical to checking every zone.
  const AnalyticChecker grid(scenario.zones, scenario.domain, options.check);
  const double margin = 2.0 * options.check.tolerance + 1e-12;
  double s_offset = 0.0;
  const auto pieces = path.pieces();
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const MotionPiece& p = pieces[i];
    const double exit = firstDomainExitArcLength(p, domain, 0.0);
    MotionPiece inside = p;  // the zones are checked up to where the piece leaves the domain
    if (exit >= 0.0) {
      problem("segment " + std::to_string(i) + " (" + turnLetter(p.turn) + ") leaves the domain at s = " +
              fmt(s_offset + exit) + " LU");
      inside.length = exit;
    }
    for (int z : grid.zonesNearPiece(inside, margin)) {
      const double hit = firstThreatArcLength(inside, scenario.zones[z], options.check);
      if (hit >= 0.0) {
        if (report.problems.size() >= options.max_problems) {  // counted, not listed: no text to build
          report.valid = false;
          ++report.problem_count;
          continue;
        }
        const LiftedState at = inside.stateAt(hit);
        problem("segment " + std::to_string(i) + " (" + turnLetter(p.turn) + ") enters zone " +
                std::to_string(z) + " at s = " + fmt(s_offset + hit) + " LU, state " + stateText(at) +
                " (g = " + fmt(scenario.zones[z].constraint(at)) + ")");
      }
    }
    s_offset += p.length;
  }
  return report;
}

}  // namespace ezlift::geometry
