#include "ezlift/study/plan_comparison.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "ezlift/geometry/input_error.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/termination_cleanup.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/planner_factory.h"

namespace ezlift::study {

using compare::PlanCompareOptions;
using compare::PlanRun;
using compare::PlanRunsSummary;

namespace {

// Child → parent message: one line of fields separated by tabs.
//   "R" solved length first_solution(−1: none) planning_s states motions pieces has_path verified message
//   "E" file field reason      (an InputError)
//   "X" what                   (any other exception)
std::string clean(std::string s) {
  for (char& c : s) {
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

std::string runChild(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                     const PlanCompareOptions& options, std::uint32_t seed) {
  std::ostringstream out;
  out.precision(17);
  try {
    planner::PlanOptions plan_options;
    plan_options.planner = options.planner;
    plan_options.time_budget_s = options.time_s;
    plan_options.iterations = options.iterations;
    plan_options.seed = seed;
    const planner::PlanResult r = planner::planPath(scenario, checker, plan_options);
    const bool has_path = !r.path.segments.empty();
    bool verified = false;
    std::string message = r.message;
    if (has_path) {
      const geometry::VerificationReport v = geometry::verifyPath(r.path, scenario);
      verified = v.valid;
      if (!v.valid && message.empty()) message = "verification: " + v.problems.front();
    }
    out << "R\t" << r.solved << '\t' << r.length << '\t' << r.first_solution_s.value_or(-1.0) << '\t' << r.planning_s
        << '\t' << r.state_checks << '\t' << r.motion_checks << '\t' << r.piece_checks << '\t' << has_path << '\t'
        << verified << '\t' << clean(message);
  } catch (const InputError& e) {
    out << "E\t" << clean(e.file()) << '\t' << clean(e.field()) << '\t' << clean(e.reason());
  } catch (const std::exception& e) {
    out << "X\t" << clean(e.what());
  }
  return out.str();
}

std::vector<std::string> splitTabs(const std::string& s) {
  std::vector<std::string> parts;
  std::size_t a = 0;
  while (true) {
    const std::size_t b = s.find('\t', a);
    parts.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return parts;
}

PlanRun runIsolated(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                    const PlanCompareOptions& options, std::uint32_t seed) {
  PlanRun run;
  run.seed = seed;
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  // The child dies with this process (PR_SET_PDEATHSIG, also after kill -9) and is terminated
  // when this process gets SIGTERM/SIGINT/SIGHUP (geometry/termination_cleanup.h).
  const pid_t pid = geometry::forkChildProcess();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    close(fds[0]);
    const std::string msg = runChild(scenario, checker, options, seed);
    std::size_t done = 0;
    while (done < msg.size()) {
      const ssize_t w = write(fds[1], msg.data() + done, msg.size() - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string msg;
  char buffer[4096];
  while (true) {
    const ssize_t r = read(fds[0], buffer, sizeof buffer);
    if (r > 0) {
      msg.append(buffer, static_cast<std::size_t>(r));
    } else if (r < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  close(fds[0]);
  const int status = geometry::waitChildProcess(pid);
  if (status < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  if (WIFSIGNALED(status)) {
    run.message = "the planning process died with signal " + std::to_string(WTERMSIG(status)) +
                  (WTERMSIG(status) == SIGABRT ? " (abort, e.g. an OMPL assertion)" : "");
    return run;
  }
  const std::vector<std::string> f = splitTabs(msg);
  if (f.size() == 4 && f[0] == "E") throw InputError(f[1], f[2], f[3]);
  if (f.size() == 2 && f[0] == "X") throw std::runtime_error("planning run failed: " + f[1]);
  if (f.size() != 11 || f[0] != "R") throw std::runtime_error("planning run sent a malformed result");
  run.solved = f[1] == "1";
  run.length = std::stod(f[2]);
  const double first = std::stod(f[3]);
  if (first >= 0.0) run.first_solution_s = first;
  run.planning_s = std::stod(f[4]);
  run.state_checks = std::stoull(f[5]);
  run.motion_checks = std::stoull(f[6]);
  run.piece_checks = std::stoull(f[7]);
  run.has_path = f[8] == "1";
  run.verified = f[9] == "1";
  run.message = f[10];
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
