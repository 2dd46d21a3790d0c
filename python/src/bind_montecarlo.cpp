// The Monte Carlo study, thinly: run (or resume) a study directory, read its checked records,
// summarise it (monte_carlo_study.h, monte_carlo_summary.h).
#include <pybind11/stl.h>

#include "bindings.h"
#include "ezlift/study/monte_carlo_protocol.h"
#include "ezlift/study/monte_carlo_study.h"
#include "ezlift/study/monte_carlo_summary.h"
#include "ezlift/study/monte_carlo_trial.h"

namespace ezlift::python {

void bindMonteCarlo(py::module_& m) {
  m.def("_run_study", [](const std::string& protocol_json, const py::object& dir, int jobs, const std::string& shard,
                         const py::object& program, bool reference_runs_only) {
        const study::MonteCarloProtocol protocol = study::protocolFromJson(protocol_json, "<argument>");
        study::StudyOptions s;
        s.dir = pathArg(dir, "dir");
        if (jobs < 1 || jobs > 256) throw InputError("<argument>", "jobs", "must be in [1, 256]");
        s.jobs = jobs;
        s.shard = study::parseShard(shard);
        s.reference_runs_only = reference_runs_only;
        if (program.is_none()) {
          if (jobs != 1) throw InputError("<argument>", "jobs", "in-process runs (no program) take jobs=1");
          s.executor = study::inProcessExecutor(protocol);
        } else {
          s.executor = study::childProcessExecutor(pathArg(program, "program"), {"montecarlo", "worker", s.dir});
        }
        study::StudyReport r;
        {
          py::gil_scoped_release release;
          r = study::runStudy(protocol, s);
        }
        py::dict d;
        d["trials_total"] = r.trials_total;
        d["trials_already_done"] = r.trials_already_done;
        d["trials_run"] = r.trials_run;
        d["filters_run"] = r.filters_run;
        d["infeasible_scenarios"] = r.infeasible_scenarios;
        d["failed_units"] = r.failed_units;
        d["trials_left"] = r.trials_left;
        d["trials_deferred"] = r.trials_deferred;
        d["wall_s"] = r.wall_s;
        return d;
      }, py::arg("protocol_json"), py::arg("dir"), py::arg("jobs"), py::arg("shard"), py::arg("program"),
        py::arg("reference_runs_only"));

  m.def("_read_study", [](const py::object& dir) {
        const std::string d = pathArg(dir, "dir");
        const auto [protocol, shard] = study::readStudyDirectory(d);
        const study::StudyRecords records = study::readStudyRecords(d);
        std::vector<std::string> trials, filters;
        for (const auto& t : records.trials) trials.push_back(study::trialToJsonLine(t));
        for (const auto& f : records.filters) filters.push_back(study::filterToJsonLine(f));
        const study::StudySummary summary = study::summarizeStudy(protocol, records.trials, records.filters, shard);
        return py::make_tuple(study::protocolToJson(protocol), study::shardToString(shard), trials, filters,
                              study::summaryTable(summary), study::summaryCsv(summary));
      }, py::arg("dir"));

}

}  // namespace ezlift::python
