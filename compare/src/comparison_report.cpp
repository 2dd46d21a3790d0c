#include "ezlift/compare/comparison_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ezlift/io/input_error.h"
#include "ezlift/geometry/motion_piece.h"

namespace ezlift::compare {

using nlohmann::json;

namespace {

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json optionalNumber(const std::optional<double>& v) { return v ? number(*v) : json(nullptr); }

// No queries: no times (null rather than a misleading 0).
json timingJson(const TimingSummary& t, std::size_t count) {
  if (count == 0) return {{"median", nullptr}, {"p95", nullptr}, {"mean", nullptr}, {"batch_mean", nullptr}};
  return {{"median", number(t.median)}, {"p95", number(t.p95)}, {"mean", number(t.mean)},
          {"batch_mean", number(t.batch_mean)}};
}

json confusionJson(const Confusion& c) {
  return {{"both_free", c.both_free}, {"both_hit", c.both_hit}, {"mesh_only", c.mesh_only},
          {"analytic_only", c.analytic_only}};
}

json queryJson(const geometry::MotionPiece& q, bool motion) {
  json j = {{"x", number(q.start.x)}, {"y", number(q.start.y)}, {"psi", number(q.start.psi)}};
  if (motion) {
    j["turn"] = std::string(1, geometry::turnLetter(q.turn));
    j["length"] = number(q.length);
    j["turn_radius"] = number(q.turn_radius);
  }
  return j;
}

json statsJson(const QueryStats& s, bool motion) {
  json cases = json::array();
  for (const auto& c : s.analytic_only_cases) {
    json j = queryJson(c.query, motion);
    j["analytic_zone"] = c.analytic.zone;
    if (motion) j["analytic_arc_length"] = number(c.analytic.arc_length);
    cases.push_back(std::move(j));
  }
  json j = {
      {"count", s.count},
      {"confusion", confusionJson(s.confusion)},
      {"max_mesh_only_clearance", optionalNumber(s.max_mesh_only_clearance)},
      {"max_mesh_only_query", s.max_mesh_only_query ? queryJson(*s.max_mesh_only_query, motion) : json(nullptr)},
      {"clearance_bound", number(s.clearance_bound)},
      {"clearance_within_bound", s.clearance_within_bound()},
      {"analytic_only_cases", std::move(cases)},
      {"timing_ns", {{"analytic", timingJson(s.analytic_ns, s.count)}, {"mesh", timingJson(s.mesh_ns, s.count)}}},
  };
  if (motion) {
    j["seam_pieces"] = s.seam_pieces;
    j["seam_confusion"] = confusionJson(s.seam_confusion);
    json by_turn = json::object();
    for (int t = 0; t < 3; ++t) {
      json c = confusionJson(s.by_turn[t]);
      c["max_mesh_only_clearance"] = optionalNumber(s.by_turn_max_mesh_only_clearance[t]);
      by_turn[std::string(1, geometry::turnLetter(static_cast<geometry::Turn>(t)))] = std::move(c);
    }
    j["by_turn"] = std::move(by_turn);
  }
  return j;
}

json planJson(const PlanSection& p) {
  json checkers = json::array();
  for (const auto& c : p.checkers) {
    json runs = json::array();
    for (const auto& r : c.runs) {
      runs.push_back({{"seed", r.seed},
                      {"solved", r.solved},
                      {"length", r.solved ? number(r.length) : json(nullptr)},
                      {"first_solution_s", optionalNumber(r.first_solution_s)},
                      {"planning_s", number(r.planning_s)},
                      {"state_checks", r.state_checks},
                      {"motion_checks", r.motion_checks},
                      {"piece_checks", r.piece_checks},
                      {"checks_per_s", number(r.checks_per_s)},
                      {"has_path", r.has_path},
                      {"verified", r.has_path ? json(r.verified) : json(nullptr)},
                      {"message", r.message}});
    }
    checkers.push_back({{"checker", c.checker},
                        {"max_error", optionalNumber(c.max_error)},
                        {"runs", std::move(runs)},
                        {"solved", c.solved},
                        {"success_rate", c.runs.empty() ? json(nullptr) : json(double(c.solved) / c.runs.size())},
                        {"verification_failures", c.verification_failures},
                        {"median_length", optionalNumber(c.median_length)},
                        {"median_first_solution_s", optionalNumber(c.median_first_solution_s)},
                        {"median_checks_per_s", number(c.median_checks_per_s)}});
  }
  return {{"planner", p.options.planner},
          {"time_s", p.options.iterations ? json(nullptr) : number(p.options.time_s)},
          {"iterations", p.options.iterations ? json(*p.options.iterations) : json(nullptr)},
          {"runs", p.options.runs},
          {"first_seed", p.options.first_seed},
          {"checkers", std::move(checkers)}};
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string opt(const std::optional<double>& v, const char* f) { return v ? fmt(f, *v) : std::string("-"); }

}  // namespace

std::uint64_t ComparisonReport::analyticOnlyTotal() const {
  std::uint64_t n = 0;
  for (const auto& e : entries) n += e.states.confusion.analytic_only + e.motions.confusion.analytic_only;
  return n;
}

int ComparisonReport::verificationFailures() const {
  int n = 0;
  if (plan) {
    for (const auto& c : plan->checkers) n += c.verification_failures;
  }
  return n;
}

bool ComparisonReport::meshMissedNothing() const { return analyticOnlyTotal() == 0 && verificationFailures() == 0; }

std::string reportToJson(const ComparisonReport& r, int exit_code) {
  json entries = json::array();
  for (const auto& e : r.entries) {
    json mesh = {{"max_error", number(e.mesh.max_error)},
                 {"error_bound", number(e.mesh.error_bound)},
                 {"triangles", e.mesh.triangles},
                 {"build_s", number(e.mesh.build_s)},
                 {"helix_chord_error", number(e.mesh.helix_chord_error)}};
    entries.push_back({{"mesh", std::move(mesh)}, {"states", statsJson(e.states, false)},
                       {"motions", statsJson(e.motions, true)}});
  }
  json j = {{"tool", "ezlift compare"},
            {"scenario", r.scenario},
            {"seed", r.options.seed},
            {"sampling",
             {{"states", r.options.states},
              {"motions", r.options.motions},
              {"max_motion_length", number(r.options.max_motion_length)},
              {"seam_fraction", number(r.options.seam_fraction)}}},
            {"timer_overhead_ns", number(r.timer_overhead_ns)},
            {"entries", std::move(entries)},
            {"plan", r.plan ? planJson(*r.plan) : json(nullptr)},
            {"analytic_only_total", r.analyticOnlyTotal()},
            {"exit_code", exit_code}};
  if (r.meshes) j["meshes"] = *r.meshes;
  return j.dump(2) + "\n";
}

std::string reportToText(const ComparisonReport& r, int exit_code) {
  std::ostringstream o;
  o << "ezlift compare: scenario " << r.scenario << ", seed " << r.options.seed << ", " << r.options.states
    << " states, " << r.options.motions << " motions (length <= " << r.options.max_motion_length << " LU)\n";
  if (r.meshes) o << "meshes: " << *r.meshes << " (given; max_error only sets the bounds they are held to)\n";
  o << "timing: each query timed alone with steady_clock (includes ~" << fmt("%.0f", r.timer_overhead_ns)
    << " ns timer overhead), single thread\n\n";
  char line[512];
  std::snprintf(line, sizeof line, "%-9s %-7s %9s %9s %9s %9s %11s %11s %9s %9s %9s %9s\n", "max_error", "kind",
                "both_free", "both_hit", "mesh_only", "anal_only", "max_clear", "bound", "an_med", "an_p95", "me_med",
                "me_p95");
  o << line;
  for (const auto& e : r.entries) {
    for (int k = 0; k < 2; ++k) {
      const QueryStats& s = k == 0 ? e.states : e.motions;
      std::snprintf(line, sizeof line, "%-9.0e %-7s %9llu %9llu %9llu %9llu %11s %11.3e %9.0f %9.0f %9.0f %9.0f\n",
                    e.mesh.max_error, k == 0 ? "states" : "motions",
                    static_cast<unsigned long long>(s.confusion.both_free),
                    static_cast<unsigned long long>(s.confusion.both_hit),
                    static_cast<unsigned long long>(s.confusion.mesh_only),
                    static_cast<unsigned long long>(s.confusion.analytic_only),
                    opt(s.max_mesh_only_clearance, "%.3e").c_str(), s.clearance_bound, s.analytic_ns.median,
                    s.analytic_ns.p95, s.mesh_ns.median, s.mesh_ns.p95);
      o << line;
    }
  }
  o << "\n(times in ns per query; max_clear = largest analytic clearance of a mesh-only hit, LU; bound = what it "
       "is checked against)\n\n";
  std::snprintf(line, sizeof line, "%-9s %-7s %11s %11s %11s %11s\n", "max_error", "kind", "an_mean", "an_batch",
                "me_mean", "me_batch");
  o << line;
  for (const auto& e : r.entries) {
    for (int k = 0; k < 2; ++k) {
      const QueryStats& s = k == 0 ? e.states : e.motions;
      std::snprintf(line, sizeof line, "%-9.0e %-7s %11.0f %11.0f %11.0f %11.0f\n", e.mesh.max_error,
                    k == 0 ? "states" : "motions", s.analytic_ns.mean, s.analytic_ns.batch_mean, s.mesh_ns.mean,
                    s.mesh_ns.batch_mean);
      o << line;
    }
  }
  o << "(mean of the per-query times, and mean from timing the whole batch at once without per-query clock "
       "reads)\n\n";
  std::snprintf(line, sizeof line, "%-9s %-12s %9s %9s %9s %9s %11s\n", "max_error", "motions", "both_free",
                "both_hit", "mesh_only", "anal_only", "max_clear");
  o << line;
  for (const auto& e : r.entries) {
    for (int t = 0; t <= 3; ++t) {
      const Confusion& c = t < 3 ? e.motions.by_turn[t] : e.motions.seam_confusion;
      const std::string name = t < 3 ? std::string("turn ") + geometry::turnLetter(static_cast<geometry::Turn>(t))
                                     : std::string("on seam");
      const std::string clear = t < 3 ? opt(e.motions.by_turn_max_mesh_only_clearance[t], "%.3e") : std::string("");
      std::snprintf(line, sizeof line, "%-9.0e %-12s %9llu %9llu %9llu %9llu %11s\n", e.mesh.max_error, name.c_str(),
                    static_cast<unsigned long long>(c.both_free), static_cast<unsigned long long>(c.both_hit),
                    static_cast<unsigned long long>(c.mesh_only), static_cast<unsigned long long>(c.analytic_only),
                    clear.c_str());
      o << line;
    }
  }
  o << "\n";
  std::snprintf(line, sizeof line, "%-9s %10s %11s %9s %s\n", "max_error", "triangles", "error_bound", "build_s",
                "clearances within bound");
  o << line;
  for (const auto& e : r.entries) {
    std::snprintf(line, sizeof line, "%-9.0e %10zu %11.3e %9.3f %s\n", e.mesh.max_error, e.mesh.triangles,
                  e.mesh.error_bound, e.mesh.build_s,
                  e.states.clearance_within_bound() && e.motions.clearance_within_bound() ? "yes" : "NO");
    o << line;
  }
  for (const auto& e : r.entries) {
    for (int k = 0; k < 2; ++k) {
      const QueryStats& s = k == 0 ? e.states : e.motions;
      if (s.confusion.analytic_only == 0) continue;
      o << "\nANALYTIC-ONLY hits (the mesh missed a collision), max_error " << fmt("%g", e.mesh.max_error) << ", "
        << (k == 0 ? "states" : "motions") << ": " << s.confusion.analytic_only
        << (s.analytic_only_cases.size() < s.confusion.analytic_only ? " (first listed)" : "") << "\n";
      std::size_t shown = 0;
      for (const auto& c : s.analytic_only_cases) {
        if (++shown > 20) {
          o << "  ... (" << s.analytic_only_cases.size() - 20 << " more in the JSON report)\n";
          break;
        }
        o << "  x " << fmt("%.9f", c.query.start.x) << "  y " << fmt("%.9f", c.query.start.y) << "  psi "
          << fmt("%.9f", c.query.start.psi);
        if (k == 1) {
          o << "  " << geometry::turnLetter(c.query.turn) << " length " << fmt("%.6f", c.query.length);
        }
        o << "  (analytic: zone " << c.analytic.zone << ")\n";
      }
    }
  }
  if (r.plan) {
    const PlanSection& p = *r.plan;
    o << "\nplan level: " << p.options.planner << ", " << p.options.runs << " runs per checker, seeds "
      << p.options.first_seed << ".." << p.options.first_seed + p.options.runs - 1 << ", "
      << (p.options.iterations ? std::to_string(*p.options.iterations) + " iterations" : fmt("%g s", p.options.time_s))
      << " each\n";
    // med_spent_s: the planning time actually spent (a planner may stop before its budget).
    std::snprintf(line, sizeof line, "%-16s %7s %9s %12s %15s %11s %13s\n", "checker", "solved", "verified",
                  "med_length", "med_first_sol_s", "med_spent_s", "med_checks/s");
    o << line;
    for (const auto& c : p.checkers) {
      const std::string name = c.checker + (c.max_error ? " " + fmt("%.0e", *c.max_error) : "");
      const std::string solved = std::to_string(c.solved) + "/" + std::to_string(c.runs.size());
      int with_path = 0;
      for (const auto& run : c.runs) with_path += run.has_path;
      const std::string verified = std::to_string(with_path - c.verification_failures) + "/" + std::to_string(with_path);
      std::vector<double> spent;
      for (const auto& run : c.runs) spent.push_back(run.planning_s);
      std::optional<double> median_spent;
      if (!spent.empty()) {
        std::sort(spent.begin(), spent.end());
        const std::size_t m = spent.size() / 2;
        median_spent = spent.size() % 2 ? spent[m] : 0.5 * (spent[m - 1] + spent[m]);
      }
      std::snprintf(line, sizeof line, "%-16s %7s %9s %12s %15s %11s %13.0f\n", name.c_str(), solved.c_str(),
                    verified.c_str(), opt(c.median_length, "%.4f").c_str(),
                    opt(c.median_first_solution_s, "%.4f").c_str(), opt(median_spent, "%.4f").c_str(),
                    c.median_checks_per_s);
      o << line;
    }
  }
  o << "\nresult: "
    << (r.meshMissedNothing() ? "the mesh missed no collision" : "the mesh MISSED collisions the analytic check found")
    << " (exit " << exit_code << ")\n";
  return o.str();
}

}  // namespace ezlift::compare
