// Planning at scale (issue 19's scaling goal): time to a first path and the length at the
// budget for N zones (the paper's placement, r_max 0.15) in a square domain scaled to keep
// N = 24's zone density (side √(N/24)) or a third of it (side √(3N/24)), with the analytic and
// the mesh checker, and one or more thread counts (PlanOptions::threads), connect-rrtstar.
// Start (0, 0, 0), goal (side, side, 0). Each row: scenarios solved, first-path median and
// slowest, mean length, the checker's build time and the slowest plan's wall time (a budget
// overrun shows there); the first-path ratio to N = 24's row of the same density, checker and
// threads is the goal's "within 10×".
//   build/bin/bench_planning_scale [--sizes 24,100,400,1000,4000] [--seeds 5] [--time 1]
//                                  [--threads 1,2] [--densities 1,3] [--checkers analytic,mesh]
// Prints a Markdown table on stdout, one line per plan on stderr. Not a test: run by hand on a
// quiet machine (docs/benchmarks.md, "Planning at scale").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <ompl/util/Console.h>

#include "ezlift/geometry/checker_kind.h"
#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/meshes/checker_factory.h"
#include "ezlift/planner/plan.h"

using namespace ezlift;

namespace {

std::vector<double> numberList(const std::string& text, const char* option) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v) || v <= 0) {
      throw std::invalid_argument(std::string(option) + ": '" + item + "' is not a number > 0");
    }
    out.push_back(v);
  }
  if (out.empty()) throw std::invalid_argument(std::string(option) + ": empty list");
  return out;
}

std::vector<std::string> wordList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Row {
  int solved = 0, runs = 0;
  std::vector<double> first_ms, length;
  double build_s = 0, wall_max_s = 0;  // wall_max_s: the slowest planPath call, budget overruns included
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> sizes{24, 100, 400, 1000, 4000}, threads{1, 2}, densities{1, 3};
  std::vector<std::string> checkers{"analytic", "mesh"};
  int seeds = 5;
  double time_s = 1.0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument(a + ": needs a value");
      const std::string v = argv[++i];
      if (a == "--sizes") sizes = numberList(v, "--sizes");
      else if (a == "--threads") threads = numberList(v, "--threads");
      else if (a == "--densities") densities = numberList(v, "--densities");
      else if (a == "--checkers") checkers = wordList(v);
      else if (a == "--seeds") seeds = static_cast<int>(numberList(v, "--seeds").front());
      else if (a == "--time") time_s = numberList(v, "--time").front();
      else throw std::invalid_argument("unknown option " + a);
    }
    for (const auto& c : checkers) geometry::parseCheckerKind(c);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_planning_scale: %s\n", e.what());
    return 2;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);

  // (density divisor, checker, threads, N) -> row
  std::map<std::tuple<double, std::string, int, int>, Row> rows;
  for (const double density : densities) {
    for (const double n_real : sizes) {
      const int n = static_cast<int>(n_real);
      const double side = std::max(1.0, std::sqrt(density * n / 24.0));
      for (int seed = 1; seed <= seeds; ++seed) {
        geometry::GeneratorOptions gen;
        gen.zones = n;
        gen.seed = static_cast<std::uint64_t>(seed);
        gen.domain = geometry::Domain{0, side, 0, side};
        gen.goal.position = {side, side};
        gen.goal.heading = 0.0;
        const geometry::Scenario scenario = geometry::generateScenario(gen);
        for (const std::string& checker_name : checkers) {
          const auto t0 = std::chrono::steady_clock::now();
          const auto checker = meshes::makeChecker(geometry::parseCheckerKind(checker_name), scenario.zones,
                                                   scenario.domain, meshes::MeshWorldOptions{}, "<generated>");
          const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          for (const double k : threads) {
            planner::PlanOptions opt;
            opt.planner = "connect-rrtstar";
            opt.time_budget_s = time_s;
            opt.threads = static_cast<unsigned int>(k);
            const auto p0 = std::chrono::steady_clock::now();
            const planner::PlanResult r = planner::planPath(scenario, *checker, opt);
            const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - p0).count();
            Row& row = rows[{density, checker_name, static_cast<int>(k), n}];
            ++row.runs;
            row.build_s = std::max(row.build_s, build_s);
            row.wall_max_s = std::max(row.wall_max_s, wall_s);
            if (r.solved) {
              ++row.solved;
              row.first_ms.push_back(1e3 * r.first_solution_s.value_or(r.planning_s));
              row.length.push_back(r.length);
            }
            std::fprintf(stderr, "N=%d side=%.2f seed=%d %s threads=%d: %s first %.1f ms length %.4f wall %.2f s\n", n, side, seed,
                         checker_name.c_str(), static_cast<int>(k), r.solved ? "solved" : "unsolved",
                         r.solved ? 1e3 * r.first_solution_s.value_or(r.planning_s) : NAN, r.solved ? r.length : NAN, wall_s);
          }
        }
      }
    }
  }
  std::printf("| density | checker | threads | N | side | solved | first path median / max (ms) | ratio to N = 24 | "
              "mean length at %.3g s | checker build (s) | slowest plan, wall (s) |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n",
              time_s);
  for (const auto& [key, row] : rows) {
    const auto& [density, checker_name, k, n] = key;
    const auto base = rows.find({density, checker_name, k, 24});
    const double m = median(row.first_ms);
    const double ratio = base != rows.end() && !base->second.first_ms.empty() ? m / median(base->second.first_ms) : NAN;
    double mean = 0;
    for (double l : row.length) mean += l / row.length.size();
    std::printf("| 1/%g | %s | %d | %d | %.2f | %d / %d | %.1f / %.1f | %.2f | %.4f | %.3f | %.2f |\n", density,
                checker_name.c_str(), k, n, std::max(1.0, std::sqrt(density * n / 24.0)), row.solved, row.runs, m,
                row.first_ms.empty() ? NAN : *std::max_element(row.first_ms.begin(), row.first_ms.end()), ratio,
                row.length.empty() ? NAN : mean, row.build_s, row.wall_max_s);
  }
  return 0;
}
