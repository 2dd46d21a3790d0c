#include "ezlift/study/monte_carlo_summary.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace ezlift::study {

namespace {

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

std::string seconds3(double v) { return std::isfinite(v) ? fixed(v, 3) + " s" : std::string("inf"); }

std::string csvNumber(const std::optional<double>& v) {
  if (!v) return "";
  std::ostringstream o;
  o << std::setprecision(10) << *v;
  return o.str();
}

std::string logNumber(const std::optional<double>& v) {
  if (!v) return "nan";
  std::ostringstream o;
  o << std::setprecision(10) << *v;
  return o.str();
}

std::vector<Budget> budgetsByValue(const MonteCarloProtocol& p) {
  std::vector<Budget> b = p.budgets;
  std::stable_sort(b.begin(), b.end(), [](const Budget& x, const Budget& y) { return x.value < y.value; });
  return b;
}

const BudgetOutcome* outcomeFor(const TrialRecord& t, const std::string& key) {
  for (const auto& [k, o] : t.budgets) {
    if (k == key) return &o;
  }
  return nullptr;
}

/// The scenarios ("N/k") the success rates are over: those the reference run solved (every
/// trial carries its verdict) and those some trial solved at some budget. The second set adds
/// nothing under Feasibility::kReference, where only reference-feasible scenarios are planned.
std::set<std::string> feasibleScenarios(const std::vector<TrialRecord>& trials) {
  std::set<std::string> out;
  for (const auto& t : trials) {
    bool solved = t.feasible;
    for (const auto& b : t.budgets) solved = solved || b.second.solved;
    if (solved) out.insert(filterKeyString(t.key.zones, t.key.scenario));
  }
  return out;
}

bool countsAsFeasible(const std::set<std::string>& feasible, const TrialRecord& t) {
  return feasible.count(filterKeyString(t.key.zones, t.key.scenario)) > 0;
}

/// The shortest length of each scenario ("N/k") in the records: any trial's budget, any
/// reference run.
std::map<std::string, double> bestLengths(const std::vector<TrialRecord>& trials, const std::vector<FilterRecord>& filters) {
  std::map<std::string, double> best;
  const auto offer = [&best](const std::string& key, double length) {
    auto [it, inserted] = best.emplace(key, length);
    if (!inserted) it->second = std::min(it->second, length);
  };
  for (const auto& t : trials) {
    for (const auto& b : t.budgets) {
      if (b.second.solved && b.second.length) offer(filterKeyString(t.key.zones, t.key.scenario), *b.second.length);
    }
  }
  for (const auto& f : filters) {
    if (f.feasible && f.length) offer(filterKeyString(f.zones, f.scenario), *f.length);
  }
  return best;
}

/// The value at rank ⌈q·n⌉ (1-based) of the sorted values, n ≥ 1.
double nearestRank(const std::vector<double>& sorted, double q) {
  const auto n = static_cast<double>(sorted.size());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(q * n)));
  return sorted[std::min(rank, sorted.size()) - 1];
}

// The (checker, thread count) pairs of a planner's configurations, in protocol order.
std::vector<std::pair<std::string, unsigned int>> checkersByThreads(const MonteCarloProtocol& p) {
  std::vector<std::pair<std::string, unsigned int>> out;
  for (const auto& checker : p.checkers) {
    for (unsigned int threads : p.threads) out.emplace_back(checker, threads);
  }
  return out;
}

}  // namespace

std::string configurationLabel(const std::string& planner, unsigned int threads) {
  return threads == 1 ? planner : planner + ":t" + std::to_string(threads);
}

double studentT975(std::size_t dof) {
  static const double table[] = {12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
                                 2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
                                 2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof == 0) return NAN;
  if (dof <= 30) return table[dof - 1];
  const double z = 1.959963984540054, v = static_cast<double>(dof);
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * v) + (5 * z5 + 16 * z3 + 3 * z) / (96 * v * v) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * v * v * v);
}

StudySummary summarizeStudy(const MonteCarloProtocol& protocol, const std::vector<TrialRecord>& trials,
                            const std::vector<FilterRecord>& filters, const Shard& shard) {
  StudySummary s;
  s.protocol = protocol;
  s.trials_present = trials.size();
  // The shard's scenarios are the positions p < total with p mod n == i (counted, not listed).
  const std::size_t total = protocol.zones.size() * static_cast<std::size_t>(protocol.scenarios);
  const auto index = static_cast<std::size_t>(shard.index), count = static_cast<std::size_t>(shard.count);
  const std::size_t in_shard = index < total ? (total - index + count - 1) / count : 0;
  s.trials_expected = in_shard * protocol.planners.size() * protocol.checkers.size() * protocol.threads.size();
  const std::set<std::string> feasible = feasibleScenarios(trials);
  for (int n : protocol.zones) {
    ZoneCountSummary z;
    z.zones = n;
    std::set<int> seen;
    for (const auto& f : filters) {
      if (f.zones != n || !seen.insert(f.scenario).second) continue;
      ++z.scenarios_decided;
      if (!f.feasible && !feasible.count(filterKeyString(f.zones, f.scenario))) ++z.infeasible;
    }
    s.per_zone_count.push_back(z);
  }
  const std::vector<Budget> budgets = budgetsByValue(protocol);
  const std::map<std::string, double> best = bestLengths(trials, filters);
  for (int n : protocol.zones) {
    for (const auto& planner : protocol.planners) {
      for (const auto& [checker, threads] : checkersByThreads(protocol)) {
        for (const auto& b : budgets) {
          SummaryRow row;
          row.zones = n;
          row.planner = planner;
          row.checker = checker;
          row.threads = threads;
          row.budget = b;
          std::vector<double> lengths, firsts_or_inf;
          double excess_sum = 0.0;
          double first_sum = 0.0;
          std::size_t firsts = 0;
          double checks = 0.0, planning_s = 0.0, spent_s = 0.0;
          for (const auto& t : trials) {
            if (t.key.zones != n || t.key.planner != planner || t.key.checker != checker || t.key.threads != threads ||
                !countsAsFeasible(feasible, t)) {
              continue;
            }
            ++row.feasible;
            if (!t.error.empty()) ++row.failed;
            const BudgetOutcome* o = outcomeFor(t, b.key);
            if (o && o->solved && o->length) {
              lengths.push_back(*o->length);
              const auto b_it = best.find(filterKeyString(t.key.zones, t.key.scenario));  // present: o is in it
              excess_sum += b_it->second > 0.0 ? *o->length / b_it->second - 1.0 : 0.0;
            }
            firsts_or_inf.push_back(t.first_solution_s.value_or(INFINITY));
            if (t.first_solution_s) {
              first_sum += *t.first_solution_s;
              ++firsts;
            }
            checks += static_cast<double>(t.checks);
            planning_s += t.planning_s;
            spent_s += protocol.unit == BudgetUnit::kSeconds ? std::min(t.planning_s, b.value) : t.planning_s;
          }
          row.solved = lengths.size();
          if (row.feasible > 0) row.success_rate = static_cast<double>(row.solved) / static_cast<double>(row.feasible);
          if (!lengths.empty()) {
            double sum = 0.0;
            for (double l : lengths) sum += l;
            const double mean = sum / static_cast<double>(lengths.size());
            row.mean_length = mean;
            if (lengths.size() >= 2) {
              double ss = 0.0;
              for (double l : lengths) ss += (l - mean) * (l - mean);
              const double sd = std::sqrt(ss / static_cast<double>(lengths.size() - 1));
              row.sd_length = sd;
              row.ci95_half_width = studentT975(lengths.size() - 1) * sd / std::sqrt(static_cast<double>(lengths.size()));
            }
          }
          if (firsts > 0) row.mean_first_solution_s = first_sum / static_cast<double>(firsts);
          if (!firsts_or_inf.empty()) {
            std::sort(firsts_or_inf.begin(), firsts_or_inf.end());
            row.first_solution_p50_s = nearestRank(firsts_or_inf, 0.5);
            row.first_solution_p99_s = nearestRank(firsts_or_inf, 0.99);
            row.first_solution_max_s = firsts_or_inf.back();
          }
          if (!lengths.empty()) row.mean_excess_over_best = excess_sum / static_cast<double>(lengths.size());
          if (planning_s > 0.0) row.checks_per_second = checks / planning_s;
          if (row.feasible > 0) row.mean_time_spent_s = spent_s / static_cast<double>(row.feasible);
          s.rows.push_back(row);
        }
      }
    }
  }
  for (const auto& t : trials) {
    if (!countsAsFeasible(feasible, t)) continue;
    s.slowest.push_back({t.key.zones, t.key.scenario, t.scenario_seed, t.key.planner, t.key.checker, t.key.threads,
                         t.first_solution_s});
  }
  const auto later = [](const SlowTrial& a, const SlowTrial& b) {
    const double fa = a.first_solution_s.value_or(INFINITY), fb = b.first_solution_s.value_or(INFINITY);
    if (fa != fb) return fa > fb;
    return std::tie(a.zones, a.scenario, a.planner, a.checker, a.threads) <
           std::tie(b.zones, b.scenario, b.planner, b.checker, b.threads);
  };
  const std::size_t keep = std::min(kSlowestTrials, s.slowest.size());
  std::partial_sort(s.slowest.begin(), s.slowest.begin() + static_cast<std::ptrdiff_t>(keep), s.slowest.end(), later);
  s.slowest.resize(keep);
  return s;
}

std::string paperReferenceText() {
  return "Paper (Wolek et al. 2024, Sec. 4: RRT*, N in {4, 8, 20, 24}, M = 500, budgets 5-160 s, feasible = solved at "
         "160 s): success 85.4-99.0 % at 5 s, 96.8-99.6 % at 120 s, 100 % at 160 s; 98.8 % at 5 s for N <= 8. "
         "Mean lengths are only plotted there (no numbers).";
}

std::string paperSuccessColumn(const SummaryRow& row) {
  return row.zones <= 8 ? "85.4-99.0 @5s (98.8 N<=8)" : "85.4-99.0 @5s";
}

std::string summaryTable(const StudySummary& s) {
  std::ostringstream o;
  const bool seconds = s.protocol.unit == BudgetUnit::kSeconds;
  o << "ezlift Monte Carlo summary: " << s.trials_present << " of " << s.trials_expected << " trials present; budgets in "
    << (seconds ? "s" : "iterations") << "; feasibility: " << s.protocol.filter_planner << " (analytic) with budget "
    << s.protocol.filter_budget.key
    << (s.protocol.feasibility == Feasibility::kAnySolved ? ", or solved by any trial" : "") << "\n";
  // The first column fits the longest configuration label (planner parameters make long ones).
  std::size_t label_width = 22;
  for (const auto& r : s.rows) label_width = std::max(label_width, configurationLabel(r.planner, r.threads).size() + 2);
  const int label_w = static_cast<int>(label_width);
  for (const auto& z : s.per_zone_count) {
    o << "\nN = " << z.zones << ": " << (z.scenarios_decided - z.infeasible) << " of " << z.scenarios_decided
      << " decided scenarios feasible (" << z.infeasible << " infeasible, recorded; " << s.protocol.scenarios << " in the protocol)\n";
    o << std::left << std::setw(label_w) << "planner" << std::setw(10) << "checker" << std::setw(9) << "budget" << std::setw(18)
      << "success" << std::setw(26) << "mean length +- 95% CI" << std::setw(10) << "vs best" << std::setw(12) << "first sol" << std::setw(11)
      << "time spent" << std::setw(11) << "checks/s"
      << "paper success %\n";
    for (const auto& r : s.rows) {
      if (r.zones != z.zones) continue;
      std::string success = r.success_rate ? fixed(100.0 * *r.success_rate, 1) + "% (" + std::to_string(r.solved) + "/" +
                                                 std::to_string(r.feasible) + ")"
                                           : "-";
      if (r.failed) success += " !" + std::to_string(r.failed);
      std::string length = "-";
      if (r.mean_length) {
        length = fixed(*r.mean_length, 4);
        length += r.ci95_half_width ? " +- " + fixed(*r.ci95_half_width, 4) : " (n=1)";
      }
      o << std::left << std::setw(label_w) << configurationLabel(r.planner, r.threads) << std::setw(10) << r.checker
        << std::setw(9) << r.budget.key
        << std::setw(18) << success << std::setw(26) << length << std::setw(10)
        << (r.mean_excess_over_best ? "+" + fixed(100.0 * *r.mean_excess_over_best, 2) + "%" : "-") << std::setw(12)
        << (r.mean_first_solution_s ? fixed(*r.mean_first_solution_s, 3) + " s" : "-") << std::setw(11)
        << (r.mean_time_spent_s ? fixed(*r.mean_time_spent_s, 3) + " s" : "-") << std::setw(11)
        << (r.checks_per_second ? fixed(*r.checks_per_second / 1000.0, 1) + "k" : "-") << paperSuccessColumn(r) << "\n";
    }
    // The tail, once per configuration (the same for each of its budgets).
    for (const auto& r : s.rows) {
      if (r.zones != z.zones || r.budget.key != s.rows.front().budget.key || !r.first_solution_p50_s) continue;
      o << "  first path of " << configurationLabel(r.planner, r.threads) << " " << r.checker << ": p50 "
        << seconds3(*r.first_solution_p50_s) << ", p99 " << seconds3(*r.first_solution_p99_s) << ", max "
        << seconds3(*r.first_solution_max_s) << " (none found counts as inf)\n";
    }
  }
  if (!s.slowest.empty()) {
    o << "\nSlowest first paths (ezlift generate --zones N --seed SCENARIO_SEED rebuilds a scenario):\n";
    for (const auto& t : s.slowest) {
      o << "  N = " << t.zones << ", scenario " << t.scenario << " (seed " << t.scenario_seed << "), "
        << configurationLabel(t.planner, t.threads) << " " << t.checker << ": "
        << (t.first_solution_s ? seconds3(*t.first_solution_s) : std::string("no path")) << "\n";
    }
  }
  o << "\n" << paperReferenceText() << "\n";
  if (s.protocol.unit == BudgetUnit::kIterations) o << "(iteration budgets: not comparable with the paper's seconds)\n";
  bool any_failed = false;
  for (const auto& r : s.rows) any_failed = any_failed || r.failed > 0;
  if (any_failed) o << "!K: K trials whose process failed (see \"error\" in trials.jsonl), counted as unsolved\n";
  return o.str();
}

std::string summaryCsv(const StudySummary& s) {
  std::ostringstream o;
  o << "zones,planner,checker,budget,budget_unit,feasible,solved,failed,success_rate,mean_length,sd_length,ci95_low,"
       "ci95_high,mean_first_solution_s,checks_per_second,paper_success,first_solution_p50_s,first_solution_p99_s,"
       "first_solution_max_s,mean_excess_over_best\n";
  for (const auto& r : s.rows) {
    std::optional<double> lo, hi;
    if (r.mean_length && r.ci95_half_width) {
      lo = *r.mean_length - *r.ci95_half_width;
      hi = *r.mean_length + *r.ci95_half_width;
    }
    o << r.zones << "," << configurationLabel(r.planner, r.threads) << "," << r.checker << "," << r.budget.key << ","
      << (s.protocol.unit == BudgetUnit::kSeconds ? "s" : "iterations") << "," << r.feasible << "," << r.solved << ","
      << r.failed << "," << csvNumber(r.success_rate) << "," << csvNumber(r.mean_length) << "," << csvNumber(r.sd_length)
      << "," << csvNumber(lo) << "," << csvNumber(hi) << "," << csvNumber(r.mean_first_solution_s) << ","
      << csvNumber(r.checks_per_second) << "," << paperSuccessColumn(r) << "," << csvNumber(r.first_solution_p50_s) << ","
      << csvNumber(r.first_solution_p99_s) << "," << csvNumber(r.first_solution_max_s) << ","
      << csvNumber(r.mean_excess_over_best) << "\n";
  }
  return o.str();
}

std::vector<std::pair<std::string, std::string>> omplBenchmarkLogs(const StudySummary& s, const std::vector<TrialRecord>& trials,
                                                                   const std::string& hostname) {
  const std::set<std::string> feasible = feasibleScenarios(trials);
  std::vector<std::pair<std::string, std::string>> out;
  const MonteCarloProtocol& p = s.protocol;
  const bool seconds = p.unit == BudgetUnit::kSeconds;
  for (int n : p.zones) {
    for (const auto& b : budgetsByValue(p)) {
      std::size_t runs_max = 0;
      std::ostringstream planners;
      double total_time = 0.0;
      for (const auto& planner : p.planners) {
        for (const auto& [checker, threads] : checkersByThreads(p)) {
          std::vector<const TrialRecord*> runs;
          for (const auto& t : trials) {
            if (t.key.zones == n && t.key.planner == planner && t.key.checker == checker && t.key.threads == threads &&
                countsAsFeasible(feasible, t)) {
              runs.push_back(&t);
            }
          }
          runs_max = std::max(runs_max, runs.size());
          std::string name = configurationLabel(planner, threads) + "_" + checker;
          std::replace(name.begin(), name.end(), '+', '_');
          std::replace(name.begin(), name.end(), ':', '_');
          planners << name << "\n0 common properties\n6 properties for each run\n"
                   << "time REAL\nsolved BOOLEAN\nbest cost REAL\nfirst solution time REAL\nscenario INTEGER\nchecks INTEGER\n"
                   << runs.size() << " runs\n";
          for (const TrialRecord* t : runs) {
            const BudgetOutcome* o = outcomeFor(*t, b.key);
            const bool solved = o && o->solved;
            const double time = seconds ? b.value : t->planning_s;
            total_time += time;
            planners << logNumber(time) << "; " << (solved ? 1 : 0) << "; " << logNumber(solved ? o->length : std::nullopt)
                     << "; " << logNumber(t->first_solution_s) << "; " << t->key.scenario << "; " << t->checks << "; \n";
          }
          planners << ".\n";
        }
      }
      std::ostringstream log;
      log << "ezlift version 0.1.0\n"
          << "Experiment ezlift_montecarlo_N" << n << "_budget" << b.key << "\n"
          << "0 experiment properties\n"
          << "Running on " << (hostname.empty() ? "unknown" : hostname) << "\n"
          << "Starting at unknown\n"
          << "<<<|\n" << protocolToJson(p) << "\n|>>>\n"
          << "<<<|\n|>>>\n"
          << p.seed << " is the random seed\n"
          << (seconds ? b.value : 0.0) << " seconds per run\n"
          << "0 MB per run\n"
          << runs_max << " runs per planner\n"
          << total_time << " seconds spent to collect the data\n"
          << "0 enum types\n"
          << p.planners.size() * p.checkers.size() * p.threads.size() << " planners\n"
          << planners.str();
      out.emplace_back("N" + std::to_string(n) + "_budget" + b.key + ".log", log.str());
    }
  }
  return out;
}

}  // namespace ezlift::study
