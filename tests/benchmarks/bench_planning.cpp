// Planner benchmark on the paper's scenario distribution (issue: planner). One anytime run per
// (scenario, configuration) at the largest budget; success and best *verified* length at every
// smaller budget are read off the run's improving solutions. Results are appended as JSON lines
// (resumable: finished trials are skipped on restart), then summarised as a table.
//
//   bench_planning [--zones 8,24] [--scenarios 20] [--filter-budget 10] [--out FILE.jsonl]
//                  [--configs rrtstar:analytic,rrtstar:mesh,baseline,...] [--summary-only]
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/meshes/mesh_world.h"
#include "ezlift/planner/plan.h"

using namespace ezlift;
using Json = nlohmann::json;

namespace {

const std::vector<double> kBudgets = {0.1, 0.25, 0.5, 1.0, 2.0, 5.0};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, sep);) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct Config {
  std::string name, planner, checker;
  bool baseline = false;
};

Config parseConfig(const std::string& c) {
  if (c == "baseline") return {"baseline", "rrtstar", "analytic", true};
  const auto parts = split(c, ':');
  return {c, parts.at(0), parts.size() > 1 ? parts[1] : "analytic", false};
}

geometry::Scenario scenarioFor(int zones, int k) {
  geometry::GeneratorOptions g;
  g.zones = zones;
  g.seed = 1000003ull * zones + k;
  return geometry::generateScenario(g);
}

Json runTrial(const geometry::Scenario& s, const Config& c, double budget) {
  std::unique_ptr<geometry::CollisionChecker> checker;
  if (c.checker == "mesh") {
    checker = std::make_unique<meshes::MeshWorld>(s.zones, s.domain);
  } else {
    checker = std::make_unique<geometry::AnalyticChecker>(s.zones, s.domain);
  }
  planner::PlanOptions o;
  o.planner = c.planner;
  o.time_budget_s = budget;
  o.keep_intermediate_paths = true;
  if (c.baseline) o.motion_validation = planner::MotionValidation::kDiscrete;
  const planner::PlanResult r = planner::planPath(s, *checker, o);
  Json j;
  j["solved"] = r.solved;
  j["length"] = r.solved ? Json(r.length) : Json(nullptr);
  j["first_solution_s"] = r.first_solution_s ? Json(*r.first_solution_s) : Json(nullptr);
  j["checks"] = r.state_checks + r.motion_checks;
  j["checks_per_s"] = (r.state_checks + r.motion_checks) / std::max(r.planning_s, 1e-9);
  j["rejected"] = !r.solved && !r.message.empty() && r.message.find("no exact solution") == std::string::npos;
  // Best verified length by each budget, from the improving solutions.
  Json by = Json::object();
  for (double b : kBudgets) {
    if (b > budget + 1e-12) continue;
    double best = INFINITY;
    for (std::size_t i = 0; i < r.cost_history.size() && i < r.intermediate_paths.size(); ++i) {
      if (r.cost_history[i].time_s > b) continue;
      if (geometry::verifyPath(r.intermediate_paths[i], s).valid) best = std::min(best, r.intermediate_paths[i].length());
    }
    if (r.solved && r.planning_s <= b + 1e-3) best = std::min(best, r.length);
    std::ostringstream key;
    key << b;
    by[key.str()] = std::isfinite(best) ? Json(best) : Json(nullptr);
  }
  j["budgets"] = by;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> zone_counts = {8, 24};
  int scenarios = 20;
  double filter_budget = 10.0;
  std::string out = "bench_planning.jsonl";
  std::vector<std::string> configs = {"rrtstar:analytic", "rrtstar:mesh", "baseline", "informed-rrtstar:analytic",
                                      "bitstar:analytic", "rrtconnect:analytic"};
  bool summary_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--zones") { zone_counts.clear(); for (auto& z : split(next(), ',')) zone_counts.push_back(std::stoi(z)); }
    else if (a == "--scenarios") scenarios = std::stoi(next());
    else if (a == "--filter-budget") filter_budget = std::stod(next());
    else if (a == "--out") out = next();
    else if (a == "--configs") configs = split(next(), ',');
    else if (a == "--summary-only") summary_only = true;
    else { std::cerr << "bench_planning: unknown argument " << a << "\n"; return 2; }
  }
  const double max_budget = kBudgets.back();

  // Resume: read finished trials.
  std::map<std::string, Json> done;
  {
    std::ifstream in(out);
    for (std::string line; std::getline(in, line);) {
      try {
        Json j = Json::parse(line);
        done[j.at("key").get<std::string>()] = j;
      } catch (...) {
        // truncated last line of a killed run: redone
      }
    }
  }
  std::ofstream log(out, std::ios::app);
  const auto record = [&](const std::string& key, Json j) {
    j["key"] = key;
    log << j.dump() << "\n" << std::flush;
    done[key] = j;
  };

  if (!summary_only) {
    for (int n : zone_counts) {
      for (int k = 0; k < scenarios; ++k) {
        const geometry::Scenario s = scenarioFor(n, k);
        const std::string fkey = "filter/" + std::to_string(n) + "/" + std::to_string(k);
        if (!done.count(fkey)) {
          Json f = runTrial(s, parseConfig("rrtstar:analytic"), filter_budget);
          record(fkey, f);
        }
        if (!done[fkey]["solved"].get<bool>()) continue;  // infeasible at the filter budget: recorded, not planned
        for (const auto& c : configs) {
          const std::string key = "trial/" + std::to_string(n) + "/" + std::to_string(k) + "/" + c;
          if (done.count(key)) continue;
          Json t = runTrial(s, parseConfig(c), max_budget);
          t["zones"] = n;
          t["scenario"] = k;
          t["config"] = c;
          t["reference_length"] = done[fkey]["length"];
          record(key, t);
          std::cerr << key << ": " << (t["solved"].get<bool>() ? "solved " + std::to_string(t["length"].get<double>()) : "no solution") << "\n";
        }
      }
    }
  }

  // Summary table.
  std::cout << std::fixed << std::setprecision(3);
  for (int n : zone_counts) {
    int feasible = 0, infeasible = 0;
    for (int k = 0; k < scenarios; ++k) {
      const auto it = done.find("filter/" + std::to_string(n) + "/" + std::to_string(k));
      if (it == done.end()) continue;
      (it->second["solved"].get<bool>() ? feasible : infeasible)++;
    }
    std::cout << "\nN = " << n << ": " << feasible << " feasible scenarios (" << infeasible
              << " not solved by rrtstar:analytic in " << filter_budget << " s)\n";
    std::cout << std::left << std::setw(28) << "config";
    for (double b : kBudgets) std::cout << std::setw(16) << ("succ/len@" + std::to_string(b).substr(0, 4));
    std::cout << std::setw(12) << "first_s" << std::setw(12) << "checks/s" << std::setw(10) << "rejected" << "\n";
    for (const auto& c : configs) {
      std::vector<int> succ(kBudgets.size(), 0);
      std::vector<double> len(kBudgets.size(), 0.0);
      int trials = 0, rejected = 0;
      double first = 0, cps = 0;
      int firsts = 0;
      for (int k = 0; k < scenarios; ++k) {
        const auto it = done.find("trial/" + std::to_string(n) + "/" + std::to_string(k) + "/" + c);
        if (it == done.end()) continue;
        const Json& t = it->second;
        ++trials;
        rejected += t.value("rejected", false);
        cps += t["checks_per_s"].get<double>();
        if (!t["first_solution_s"].is_null()) { first += t["first_solution_s"].get<double>(); ++firsts; }
        for (std::size_t b = 0; b < kBudgets.size(); ++b) {
          std::ostringstream key;
          key << kBudgets[b];
          const Json& v = t["budgets"][key.str()];
          if (!v.is_null()) { ++succ[b]; len[b] += v.get<double>(); }
        }
      }
      if (trials == 0) continue;
      std::cout << std::left << std::setw(28) << c;
      for (std::size_t b = 0; b < kBudgets.size(); ++b) {
        std::ostringstream cell;
        cell << std::fixed << std::setprecision(1) << 100.0 * succ[b] / trials << "%/" << std::setprecision(3)
             << (succ[b] ? len[b] / succ[b] : NAN);
        std::cout << std::setw(16) << cell.str();
      }
      std::cout << std::setw(12) << (firsts ? first / firsts : NAN) << std::setw(12) << std::setprecision(0) << cps / trials
                << std::setw(10) << rejected << std::setprecision(3) << "\n";
    }
  }
  return 0;
}
