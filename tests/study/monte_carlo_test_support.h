#pragma once
// What the files of the test_monte_carlo program share (tests/CMakeLists.txt): a small
// protocol, temporary directories and files, and records its checks accept.
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "ezlift/study/monte_carlo_protocol.h"
#include "ezlift/study/monte_carlo_trial.h"
#include "study/study_records.h"

namespace ezlift::study_test {

/// N in {4, 8}, 3 scenarios each, iteration budgets 100 and 300, rrtstar and rrtstar+discrete on
/// the analytic checker, the reference run rrtstar at 1000 iterations (the paper's feasibility).
inline study::MonteCarloProtocol smallProtocol() {
  using namespace ezlift::study;
  MonteCarloProtocol p;
  p.zones = {4, 8};
  p.scenarios = 3;
  p.unit = BudgetUnit::kIterations;
  p.budgets = parseBudgets("100,300", p.unit);
  p.planners = {"rrtstar", "rrtstar+discrete"};
  p.checkers = {"analytic"};
  p.filter_budget = {"1000", 1000};
  p.filter_planner = "rrtstar";
  p.feasibility = Feasibility::kReference;  // the paper's protocol; AnySolved... tests the other
  return p;
}

/// A fresh (removed) path under the test's temporary directory, unique to this process.
inline std::string tempDir(const std::string& name) {
  std::string d = std::string(::testing::TempDir()) + "/ezlift_mc_" + name + "_" + std::to_string(::getpid());
  std::system(("rm -rf '" + d + "'").c_str());
  return d;
}

inline void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Scenario k's reference verdict under p (length 1.48 LU when feasible, 0.01 s of planning).
inline study::FilterRecord validFilter(const study::MonteCarloProtocol& p, int zones, int k, bool feasible) {
  return filterRecord(p, zones, k, feasible, feasible ? std::optional<double>(1.48) : std::nullopt, 0.01);
}

/// The trial of `planner` on scenario k under smallProtocol()'s budgets: solved at both when
/// feasible, else the infeasible record the study writes.
inline study::TrialRecord validTrial(const study::MonteCarloProtocol& p, int zones, int k, const std::string& planner,
                                     bool feasible) {
  using namespace ezlift::study;
  TrialRecord t = infeasibleTrial(p, {zones, k, planner, "analytic"});
  if (feasible) {
    t.feasible = t.planned = true;
    t.budgets = {{"100", {true, 1.52}}, {"300", {true, 1.49}}};
    t.first_solution_s = 0.001;
    t.verified = true;
    t.runs = 1;
    t.planning_s = 0.02;
    t.message.clear();
  }
  return t;
}

}  // namespace ezlift::study_test
