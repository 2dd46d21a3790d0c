#include "ezlift/geometry/path_verifier.h"

#include <cmath>
#include <sstream>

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
  const auto problem = [&report](std::string text) {
    report.valid = false;
    report.problems.push_back(std::move(text));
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
  double s_offset = 0.0;
  const auto pieces = path.pieces();
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const MotionPiece& p = pieces[i];
    const double exit = firstDomainExitArcLength(p, domain, 0.0);
    if (exit >= 0.0) {
      problem("segment " + std::to_string(i) + " (" + turnLetter(p.turn) + ") leaves the domain at s = " +
              fmt(s_offset + exit) + " LU");
    }
    for (std::size_t z = 0; z < scenario.zones.size(); ++z) {
      const double hit = firstThreatArcLength(p, scenario.zones[z], options.check);
      if (hit >= 0.0) {
        const LiftedState at = p.stateAt(hit);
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
