#pragma once
/// \file monte_carlo_protocol.h
/// The parameters of a Monte Carlo study (Wolek et al. 2024, Section 4): which scenarios, which
/// planners and checkers, which budgets, how feasibility is decided, and how the scenarios and
/// seeds of a study are derived from them. A protocol is stored as DIR/protocol.json; a run
/// resumes or merges only results of an identical protocol.
///
/// Derivation (identical on every machine): scenario k (0-based) of size N is
/// geometry::generateScenario with zones = N and seed scenarioSeed(S, N, k) (the paper's
/// generator options); every run on it (filter and trials, all planners and checkers) uses the
/// OMPL seed plannerSeed(...), so comparisons between configurations are paired. Order: by N as
/// listed, then k; shard i/n owns the scenarios at positions p with p mod n == i, with all their
/// trials; trials are ordered scenario, planner, checker, threads, as listed (docs/montecarlo.md).
///
/// Errors and threads: bad parameters throw ezlift::InputError naming the field (the CLI's flag
/// for arguments, the JSON key for protocol.json); every function is pure and thread-safe.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/plan.h"

namespace ezlift::study {

/// What a budget counts.
enum class BudgetUnit {
  kSeconds,    ///< wall-clock seconds (planner::PlanOptions::time_budget_s)
  kIterations  ///< termination-condition evaluations (planner::PlanOptions::iterations): deterministic
};

/// A computation budget as written on the command line ("0.5") and its value.
struct Budget {
  std::string key;     ///< the text as written: the key of the budget in trial records
  double value = 0.0;  ///< seconds or iterations, > 0 (an integer for iterations)
};

/// A planner of the study: an ezlift planner name (planner_factory.h), its motion validation and
/// its parameters. Written "NAME" (sound piece-wise motion checks) or "NAME+discrete" (OMPL's
/// discrete motion validator, the paper's set-up; "rrtstar+discrete" is the paper-style
/// baseline), then any number of ":KEY=VALUE" planner parameters as `ezlift plan --param` takes
/// them ("connect-rrtstar:coarse_astar=0:astar.weight=2"), so that configurations of one planner
/// are compared in one study, their trials side by side on the same scenarios and seeds.
struct PlannerVariant {
  std::string name;  ///< one of planner::plannerNames()
  planner::MotionValidation validation = planner::MotionValidation::kPieces;  ///< kDiscrete for "NAME+discrete"
  std::vector<planner::PlannerParam> params;  ///< the ":KEY=VALUE" parameters, in order (planner::PlanOptions::params)
};

/// Parses "NAME[+discrete][:KEY=VALUE]...". Throws InputError("<argument>", field, ...) for an
/// unknown planner or suffix, a space, '/' or ',' anywhere (the text is a study key and a list
/// item), an entry that is not KEY=VALUE, a key set twice, or parameters the planner refuses
/// (planner::checkPlannerParams, as `ezlift plan --param` would).
PlannerVariant parsePlannerVariant(const std::string& text, const std::string& field = "--planners");

/// True when one run at the largest budget gives every smaller budget's result as a prefix (see
/// docs/montecarlo.md): every planner except prmstar, whose roadmap grows in a second thread
/// while the main thread looks for solutions (timing-dependent, no prefix property), so prmstar
/// trials run once per budget.
bool budgetsFromOneRun(const std::string& planner_name);

/// Which scenarios a study's success rates are over.
enum class Feasibility {
  /// Those the reference run (filter_planner, filter_budget) solves; the trials of the others
  /// are recorded unplanned (the paper's protocol; protocol.json files without "feasibility").
  kReference,
  /// Those any run solves, the reference run or any trial at any budget: every trial is
  /// planned, so a hard scenario the reference run misses still counts if some configuration
  /// solves it ("feasibility": "any_solved").
  kAnySolved
};

/// Everything that defines a study (see the file comment); stored as DIR/protocol.json.
struct MonteCarloProtocol {
  std::vector<int> zones;                 ///< N values, each in [0, kMaxScenarioZones], distinct
  int scenarios = 50;                     ///< M scenarios per N, >= 1
  std::vector<Budget> budgets;            ///< distinct values, as listed (not necessarily sorted)
  BudgetUnit unit = BudgetUnit::kSeconds;  ///< what the budgets count
  std::vector<std::string> planners;      ///< planner variants as written ("rrtstar", "rrtstar+discrete")
  std::vector<std::string> checkers;      ///< "analytic" and/or "mesh"
  std::uint64_t seed = 1;                 ///< S, the study seed
  Budget filter_budget{"10", 10.0};       ///< budget of the feasibility reference run (same unit)
  std::string filter_planner = "connect-rrtstar";  ///< reference planner (analytic checker, sound motions)
  /// Which scenarios count (see Feasibility); a protocol.json without the key is kReference.
  Feasibility feasibility = Feasibility::kAnySolved;
  double max_error = 1e-3;                ///< mesh checker tolerance (LU)
  /// Zone model of the generated scenarios: "cardioid" (the paper's r_max 0.15) or "bez"
  /// (BezRange with the three numbers below; same placement). protocol.json holds the model
  /// keys only for "bez", so cardioid studies keep their files.
  std::string zone_model = "cardioid";
  double pursuer_range = 0.1;   ///< bez: R (LU), > 0
  double speed_ratio = 0.5;     ///< bez: μ ∈ (0, 1)
  double capture_radius = 0.0;  ///< bez: r (LU), ≥ 0
  /// Thread counts of the trials (planner::PlanOptions::threads), a study dimension like the
  /// planners: each in [1, planner::kMaxPlanThreads], distinct, as listed; any K > 1 requires
  /// every planner to be connect-rrtstar or rrtconnect. protocol.json holds "threads" only when
  /// it is not [1] (older studies' files unchanged). The filter run always uses 1 thread.
  std::vector<unsigned int> threads{1};

  /// The largest budget value.
  double maxBudget() const;
};

/// Parses a comma-separated budget list ("0.1,0.25,1"); keys keep the text as written. Throws
/// InputError("<argument>", field, ...) for an empty list, a value that is not a finite number
/// > 0 (an integer >= 1 for iterations), or two entries with the same value.
std::vector<Budget> parseBudgets(const std::string& text, BudgetUnit unit, const std::string& field = "--budgets");

/// Parses a comma-separated thread-count list ("1,2"); 0 is resolved here to this machine's
/// hardware threads (std::thread::hardware_concurrency, at most planner::kMaxPlanThreads), so
/// the protocol stores the resolved count. Throws InputError("<argument>", field, ...) for an
/// empty list, an entry that is not an integer in [0, kMaxPlanThreads], or two equal counts.
std::vector<unsigned int> parseThreadCounts(const std::string& text, const std::string& field = "--threads");

/// True when the planner variant runs on K > 1 threads (connect-rrtstar and rrtconnect).
bool runsOnThreads(const std::string& planner_variant);

/// Throws InputError("<argument>", "--FIELD", reason) unless the protocol is complete and valid
/// (planners known, checkers analytic|mesh, no duplicates, budgets as parseBudgets requires).
void validateProtocol(const MonteCarloProtocol& protocol);

/// JSON object text of the protocol (what DIR/protocol.json holds under "protocol").
std::string protocolToJson(const MonteCarloProtocol& protocol);
/// Parses and validates protocolToJson's output; throws InputError(source, field, reason).
MonteCarloProtocol protocolFromJson(const std::string& json_text, const std::string& source);
/// The first field in which two protocols differ ("" when they are identical).
std::string protocolDifference(const MonteCarloProtocol& a, const MonteCarloProtocol& b);

/// A deterministic slice of the study's scenarios: position p belongs to the shard when
/// p mod count == index.
struct Shard {
  int index = 0;  ///< i, 0 <= i < count
  int count = 1;  ///< n >= 1
};
/// Parses "i/n" with 0 <= i < n, n >= 1. Throws InputError("<argument>", "--shard", ...).
Shard parseShard(const std::string& text);
/// "i/n" (parseShard's input).
std::string shardToString(const Shard& shard);

/// One scenario of the study.
struct ScenarioRef {
  int zones = 0;                    ///< N
  int index = 0;                    ///< k, 0-based
  std::uint64_t scenario_seed = 0;  ///< generator seed
  std::uint32_t planner_seed = 1;   ///< OMPL seed of every run on this scenario, >= 1
};

/// Generator seed of scenario `index` (k) of size `zones` (N) in the study with seed S: a fixed
/// 64-bit mix of (S, N, k), identical on every machine.
std::uint64_t scenarioSeed(std::uint64_t study_seed, int zones, int index);
/// OMPL seed of every run on the scenario with that generator seed, in [1, 2^32 − 1] (OMPL
/// rejects 0).
std::uint32_t plannerSeed(std::uint64_t scenario_seed);

/// All scenarios of the study in order, or those of one shard.
std::vector<ScenarioRef> studyScenarios(const MonteCarloProtocol& protocol, const Shard& shard = {});
/// Scenario `index` (k) of size `zones` (N) of the study, with its seeds.
ScenarioRef scenarioRef(const MonteCarloProtocol& protocol, int zones, int index);
/// The scenario itself (paper's generator options, cardioid zones). Throws InputError when it
/// cannot be placed.
geometry::Scenario makeScenario(const ScenarioRef& ref);
/// The scenario with the protocol's zone model (as above otherwise).
geometry::Scenario makeScenario(const MonteCarloProtocol& protocol, const ScenarioRef& ref);
/// The protocol's zone model: nullptr for "cardioid" (the generator's default), else a BezRange.
std::shared_ptr<const geometry::RangeModel> protocolZoneRange(const MonteCarloProtocol& protocol);

/// Identifies a trial: one planner with one checker and one thread count on one scenario.
struct TrialKey {
  int zones = 0;        ///< N
  int scenario = 0;     ///< k, 0-based
  std::string planner;  ///< variant as written
  std::string checker;  ///< "analytic" or "mesh"
  unsigned int threads = 1;  ///< one of the protocol's thread counts
  /// Field-wise equality.
  bool operator==(const TrialKey& o) const {
    return zones == o.zones && scenario == o.scenario && planner == o.planner && checker == o.checker && threads == o.threads;
  }
};
/// "N/k/planner/checker", with "/tK" appended when threads K != 1: unique within a study.
std::string trialKeyString(const TrialKey& key);

/// The trials of the given scenarios, in study order.
std::vector<TrialKey> studyTrials(const MonteCarloProtocol& protocol, const std::vector<ScenarioRef>& scenarios);

}  // namespace ezlift::study
