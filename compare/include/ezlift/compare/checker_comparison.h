#pragma once
/// \file checker_comparison.h
/// Analytic against mesh collision checking on the same random queries: confusion matrix,
/// clearance of the mesh-only hits, the analytic-only hits (misses of the mesh) and the time per
/// query of each checker. The engine behind `ezlift compare`.
///
/// Timing: each query of each checker is timed on its own (std::chrono::steady_clock, analytic
/// and mesh alternating), the cost of one now() call included (timer_overhead_ns reports it;
/// nothing is subtracted); `batch_mean` comes from a second pass over the whole batch. Method:
/// docs/compare.md. Single-threaded.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ezlift/compare/query_sampling.h"
#include "ezlift/geometry/collision_checker.h"
#include "ezlift/geometry/collision_result.h"
#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/geometry/motion_piece.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/meshes/mesh_io.h"
#include "ezlift/meshes/mesh_world.h"

namespace ezlift::compare {

/// Counts of the four outcomes ("hit" = not free).
struct Confusion {
  std::uint64_t both_free = 0;      ///< free for both checkers
  std::uint64_t both_hit = 0;       ///< hit for both checkers
  std::uint64_t mesh_only = 0;      ///< mesh hit, analytic free: the mesh's conservative margin
  std::uint64_t analytic_only = 0;  ///< analytic hit, mesh free: a collision the mesh missed
  /// Number of queries counted.
  std::uint64_t total() const { return both_free + both_hit + mesh_only + analytic_only; }
};

/// Distribution of per-query times (ns).
struct TimingSummary {
  double median = 0.0;  ///< ns
  double p95 = 0.0;     ///< ns, 95th percentile (nearest rank)
  double mean = 0.0;    ///< ns
  double batch_mean = 0.0;  ///< from the whole-batch pass (see the file comment)
};

/// Median, 95th percentile (nearest rank) and mean of `samples_ns`; all 0 when empty.
TimingSummary summarizeTimes(std::vector<double> samples_ns);

/// A query the analytic checker found hit and the mesh free. For a state query `query.start` is
/// the state and `query.length` is 0.
struct DisagreementCase {
  geometry::MotionPiece query;         ///< the query (lifted frame: x, y LU; ψ rad)
  geometry::CollisionResult analytic;  ///< the analytic answer (zone, arc length of the hit)
};

/// The outcome over one batch of queries of one kind.
struct QueryStats {
  std::size_t count = 0;  ///< queries in the batch
  Confusion confusion;    ///< outcomes of the batch
  /// Largest analytic clearance (LU, see analytic_clearance.h) among the mesh-only hits; none
  /// when there are none.
  std::optional<double> max_mesh_only_clearance;
  /// The query with that clearance.
  std::optional<geometry::MotionPiece> max_mesh_only_query;
  /// The bound the clearances are checked against (LU).
  double clearance_bound = 0.0;
  /// Every mesh-only clearance ≤ clearance_bound.
  bool clearance_within_bound() const {
    return !max_mesh_only_clearance || *max_mesh_only_clearance <= clearance_bound;
  }
  /// Analytic-only hits, in query order, at most CompareOptions::max_listed_cases of them
  /// (confusion.analytic_only is the full count).
  std::vector<DisagreementCase> analytic_only_cases;
  TimingSummary analytic_ns;  ///< per-query time of the analytic checker (ns)
  TimingSummary mesh_ns;      ///< per-query time of the mesh world (ns)
  /// Motions only: how many pieces reach the heading seam (onHeadingSeam).
  std::size_t seam_pieces = 0;
  /// Motions only: the confusion matrix of the pieces on the seam, and per turn (index
  /// static_cast<int>(Turn): Left, Straight, Right) with the largest mesh-only clearance of each.
  Confusion seam_confusion;
  Confusion by_turn[3];  ///< motions only: confusion per turn (Left, Straight, Right)
  /// Motions only: largest mesh-only clearance (LU) per turn, none when there is none.
  std::optional<double> by_turn_max_mesh_only_clearance[3];
};

/// Answers every state with both checkers and compares. `zones` are the analytic zones (for the
/// clearances). Thread-compatible (single-threaded, const checkers).
QueryStats compareStates(const geometry::CollisionChecker& analytic, const geometry::CollisionChecker& mesh,
                         const std::vector<geometry::LiftedState>& states,
                         const std::vector<geometry::EngagementZone>& zones, double clearance_bound,
                         std::size_t max_listed_cases = 1000);

/// Same for motion pieces.
QueryStats compareMotions(const geometry::CollisionChecker& analytic, const geometry::CollisionChecker& mesh,
                          const std::vector<geometry::MotionPiece>& pieces,
                          const std::vector<geometry::EngagementZone>& zones, double clearance_bound,
                          std::size_t max_listed_cases = 1000);

/// Median wall-clock cost (ns) of one steady_clock::now() call, measured back to back.
double timerOverheadNs();

/// Builds the mesh world compared at one max-error over the scenario's zones and domain;
/// `options.max_error` is that max-error. May throw (InputError naming its own file and field).
using MeshWorldBuilder = std::function<std::unique_ptr<meshes::MeshWorld>(
    const std::vector<geometry::EngagementZone>& zones, const geometry::Domain& domain,
    const meshes::MeshWorldOptions& options)>;

/// A MeshWorldBuilder of zone meshes given by the caller instead of ezlift's: the mesh named
/// meshes::zoneMeshName(i) ("ez_<i>") stands for zone i, as `ezlift mesh` names them (e.g.
/// meshes::importMeshes of its file). Each call builds a world over the domain holding them in
/// zone order as external obstacles (2π-periodic, as MeshWorld treats them); the options'
/// max_error only sets the bound they are held to. The call throws InputError(source, "<file>",
/// ...) for a mesh that is no zone's, a zone's mesh given twice or missing, and MeshError for a
/// mesh MeshWorld::addObstacle rejects.
MeshWorldBuilder givenMeshWorlds(std::vector<meshes::NamedMesh> zone_meshes, std::string source);

/// Facts about one mesh world of a sweep.
struct MeshSummary {
  double max_error = 0.0;          ///< requested (LU)
  double error_bound = 0.0;        ///< largest proven bound over the zones (≤ max_error; LU)
  std::size_t triangles = 0;       ///< over all zones
  double build_s = 0.0;            ///< s of wall-clock time to build the world
  double helix_chord_error = 0.0;  ///< LU, MeshWorldOptions
};

/// One point of the accuracy/speed trade-off curve.
struct ComparisonEntry {
  MeshSummary mesh;    ///< the mesh world compared
  QueryStats states;   ///< state queries
  QueryStats motions;  ///< motion-piece queries
};

/// What to compare.
struct CompareOptions {
  /// One entry per value (LU), in order. Each finite and > 0.
  std::vector<double> max_errors{1e-3};
  std::size_t states = 10000;   ///< state queries (≤ 10^8)
  std::size_t motions = 10000;  ///< motion-piece queries (≤ 10^8)
  std::uint64_t seed = 1;       ///< seed of the query sampling (query_sampling.h)
  /// Motion sampling; turn_radius is taken from the scenario's vehicle.
  double max_motion_length = kDefaultMaxMotionLength;
  double seam_fraction = 0.125;  ///< see MotionSamplingOptions::seam_fraction
  std::size_t max_listed_cases = 1000;  ///< analytic-only cases kept per batch
};

/// Throws ezlift::InputError("<argument>", "--FLAG", reason) for invalid options: no max-error,
/// a max-error not finite or ≤ 0, more than 10^8 states or motions, a max length not finite or
/// not in (0, 1e6], a seam fraction outside [0, 1]. (A max-error finer than the mesher can reach
/// for the scenario's zones is reported by compareCheckers.)
void validateCompareOptions(const CompareOptions& options);

/// Samples the queries once (the same for every max-error) and compares the analytic checker
/// with a mesh world per max-error: the conservative one, meshes::makeMeshWorld(zones, domain,
/// options, "<scenario>") (checker_factory.h). Clearances of mesh-only hits are checked against
/// the mesh's proven error_bound (states; ≤ max_error) and meshPieceClearanceBound(error_bound,
/// ...) (motions). `progress`, when set, receives one line per finished step. Throws InputError
/// for bad options (a max-error the mesher refuses is reported on field "--max-error") and for a
/// scenario too large to mesh (field "zones").
std::vector<ComparisonEntry> compareCheckers(const geometry::Scenario& scenario, const CompareOptions& options,
                                             void (*progress)(const std::string&) = nullptr);

/// The same against the worlds `build_mesh_world` returns (called once per max-error, its
/// wall-clock time reported as build_s) instead of the conservative ones: how a caller compares
/// meshes of its own, e.g. the tests' deliberately non-conservative ones that make analytic-only
/// hits appear. error_bound and the clearance bounds stay those of the conservative zone meshes
/// at each max-error (what the compared world is held to). Precondition: the builder returns a
/// world (std::invalid_argument for nullptr); its exceptions propagate.
std::vector<ComparisonEntry> compareCheckers(const geometry::Scenario& scenario, const CompareOptions& options,
                                             const MeshWorldBuilder& build_mesh_world,
                                             void (*progress)(const std::string&) = nullptr);

}  // namespace ezlift::compare
