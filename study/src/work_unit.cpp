// Work units of a Monte Carlo study, their text form, and the executors that run them
// (monte_carlo_study.h).
#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ezlift/io/input_error.h"
#include "ezlift/study/child_process.h"
#include "ezlift/study/monte_carlo_records.h"
#include "ezlift/study/monte_carlo_study.h"

namespace ezlift::study {
namespace {

std::string sequence(const std::vector<std::size_t>& v) {
  if (v.empty()) return "all";
  std::string s;
  for (std::size_t i : v) s += (s.empty() ? "" : ",") + std::to_string(i);
  return s;
}

std::string lastLine(const std::string& text) {
  std::string t = text;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  const auto nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

}  // namespace

std::string workUnitToString(const WorkUnit& u) {
  if (u.kind == WorkUnit::Kind::kFilter) return "filter " + std::to_string(u.zones) + " " + std::to_string(u.scenario);
  return "trial " + std::to_string(u.zones) + " " + std::to_string(u.scenario) + " " + u.planner + " " + u.checker + " " +
         sequence(u.budget_indices) + (u.threads == 1 ? "" : " t" + std::to_string(u.threads));
}

WorkUnit workUnitFromString(const std::string& text) {
  std::istringstream in(text);
  std::string kind;
  WorkUnit u;
  const auto bad = [&]() { return InputError("<argument>", "work unit", "malformed: '" + text + "'"); };
  if (!(in >> kind)) throw bad();
  if (kind == "filter") {
    u.kind = WorkUnit::Kind::kFilter;
    if (!(in >> u.zones >> u.scenario)) throw bad();
  } else if (kind == "trial") {
    u.kind = WorkUnit::Kind::kTrial;
    std::string budgets;
    if (!(in >> u.zones >> u.scenario >> u.planner >> u.checker >> budgets)) throw bad();
    if (budgets != "all") {
      std::stringstream b(budgets);
      for (std::string item; std::getline(b, item, ',');) {
        if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos || item.size() > 6) throw bad();
        u.budget_indices.push_back(static_cast<std::size_t>(std::stoul(item)));
      }
    }
    std::string threads;
    if (in >> threads) {
      const std::string digits = threads.size() > 1 && threads[0] == 't' ? threads.substr(1) : "";
      if (digits.empty() || digits.size() > 4 || digits.find_first_not_of("0123456789") != std::string::npos) throw bad();
      u.threads = static_cast<unsigned int>(std::stoul(digits));
      if (u.threads < 2) throw bad();
    }
  } else {
    throw bad();
  }
  std::string rest;
  if (in >> rest) throw bad();
  return u;
}

std::string runWorkUnit(const MonteCarloProtocol& protocol, const WorkUnit& u) {
  if (u.zones < 0 || u.scenario < 0 || u.scenario >= protocol.scenarios ||
      std::find(protocol.zones.begin(), protocol.zones.end(), u.zones) == protocol.zones.end()) {
    throw InputError("<argument>", "work unit", "scenario " + filterKeyString(u.zones, u.scenario) + " is not in the protocol");
  }
  if (u.kind == WorkUnit::Kind::kFilter) return filterToJsonLine(runFilter(protocol, scenarioRef(protocol, u.zones, u.scenario)));
  for (std::size_t i : u.budget_indices) {
    if (i >= protocol.budgets.size()) throw InputError("<argument>", "work unit", "budget index out of range");
  }
  if (std::find(protocol.planners.begin(), protocol.planners.end(), u.planner) == protocol.planners.end() ||
      std::find(protocol.checkers.begin(), protocol.checkers.end(), u.checker) == protocol.checkers.end() ||
      std::find(protocol.threads.begin(), protocol.threads.end(), u.threads) == protocol.threads.end()) {
    throw InputError("<argument>", "work unit", "planner, checker or thread count not in the protocol");
  }
  return trialToJsonLine(runTrial(protocol, {u.zones, u.scenario, u.planner, u.checker, u.threads}, u.budget_indices));
}

WorkExecutor childProcessExecutor(const std::string& program, const std::vector<std::string>& prefix_args) {
  return [program, prefix_args](const WorkUnit& unit) {
    std::vector<std::string> argv = {program};
    argv.insert(argv.end(), prefix_args.begin(), prefix_args.end());
    argv.push_back(workUnitToString(unit));
    const ChildResult r = runChildProcess(argv);
    if (!r.ok()) {
      const std::string why = lastLine(r.err);
      throw std::runtime_error("the process of '" + workUnitToString(unit) + "' failed: " + r.describe() +
                               (why.empty() ? "" : ": " + why));
    }
    return lastLine(r.out);
  };
}

WorkExecutor inProcessExecutor(const MonteCarloProtocol& protocol) {
  return [protocol](const WorkUnit& unit) { return runWorkUnit(protocol, unit); };
}

}  // namespace ezlift::study
