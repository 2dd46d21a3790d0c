#pragma once
/// \file plan.h
/// Planning a minimum-time path through the engagement zones: a ProblemSetup (problem_setup.h),
/// a planner by name, the anytime budget, and the verified result.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ezlift/geometry/collision_checker.h"
#include "ezlift/geometry/control_path.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/planned_path.h"
#include "ezlift/planner/planner_factory.h"
#include "ezlift/planner/problem_setup.h"

namespace ezlift::planner {

/// Largest iteration budget accepted (time grows faster than linearly in it:
/// docs/benchmarks.md, "Planning time against the iteration budget").
inline constexpr std::uint64_t kMaxPlanIterations = 10000000;

/// Largest PlanOptions::threads accepted.
inline constexpr unsigned int kMaxPlanThreads = 256;

/// What PlanOptions::threads = 0 means for a portfolio planner: this machine's hardware threads
/// (std::thread::hardware_concurrency; on Linux at most the CPUs the process may run on, as
/// `nproc` counts them under taskset or a container's cpuset), at least 1 and at most
/// kMaxPlanThreads. Thread-safe.
unsigned int hardwarePlanThreads();

/// What planPath runs and for how long.
struct PlanOptions {
  /// One of plannerNames() (see planner_factory.h). The default is the strongest configuration
  /// (docs/benchmarks.md); "rrtstar" is the paper's planner.
  std::string planner = "connect-rrtstar";
  /// OMPL parameters, applied after ezlift's defaults for the planner.
  std::vector<PlannerParam> params;
  /// Computation budget (s of wall-clock time). Ignored when `iterations` is set.
  double time_budget_s = 1.0;
  /// Bound by planner iterations instead of time: the same seed then gives the same path.
  /// 1 ≤ iterations ≤ kMaxPlanIterations.
  std::optional<std::uint64_t> iterations;
  /// Seed of OMPL's random number generators. OMPL seeds its generators once per process
  /// (seedOmplOnce, ompl_seed.h): the first plan of a process takes this seed and later plans in
  /// the same process ignore theirs, so only the first plan of a process is reproducible from
  /// its seed.
  std::uint32_t seed = 1;
  /// kPieces (sound, the default) or the paper's discrete baseline.
  MotionValidation motion_validation = MotionValidation::kPieces;
  /// Keep every improving solution as a path (needed to verify the cost history).
  bool keep_intermediate_paths = false;
  /// End the run at the first solution the planner reports (a feasibility check: the budget
  /// is then an upper bound, not spent in full by anytime planners).
  bool stop_at_first_solution = false;
  /// Independent searches at once (docs/planners.md, "Threads"). 0 (the default): one per
  /// hardware thread (hardwarePlanThreads) for connect-rrtstar and rrtconnect, 1 for the others.
  /// 1: plans on the calling thread, the reproducible set-up (with `iterations` and a seed, the
  /// same path on every machine). K in [2, kMaxPlanThreads] runs K members of connect-rrtstar or
  /// rrtconnect on K threads, each with its own ProblemSetup (sharing `checker`), random numbers
  /// and the whole budget (time, or `iterations` each), and returns the cheapest path that passes
  /// the final re-check and verifier (ties: the lowest member); the other planners refuse K > 1.
  /// With `iterations`, the first plan of a process is reproducible from (seed, K), so the
  /// default's path depends on the machine's hardware threads (PlanResult::threads records K);
  /// with a time budget and K > 1 it is not. stop_at_first_solution: under a time budget the
  /// first path of any member ends all; under `iterations` each member stops at its own.
  unsigned int threads = 0;
};

/// One point of the anytime cost history.
struct CostSample {
  double time_s = 0.0;  ///< since the start of planning
  double length = 0.0;  ///< LU
  /// Evaluations of the termination condition so far (the unit of PlanOptions::iterations): a
  /// run bounded by `iterations` >= this value reaches the same solution with the same seed.
  std::uint64_t iteration = 0;
};

/// What planPath found, with its provenance and costs.
struct PlanResult {
  /// True iff `path` reaches the goal exactly, was re-checked piece by piece and passed verifyPath.
  bool solved = false;
  /// The path when solved; when a candidate path was found but rejected by the final re-check
  /// or the verifier, that candidate (for diagnosis); otherwise empty.
  geometry::ControlPath path;
  /// The same path as the pieces the planner validated (see PlannedPath::pieces).
  std::vector<geometry::MotionPiece> path_pieces;
  double length = 0.0;          ///< LU (= flight time at v = 1)
  std::optional<double> first_solution_s;  ///< s until the planner's first solution, if any
  std::vector<CostSample> cost_history;    ///< every improvement reported by the planner
  std::vector<PlannedPath> intermediate_paths;  ///< with keep_intermediate_paths
  std::uint64_t state_checks = 0;   ///< state validity queries (all threads' together)
  std::uint64_t motion_checks = 0;  ///< motion checks (edges)
  std::uint64_t piece_checks = 0;   ///< piece queries inside motion checks
  double planning_s = 0.0;       ///< wall-clock time spent in the planner
  /// Evaluations of the termination condition during the run (with PlanOptions::threads > 1: the
  /// most any one member made; each member is bounded by `iterations` on its own).
  std::uint64_t iterations = 0;
  geometry::VerificationReport verification;  ///< of the returned path (when one was found)
  std::string planner;  ///< PlanOptions::planner
  std::string checker;  ///< CollisionChecker::name() of the checker used
  unsigned int threads = 1;  ///< the searches that ran (PlanOptions::threads, 0 resolved)
  /// Why the result is not solved (empty when solved).
  std::string message;
};

/// Plans from the scenario's start to *exactly* its goal (position and heading; heading free
/// when the goal heading is null) with the chosen planner, validating states and motions with
/// `checker`: a ProblemSetup(scenario, checker, options.motion_validation), the planner from its
/// makePlanner, solved within the budget. The returned path is re-checked piece by piece in its
/// own direction and passes the independent verifier (verifyPath) or the result is not solved.
/// Throws InputError for bad options, file "<argument>", the field named after PlanOptions
/// ("PlanOptions::planner", "PlanOptions::params", "PlanOptions::time_budget_s": finite and > 0,
/// "PlanOptions::iterations": in [1, kMaxPlanIterations], "PlanOptions::threads": at most
/// kMaxPlanThreads, and above 1 only for connect-rrtstar and rrtconnect), and as the ProblemSetup constructor
/// for the scenario (validateScenario, endpoints inside a zone, a start or fixed-heading goal that
/// `checker` reports in collision, e.g. a mesh checker with a huge max_error).
///
/// Thread-safety: each call builds its own ProblemSetup and planner and only reads `checker`, but
/// seeds OMPL's process-wide sequence (seedOmplOnce; see PlanOptions::seed), so concurrent
/// random planners give interleaving-dependent paths (check answers are unaffected): run parallel
/// plans in separate processes for reproducible results. Leaves OMPL's log level alone. With
/// PlanOptions::threads = K > 1 the call starts K − 1 threads and joins them before it returns
/// (also when it throws: a member's exception stops the others and is rethrown); the K planners,
/// their samplers and random generators are made on the calling thread in member order, so
/// OMPL's sequence is drawn from in a fixed order.
PlanResult planPath(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                    const PlanOptions& options = {});

/// The acceptance test planPath applies to the path it returns: every piece the planner validated
/// (PlannedPath::pieces, each from its own exact start state) re-checked in its own (forward)
/// direction with `checker`, then the independent verifier on PlannedPath::controls. Returns an
/// empty string when the path is accepted, otherwise why not (one line). Thread-safe if
/// `checker` is.
std::string checkPlannedPath(const PlannedPath& path, const geometry::Scenario& scenario,
                             const geometry::CollisionChecker& checker,
                             geometry::VerificationReport* report = nullptr);

/// The same for a bare control sequence (e.g. read from a path file): its own pieces,
/// re-integrated from its start, re-checked with `checker`, then the verifier. Stricter than
/// the overload above: re-integration moves the pieces' junctions by rounding, and a
/// conservative checker may tell a merged piece from the validated ones it replaced.
std::string checkPlannedPath(const geometry::ControlPath& path, const geometry::Scenario& scenario,
                             const geometry::CollisionChecker& checker,
                             geometry::VerificationReport* report = nullptr);

}  // namespace ezlift::planner
