// Planning (planPath, as `ezlift plan` runs it), path files and verification.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <pybind11/stl.h>

#include "bindings.h"
#include "ezlift/geometry/checker_kind.h"
#include "ezlift/geometry/path_risk.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/meshes/checker_factory.h"
#include "ezlift/planner/path_io.h"
#include "ezlift/planner/ompl_seed.h"
#include "ezlift/planner/path_record_check.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/plan_option_names.h"
#include "ezlift/planner/planner_factory.h"
#include "ezlift/planner/risk_level.h"

namespace ezlift::python {

namespace {

using geometry::VerificationReport;

// A plan's result with the path record `ezlift plan --output` would write for it.
struct Plan {
  planner::PlanResult result;
  planner::PathRecord record;
  double speed = 1.0;
};

std::string paramText(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "1" : "0";
  if (py::isinstance<py::float_>(v)) return py::repr(v).cast<std::string>();
  return py::str(v).cast<std::string>();
}

std::vector<planner::PlannerParam> paramsArg(const py::object& params) {
  std::vector<planner::PlannerParam> out;
  if (params.is_none()) return out;
  if (!py::isinstance<py::dict>(params)) throw InputError("<argument>", "params", "expected a dict {name: value}");
  for (const auto& kv : py::reinterpret_borrow<py::dict>(params)) {
    if (!py::isinstance<py::str>(kv.first)) throw InputError("<argument>", "params", "parameter names must be strings");
    out.emplace_back(kv.first.cast<std::string>(), paramText(kv.second));
  }
  return out;
}

py::array_t<double> costHistory(const std::vector<planner::CostSample>& h) {
  py::array_t<double> out({static_cast<py::ssize_t>(h.size()), py::ssize_t{3}});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < h.size(); ++i) {
    o(i, 0) = h[i].time_s;
    o(i, 1) = h[i].length;
    o(i, 2) = static_cast<double>(h[i].iteration);
  }
  return out;
}

py::object marginObject(double m) { return std::isfinite(m) ? py::object(py::float_(m)) : py::object(py::none()); }

/// The risk block as a dict: margin, zone_margins (None for +inf), engagement_probability.
py::dict riskDict(const geometry::PathRisk& r) {
  py::dict d;
  d["margin"] = marginObject(r.margin);
  py::list zm;
  for (const double m : r.zone_margins) zm.append(marginObject(m));
  d["zone_margins"] = zm;
  d["engagement_probability"] = r.engagement_probability ? py::object(py::float_(*r.engagement_probability)) : py::object(py::none());
  return d;
}

// planPath's errors name PlanOptions' fields; plan()'s name its arguments.
const planner::PlanOptionNames kPlanArguments = {{"PlanOptions::planner", "planner"},
                                                 {"PlanOptions::params", "params"},
                                                 {"PlanOptions::time_budget_s", "time"},
                                                 {"PlanOptions::iterations", "iterations"},
                                                 {"PlanOptions::threads", "threads"}};

std::unique_ptr<Plan> runPlan(const geometry::Scenario& nominal, const std::string& planner_name,
                              const py::object& checker, std::optional<double> time, std::optional<long long> iterations,
                              long long seed, const py::object& params, double max_error, bool baseline,
                              bool stop_at_first_solution, double range_scale, std::optional<double> max_risk,
                              const py::object& threads_arg) {
  planner::PlanOptions opt;
  opt.planner = planner_name;
  opt.params = paramsArg(params);
  if (time && iterations) {
    throw InputError("<argument>", "time", "time and iterations are exclusive (give one budget)");
  }
  if (iterations) {
    const long long it = *iterations;
    if (it < 1 || static_cast<std::uint64_t>(it) > planner::kMaxPlanIterations) {
      throw InputError("<argument>", "iterations", "must be in [1, " + std::to_string(planner::kMaxPlanIterations) + "]");
    }
    opt.iterations = static_cast<std::uint64_t>(it);
  } else {
    const double t = time.value_or(1.0);
    if (!(std::isfinite(t) && t > 0.0 && t <= 1e6)) throw InputError("<argument>", "time", "must be a number of seconds in (0, 1e6]");
    opt.time_budget_s = t;
  }
  if (seed < 0 || seed > static_cast<long long>(std::numeric_limits<std::uint32_t>::max())) {
    throw InputError("<argument>", "seed", "must be in [0, 4294967295]");
  }
  opt.seed = static_cast<std::uint32_t>(seed);
  opt.motion_validation = baseline ? planner::MotionValidation::kDiscrete : planner::MotionValidation::kPieces;
  opt.stop_at_first_solution = stop_at_first_solution;
  // An integer, not a bool: threads=False would otherwise mean 0, all hardware threads.
  if (PyBool_Check(threads_arg.ptr()) || !PyIndex_Check(threads_arg.ptr())) {
    throw py::type_error(std::string("threads: must be an integer, got ") + Py_TYPE(threads_arg.ptr())->tp_name);
  }
  const py::object threads_int = py::reinterpret_steal<py::object>(PyNumber_Index(threads_arg.ptr()));
  if (!threads_int) throw py::error_already_set();
  int overflow = 0;  // 2**70: out of range, as -1 or 257
  const long long threads = PyLong_AsLongLongAndOverflow(threads_int.ptr(), &overflow);
  if (threads == -1 && PyErr_Occurred()) throw py::error_already_set();
  if (overflow != 0 || threads < 0 || threads > static_cast<long long>(planner::kMaxPlanThreads)) {
    throw InputError("<argument>", "threads", "must be in [0, " + std::to_string(planner::kMaxPlanThreads) + "] (0: all hardware threads)");
  }
  opt.threads = static_cast<unsigned int>(threads);

  geometry::validateScenario(nominal, "<scenario>");
  planner::requireFreeEndpoints(nominal, "<scenario>");
  // The level of caution (risk_level.h): the planner sees the scaled zones, the risk block is
  // measured against the nominal ones, as `ezlift plan --range-scale / --max-risk`.
  planner::RiskLevel level;
  level.range_scale = range_scale;
  level.max_risk = max_risk;
  const planner::PlanningScenario planning = planner::planningScenario(nominal, level, "<scenario>", "range_scale", "max_risk");
  const bool scaled = planning.scaled;
  const geometry::Scenario& scenario = planning.scenario;
  const Checker* given = nullptr;
  const std::string checker_names = geometry::checkerNameList(", ", ", ", "'");
  geometry::CheckerKind kind = geometry::kDefaultCheckerKind;
  if (py::isinstance<py::str>(checker)) {
    const std::string name = checker.cast<std::string>();
    const geometry::CheckerKindInfo* row = geometry::findCheckerKind(name);
    if (!row) {
      throw InputError("<argument>", "checker", "must be " + checker_names + " or an ezlift.CollisionChecker, got '" + name + "'");
    }
    kind = row->kind;
    if (!std::isfinite(max_error) || max_error <= 0.0) throw InputError("<argument>", "max_error", "must be a finite number > 0");
  } else if (py::isinstance<Checker>(checker)) {
    given = checker.cast<const Checker*>();
    if (scaled) {
      throw InputError("<argument>", "checker", "give " + geometry::checkerNameList(", ", " or ", "'") +
                                                    " with range_scale or max_risk (the checker is built for the scaled zones)");
    }
    if (geometry::scenarioToJson(given->scenario) != geometry::scenarioToJson(scenario)) {
      throw InputError("<argument>", "checker", "was built for another scenario");
    }
  } else {
    throw InputError("<argument>", "checker", "must be " + checker_names + " or an ezlift.CollisionChecker");
  }
  // A checker by name (the scaled zones when range_scale or max_risk is given): its input errors
  // come before the seed warning below.
  std::unique_ptr<geometry::CollisionChecker> built;
  if (!given) {
    py::gil_scoped_release release;
    built = meshes::makeChecker(kind, scenario.zones, scenario.domain, meshes::MeshWorldOptions{max_error}, "<scenario>");
  }
  // OMPL seeds its generators once per process (ompl_seed.h): the first plan's seed.
  const std::optional<std::uint32_t> first_seed = planner::omplSeed();
  if (first_seed && *first_seed != opt.seed) {
    const std::string w = "OMPL seeds its generators once per process: this plan continues the random sequence of the "
                          "first plan (seed " + std::to_string(*first_seed) + "), not seed " + std::to_string(opt.seed) +
                          "; run one plan per process for a reproducible result";
    if (PyErr_WarnEx(PyExc_RuntimeWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  }

  auto out = std::make_unique<Plan>();
  out->speed = scenario.vehicle.speed;
  {
    py::gil_scoped_release release;
    out->result = planner::planPathWithOptionNames(scenario, given ? given->checker() : *built, opt, kPlanArguments);
    out->record = planner::makeRiskLevelRecord(out->result, nominal, opt, level);
  }
  return out;
}

}  // namespace

void bindPlanning(py::module_& m) {
  py::class_<VerificationReport>(m, "VerificationReport", "The verifier's verdict on a path (`ezlift verify`).")
      .def_readonly("valid", &VerificationReport::valid, "True iff every check passed.")
      .def_readonly("problems", &VerificationReport::problems, "One line per failed check (the first 20).")
      .def_readonly("problem_count", &VerificationReport::problem_count, "Every failed check, listed or not.")
      .def_readonly("length", &VerificationReport::length, "LU")
      .def("__bool__", [](const VerificationReport& r) { return r.valid; })
      .def("__repr__", [](const VerificationReport& r) {
        std::ostringstream os;
        os << "VerificationReport(valid=" << (r.valid ? "True" : "False") << ", problem_count=" << r.problem_count
           << ", length=" << r.length << ")";
        return os.str();
      });

  py::class_<Plan>(m, "PlanResult", R"doc(
What ezlift.plan found: .solved (reaches the goal exactly and passed the independent verifier),
the path, its length, the anytime cost history and the check counts. .save(path) writes the
path file `ezlift plan --output` writes.)doc")
      .def_property_readonly("solved", [](const Plan& p) { return p.result.solved; })
      .def_property_readonly("length", [](const Plan& p) { return p.result.length; }, "LU (= flight time at speed 1)")
      .def_property_readonly("path", [](const Plan& p) { return p.record.path; }, "The path (ezlift.ControlPath; no segments when not solved).")
      .def_property_readonly("segments", [](const Plan& p) {
            py::list l;
            for (const auto& s : p.record.path.segments) l.append(py::make_tuple(turnString(s.turn), s.length));
            return l;
          }, "[(turn, length), ...] of the path")
      .def_property_readonly("cost_history", [](const Plan& p) { return costHistory(p.result.cost_history); },
                             "(k, 3) array of (time_s, length LU, iteration) for every improvement.")
      .def_property_readonly("first_solution_s", [](const Plan& p) { return p.result.first_solution_s; })
      .def_property_readonly("planning_s", [](const Plan& p) { return p.result.planning_s; })
      .def_property_readonly("iterations", [](const Plan& p) { return p.result.iterations; })
      .def_property_readonly("state_checks", [](const Plan& p) { return p.result.state_checks; })
      .def_property_readonly("motion_checks", [](const Plan& p) { return p.result.motion_checks; })
      .def_property_readonly("piece_checks", [](const Plan& p) { return p.result.piece_checks; })
      .def_property_readonly("planner", [](const Plan& p) { return p.result.planner; })
      .def_property_readonly("checker", [](const Plan& p) { return p.result.checker; })
      .def_property_readonly("threads", [](const Plan& p) { return p.result.threads; },
                             "The searches that ran (threads=0 resolved: the CPUs this process may use).")
      .def_property_readonly("seed", [](const Plan& p) { return p.record.seed; })
      .def_property_readonly("message", [](const Plan& p) { return p.result.message; }, "Why not solved ('' when solved).")
      .def_property_readonly("verification", [](const Plan& p) { return p.result.verification; })
      .def_property_readonly("risk", [](const Plan& p) -> py::object {
            return p.record.risk ? py::object(riskDict(*p.record.risk)) : py::object(py::none());
          }, "The path's risk block (docs/risk.md): {'margin', 'zone_margins' (None = +inf), "
             "'engagement_probability' (None unless a zone has range_sigma)}; None when not solved.")
      .def("sample", [](const Plan& p, std::size_t n) {
            return py::module_::import("ezlift._ezlift").attr("ControlPath").attr("sample")(p.record.path, n, p.speed);
          }, py::arg("n") = 200, "(n, 4) array of (t, x, y, psi) at n evenly spaced times along the path (t in TU).")
      .def("to_json", [](const Plan& p) { return planner::pathRecordToJson(p.record); }, "The path file text.")
      .def("save", [](const Plan& p, const py::object& path) {
            const std::string f = pathArg(path, "path");
            py::gil_scoped_release release;
            planner::savePathRecord(p.record, f);
          }, py::arg("path"), "Writes the path file atomically (the same text as `ezlift plan --output`).")
      .def("__bool__", [](const Plan& p) { return p.result.solved; })
      .def("__repr__", [](const Plan& p) {
        std::ostringstream os;
        os << "PlanResult(solved=" << (p.result.solved ? "True" : "False") << ", length=" << p.result.length
           << ", planner='" << p.result.planner << "', checker='" << p.result.checker << "', segments="
           << p.record.path.segments.size() << ")";
        return os.str();
      });

  m.def("plan", &runPlan, py::arg("scenario"), py::arg("planner") = planner::plannerKindName(planner::kDefaultPlannerKind),
        py::arg("checker") = geometry::checkerKindName(geometry::kDefaultCheckerKind),
        py::arg("time") = py::none(), py::arg("iterations") = py::none(), py::arg("seed") = 1,
        py::arg("params") = py::none(), py::arg("max_error") = 1e-3, py::arg("baseline") = false,
        py::arg("stop_at_first_solution") = false, py::arg("range_scale") = 1.0, py::arg("max_risk") = py::none(),
        py::arg("threads") = 0, R"doc(
Plans a minimum-time path from the scenario's start to exactly its goal, as `ezlift plan` does.

planner: one of ezlift.planner_names(); checker: 'analytic', 'mesh' (built with max_error) or a
checker object built for this scenario; time (s, default 1) or iterations (deterministic for a
seed); params: OMPL parameters {name: value}; baseline: OMPL's discrete motion validator (the
paper's, not sound); range_scale: plan with every zone range scaled by it; max_risk: plan for an
engagement probability <= max_risk (needs zones with range_sigma; docs/risk.md); threads:
independent searches at once for connect-rrtstar and rrtconnect (default 0: all hardware
threads; 1 plans on the calling thread, reproducible on every machine with iterations;
docs/planners.md, "Threads"). The GIL is released while planning. OMPL seeds once per process: only the
first plan of a process follows its seed (a RuntimeWarning says so for a later, different seed).
Raises ezlift.InputError for bad options or scenarios, endpoints inside zones.)doc");
  m.def("planner_names", &planner::plannerNames, "The planner names plan() accepts.");

  m.def("verify", [](const geometry::Scenario& scenario, const py::object& path) {
        if (py::isinstance<Plan>(path)) {
          const Plan& p = path.cast<const Plan&>();
          py::gil_scoped_release release;
          return planner::verifyPathRecord(p.record, scenario);
        }
        if (py::isinstance<geometry::ControlPath>(path)) {
          const auto c = path.cast<geometry::ControlPath>();
          py::gil_scoped_release release;
          return geometry::verifyPath(c, scenario);
        }
        const std::string file = pathArg(path, "path");
        py::gil_scoped_release release;
        const planner::PathRecord record = planner::loadPathRecord(file);
        if (record.status != "solved") {
          throw InputError(file, "status", "the path file holds no path (status \"" + record.status + "\")");
        }
        return planner::verifyPathRecord(record, scenario);
      }, py::arg("scenario"), py::arg("path"), R"doc(
Verifies a path against the scenario with the independent verifier (`ezlift verify`): path is a
path file name, an ezlift.PlanResult or an ezlift.ControlPath. Returns an ezlift.VerificationReport.)doc");
  m.def("path_risk", [](const geometry::Scenario& scenario, const py::object& path) {
        geometry::PathRisk r;
        if (py::isinstance<Plan>(path)) {
          const Plan& p = path.cast<const Plan&>();
          py::gil_scoped_release release;
          r = geometry::computePathRisk(scenario, p.record.path);
        } else if (py::isinstance<geometry::ControlPath>(path)) {
          const auto c = path.cast<geometry::ControlPath>();
          py::gil_scoped_release release;
          r = geometry::computePathRisk(scenario, c);
        } else {
          const std::string file = pathArg(path, "path");
          py::gil_scoped_release release;
          const planner::PathRecord record = planner::loadPathRecord(file);
          if (record.status != "solved") {
            throw InputError(file, "status", "the path file holds no path (status \"" + record.status + "\")");
          }
          r = geometry::computePathRisk(scenario, record.path);
        }
        return riskDict(r);
      }, py::arg("scenario"), py::arg("path"), R"doc(
The certified risk of a path against the scenario's zones (docs/risk.md): a dict with 'margin'
(min over zones of min d/rho along the path; None = +inf), 'zone_margins' and
'engagement_probability' (None unless some zone has range_sigma). path: a path file name, an
ezlift.PlanResult or an ezlift.ControlPath.)doc");
  m.def("load_path", [](const py::object& path) {
        const std::string file = pathArg(path, "path");
        py::gil_scoped_release release;
        return planner::loadPathRecord(file).path;
      }, py::arg("path"), "The control path of a path file (ezlift.ControlPath); the file is checked strictly.");
}

}  // namespace ezlift::python
