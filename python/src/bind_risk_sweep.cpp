// The risk trade-off sweep (`ezlift risk`, study/risk_sweep.h), thinly: run or resume a sweep
// directory; its results are read back from DIR/pareto.json by ezlift/risk.py.
#include <pybind11/stl.h>

#include "bindings.h"
#include "ezlift/study/risk_sweep.h"

namespace ezlift::python {

void bindRiskSweep(py::module_& m) {
  m.def("_run_risk_sweep", [](const geometry::Scenario& scenario, const std::string& kind,
                              const std::vector<double>& levels, const std::string& planner,
                              const std::string& checker, double max_error, double time, int runs, int jobs,
                              long long seed, const py::object& dir, const py::object& program) {
        study::RiskSweepOptions o;
        o.scenario = scenario;
        o.scenario_source = "<scenario>";
        if (kind == "scales") {
          o.kind = study::RiskSweepKind::kScales;
        } else if (kind == "max_risks") {
          o.kind = study::RiskSweepKind::kMaxRisks;
        } else {
          throw InputError("<argument>", "kind", "must be 'scales' or 'max_risks'");
        }
        o.levels = levels;
        o.planner = planner;
        o.checker = checker;
        o.mesh_max_error = max_error;
        o.time_s = time;
        o.runs = runs;
        o.jobs = jobs;
        if (seed < 0 || seed > 4294967295LL) throw InputError("<argument>", "seed", "must be in [0, 4294967295]");
        o.seed = static_cast<std::uint32_t>(seed);
        o.out_dir = pathArg(dir, "dir");
        o.ezlift_executable = pathArg(program, "program");
        study::RiskSweepResult r;
        {
          py::gil_scoped_release release;
          r = study::runRiskSweep(o);
        }
        py::dict d;
        d["levels"] = r.levels.size();
        d["resumed_levels"] = r.resumed_levels;
        d["pareto_front"] = r.pareto_front;
        return d;
      }, py::arg("scenario"), py::arg("kind"), py::arg("levels"), py::arg("planner"), py::arg("checker"),
      py::arg("max_error"), py::arg("time"), py::arg("runs"), py::arg("jobs"), py::arg("seed"), py::arg("dir"),
      py::arg("program"));
}

}  // namespace ezlift::python
