#include "ezlift/study/plan_comparison.h"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ezlift/io/input_error.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/planner_factory.h"
#include "ezlift/study/child_process.h"

namespace ezlift::study {

using compare::PlanCompareOptions;
using compare::PlanRun;
using compare::PlanRunsSummary;

namespace {

using Json = nlohmann::json;

// The child's answer, one JSON line (child_process.h):
//   {"run": {"solved": b, "length": x, "first_solution_s": x|null, "planning_s": x,
//            "state_checks": n, "motion_checks": n, "piece_checks": n, "has_path": b,
//            "verified": b, "message": "..."}}
//   {"input_error": {"file": "...", "field": "...", "reason": "..."}}   planPath refused the run
// Any other exception ends the child with its message on stderr (exit status 1).
std::string planRunJob(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                       const PlanCompareOptions& options, std::uint32_t seed) {
  try {
    planner::PlanOptions plan_options;
    plan_options.planner = options.planner;
    plan_options.time_budget_s = options.time_s;
    plan_options.iterations = options.iterations;
    plan_options.seed = seed;
    // One search per run: the report compares checkers, and its checks/s is one search's speed
    // (the library default would run one search per CPU for connect-rrtstar and rrtconnect).
    plan_options.threads = 1;
    const planner::PlanResult r = planner::planPath(scenario, checker, plan_options);
    const bool has_path = !r.path.segments.empty();
    bool verified = false;
    std::string message = r.message;
    if (has_path) {
      const geometry::VerificationReport v = geometry::verifyPath(r.path, scenario);
      verified = v.valid;
      if (!v.valid && message.empty()) message = "verification: " + v.problems.front();
    }
    Json run{{"solved", r.solved}, {"length", r.length}, {"planning_s", r.planning_s},
             {"state_checks", r.state_checks}, {"motion_checks", r.motion_checks}, {"piece_checks", r.piece_checks},
             {"has_path", has_path}, {"verified", verified}, {"message", message}};
    run["first_solution_s"] = r.first_solution_s ? Json(*r.first_solution_s) : Json(nullptr);
    return Json{{"run", run}}.dump() + "\n";
  } catch (const InputError& e) {
    return Json{{"input_error", {{"file", e.file()}, {"field", e.field()}, {"reason", e.reason()}}}}.dump() + "\n";
  }
}

// Reads the child's answer back into `run` (throws what the child reported).
void readPlanRunRecord(const std::string& line, PlanRun& run) {
  Json j;
  try {
    j = Json::parse(line);
    if (j.is_object() && j.size() == 1 && j.contains("input_error")) {
      const Json& e = j.at("input_error");
      throw InputError(e.at("file").get<std::string>(), e.at("field").get<std::string>(), e.at("reason").get<std::string>());
    }
    const Json& r = j.at("run");
    run.solved = r.at("solved").get<bool>();
    run.length = r.at("length").get<double>();
    if (!r.at("first_solution_s").is_null()) run.first_solution_s = r.at("first_solution_s").get<double>();
    run.planning_s = r.at("planning_s").get<double>();
    run.state_checks = r.at("state_checks").get<std::uint64_t>();
    run.motion_checks = r.at("motion_checks").get<std::uint64_t>();
    run.piece_checks = r.at("piece_checks").get<std::uint64_t>();
    run.has_path = r.at("has_path").get<bool>();
    run.verified = r.at("verified").get<bool>();
    run.message = r.at("message").get<std::string>();
  } catch (const Json::exception&) {
    throw std::runtime_error("planning run sent a malformed result");
  }
}

PlanRun runIsolated(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                    const PlanCompareOptions& options, std::uint32_t seed) {
  PlanRun run;
  run.seed = seed;
  const ChildResult child = runForkedJob([&] { return planRunJob(scenario, checker, options, seed); });
  if (child.signal != 0) {
    run.message = "the planning process died with signal " + std::to_string(child.signal) +
                  (child.signal == SIGABRT ? " (abort, e.g. an OMPL assertion)" : "");
    return run;
  }
  if (!child.ok()) {
    throw std::runtime_error("planning run failed: " + (child.err.empty() ? child.describe() : child.err));
  }
  readPlanRunRecord(child.out, run);
  if (run.planning_s > 0.0) {
    run.checks_per_s = static_cast<double>(run.state_checks + run.piece_checks) / run.planning_s;
  }
  return run;
}

std::optional<double> median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void validatePlanCompareOptions(const PlanCompareOptions& options) {
  const auto& names = planner::plannerNames();
  if (std::find(names.begin(), names.end(), options.planner) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InputError("<argument>", "--planner", "unknown planner '" + options.planner + "' (known: " + known + ")");
  }
  if (options.runs < 1 || options.runs > 10000) throw InputError("<argument>", "--runs", "must be in [1, 10000]");
  if (!options.iterations && !(std::isfinite(options.time_s) && options.time_s > 0.0 && options.time_s <= 1e6)) {
    throw InputError("<argument>", "--time", "must be a number of seconds in (0, 1e6]");
  }
  if (options.iterations && *options.iterations == 0) {
    throw InputError("<argument>", "--iterations", "must be at least 1");
  }
}

PlanRunsSummary planRuns(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                         const PlanCompareOptions& options, std::optional<double> max_error) {
  validatePlanCompareOptions(options);
  planner::requireFreeEndpoints(scenario, "<scenario>");
  PlanRunsSummary summary;
  summary.checker = checker.name();
  summary.max_error = max_error;
  std::vector<double> lengths, firsts, rates;
  for (int k = 0; k < options.runs; ++k) {
    PlanRun run = runIsolated(scenario, checker, options, options.first_seed + static_cast<std::uint32_t>(k));
    if (run.solved) {
      ++summary.solved;
      lengths.push_back(run.length);
    }
    if (run.has_path && !run.verified) ++summary.verification_failures;
    if (run.first_solution_s) firsts.push_back(*run.first_solution_s);
    rates.push_back(run.checks_per_s);
    summary.runs.push_back(std::move(run));
  }
  summary.median_length = median(lengths);
  summary.median_first_solution_s = median(firsts);
  summary.median_checks_per_s = median(rates).value_or(0.0);
  return summary;
}

}  // namespace ezlift::study
