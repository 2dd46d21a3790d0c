#include "ezlift/planner/path_record_check.h"

#include <cmath>
#include <sstream>
#include <string>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/checker_kind.h"

namespace ezlift::planner {
namespace {

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(9);
  o << v;
  return o.str();
}

}  // namespace

geometry::VerificationReport verifyPathRecord(const PathRecord& record, const geometry::Scenario& scenario,
                                              const geometry::VerificationOptions& options) {
  geometry::VerificationReport fields;
  const auto problem = [&fields](std::string text) {
    fields.valid = false;
    ++fields.problem_count;
    fields.problems.push_back(std::move(text));
  };
  const geometry::ControlPath& path = record.path;
  if (record.status != "solved") problem("status: \"" + record.status + "\", not \"solved\": the file holds no path");

  const double sum = path.length();
  const double length_tolerance = options.position_tolerance + 1e-12 * std::abs(sum);
  if (record.stated_length && !(std::abs(*record.stated_length - sum) <= length_tolerance)) {
    problem("length: " + fmt(*record.stated_length) + " LU, but the segments sum to " + fmt(sum) + " LU");
  }

  if (record.stated_waypoints) {
    const auto& w = *record.stated_waypoints;
    if (w.size() != path.segments.size() + 1) {
      problem("waypoints: " + std::to_string(w.size()) + " states for " + std::to_string(path.segments.size()) +
              " segments (expected one per junction, start and end included: " +
              std::to_string(path.segments.size() + 1) + ")");
    } else {
      geometry::LiftedState at = path.start;
      std::size_t wrong = 0;
      std::string first;
      for (std::size_t i = 0; i < w.size(); ++i) {
        if (i > 0) {
          const auto& seg = path.segments[i - 1];
          at = geometry::MotionPiece{at, seg.turn, seg.length, path.turn_radius}.end();
        }
        const double miss = std::hypot(w[i].x - at.x, w[i].y - at.y);
        const double turn = std::abs(geometry::angleDifference(w[i].psi, at.psi));
        if (!(miss <= options.position_tolerance) || !(turn <= options.heading_tolerance)) {
          if (wrong++ == 0) {
            first = "waypoints[" + std::to_string(i) + "]: (" + fmt(w[i].x) + ", " + fmt(w[i].y) + ", " + fmt(w[i].psi) +
                    ") is not the state the segments reach there, (" + fmt(at.x) + ", " + fmt(at.y) + ", " +
                    fmt(at.psi) + ") (" + fmt(miss) + " LU, " + fmt(turn) + " rad away)";
          }
        }
      }
      if (wrong > 0) problem(first + (wrong > 1 ? " (and " + std::to_string(wrong - 1) + " more waypoints)" : ""));
    }
  }

  if (record.goal_stated) {
    const geometry::Goal& g = scenario.goal;
    const double miss = (record.goal.position - g.position).norm();
    if (!(miss <= options.position_tolerance)) {
      problem("goal: position (" + fmt(record.goal.position.x()) + ", " + fmt(record.goal.position.y()) +
              ") is not the scenario's goal (" + fmt(g.position.x()) + ", " + fmt(g.position.y()) + ")");
    }
    if (record.goal.heading.has_value() != g.heading.has_value()) {
      problem(std::string("goal: heading ") + (record.goal.heading ? fmt(*record.goal.heading) : "null (free)") +
              ", the scenario's is " + (g.heading ? fmt(*g.heading) : "null (free)"));
    } else if (g.heading && !(std::abs(geometry::angleDifference(*record.goal.heading, *g.heading)) <= options.heading_tolerance)) {
      problem("goal: heading " + fmt(*record.goal.heading) + " rad, the scenario's is " + fmt(*g.heading) + " rad");
    }
  }

  if (record.time_budget_s && record.iterations) {
    problem("time_budget_s: a run is bounded by time or by iterations, the file states both");
  }
  if (record.time_budget_s && !(*record.time_budget_s > 0.0 && *record.time_budget_s <= 1e6)) {
    problem("time_budget_s: " + fmt(*record.time_budget_s) + " s is outside plan's (0, 1e6]");
  }
  if (record.iterations && !(*record.iterations >= 1 && *record.iterations <= 10000000)) {
    problem("iterations: " + std::to_string(*record.iterations) + " is outside plan's [1, 1e7]");
  }
  if (record.seed > 0xffffffffull) problem("seed: " + std::to_string(record.seed) + " does not fit 32 bits (plan --seed)");
  if (!record.checker.empty() && !geometry::findCheckerKind(record.checker)) {
    problem("checker: \"" + record.checker + "\" is neither " + geometry::checkerNameList(", ", " nor ", "\""));
  }

  const auto& h = record.cost_history;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const std::string f = "cost_history[" + std::to_string(i) + "]";
    if (!(h[i].time_s >= 0.0)) {
      problem(f + ": time " + fmt(h[i].time_s) + " s is negative");
      break;
    }
    if (i > 0 && h[i].time_s < h[i - 1].time_s) {
      problem(f + ": time " + fmt(h[i].time_s) + " s is before the previous sample's " + fmt(h[i - 1].time_s) + " s");
      break;
    }
    if (!(h[i].length >= 0.0)) {
      problem(f + ": length " + fmt(h[i].length) + " LU is negative");
      break;
    }
  }
  // plan ends the history with the returned path's length (planPath appends it when the
  // planner's last reported cost differs): the last sample is the path.
  if (!h.empty() && !(std::abs(h.back().length - sum) <= length_tolerance)) {
    problem("cost_history[" + std::to_string(h.size() - 1) + "]: the last length " + fmt(h.back().length) +
            " LU is not the path's, " + fmt(sum) + " LU");
  }
  if (record.first_solution_s) {
    if (!(*record.first_solution_s >= 0.0)) {
      problem("first_solution_s: " + fmt(*record.first_solution_s) + " s is negative");
    } else if (!h.empty() && *record.first_solution_s > h.back().time_s) {
      problem("first_solution_s: " + fmt(*record.first_solution_s) + " s is after the last cost sample (" +
              fmt(h.back().time_s) + " s)");
    }
  }

  // The control sequence itself; the field problems come first.
  geometry::VerificationReport report = geometry::verifyPath(path, scenario, options);
  geometry::VerificationReport merged = fields;
  merged.length = report.length;
  merged.valid = fields.valid && report.valid;
  merged.problem_count += report.problem_count;
  for (auto& p : report.problems) merged.problems.push_back(std::move(p));
  if (merged.problems.size() > options.max_problems) merged.problems.resize(options.max_problems);
  return merged;
}

}  // namespace ezlift::planner
