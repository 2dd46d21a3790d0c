#include "ezlift/compare/checker_comparison.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "ezlift/compare/analytic_clearance.h"
#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/io/input_error.h"
#include "ezlift/meshes/cardioid_mesher.h"
#include "ezlift/meshes/checker_factory.h"
#include "ezlift/meshes/zone_meshes.h"

namespace ezlift::compare {

using geometry::CollisionChecker;
using geometry::CollisionResult;
using geometry::LiftedState;
using geometry::MotionPiece;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kMaxQueries = 100000000;

// Keeps the whole-batch timing loops' results observable.
volatile std::size_t g_sink = 0;

double nsBetween(Clock::time_point a, Clock::time_point b) {
  return static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(b - a).count());
}

// Runs both checkers on every query (alternating, each timed alone) and fills the stats.
// `clearance` computes the analytic clearance of a query (only called for mesh-only hits).
// `tally(i, outcome, clearance)` is told each query's outcome (0 both free, 1 both hit, 2 mesh
// only, 3 analytic only) and, for mesh-only hits, the clearance.
template <typename Query, typename Ask, typename Clearance, typename AsPiece, typename Tally>
QueryStats compareAll(const CollisionChecker& analytic, const CollisionChecker& mesh, const std::vector<Query>& queries,
                      double clearance_bound, std::size_t max_cases, Ask&& ask, Clearance&& clearance,
                      AsPiece&& as_piece, Tally&& tally) {
  QueryStats stats;
  stats.count = queries.size();
  stats.clearance_bound = clearance_bound;
  std::vector<double> t_analytic, t_mesh;
  t_analytic.reserve(queries.size());
  t_mesh.reserve(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Query& q = queries[i];
    const auto t0 = Clock::now();
    const CollisionResult a = ask(analytic, q);
    const auto t1 = Clock::now();
    const CollisionResult m = ask(mesh, q);
    const auto t2 = Clock::now();
    t_analytic.push_back(nsBetween(t0, t1));
    t_mesh.push_back(nsBetween(t1, t2));
    if (a.free && m.free) {
      ++stats.confusion.both_free;
      tally(i, 0, 0.0);
    } else if (!a.free && !m.free) {
      ++stats.confusion.both_hit;
      tally(i, 1, 0.0);
    } else if (!m.free) {
      ++stats.confusion.mesh_only;
      const double c = clearance(q);
      if (!stats.max_mesh_only_clearance || c > *stats.max_mesh_only_clearance) {
        stats.max_mesh_only_clearance = c;
        stats.max_mesh_only_query = as_piece(q);
      }
      tally(i, 2, c);
    } else {
      ++stats.confusion.analytic_only;
      if (stats.analytic_only_cases.size() < max_cases) stats.analytic_only_cases.push_back({as_piece(q), a});
      tally(i, 3, 0.0);
    }
  }
  stats.analytic_ns = summarizeTimes(std::move(t_analytic));
  stats.mesh_ns = summarizeTimes(std::move(t_mesh));
  // Whole-batch pass per checker: no clock reads between queries.
  if (!queries.empty()) {
    const auto batch = [&](const CollisionChecker& checker) {
      std::size_t hits = 0;
      const auto t0 = Clock::now();
      for (const Query& q : queries) hits += ask(checker, q).free ? 0 : 1;
      const auto t1 = Clock::now();
      g_sink = hits;
      return nsBetween(t0, t1) / static_cast<double>(queries.size());
    };
    stats.analytic_ns.batch_mean = batch(analytic);
    stats.mesh_ns.batch_mean = batch(mesh);
  }
  return stats;
}

void count(Confusion& c, int outcome) {
  switch (outcome) {
    case 0: ++c.both_free; break;
    case 1: ++c.both_hit; break;
    case 2: ++c.mesh_only; break;
    default: ++c.analytic_only; break;
  }
}

MotionPiece stateAsPiece(const LiftedState& s) {
  MotionPiece p;
  p.start = s;
  p.length = 0.0;
  return p;
}

}  // namespace

TimingSummary summarizeTimes(std::vector<double> samples) {
  TimingSummary out;
  if (samples.empty()) return out;
  std::sort(samples.begin(), samples.end());
  const std::size_t n = samples.size();
  // Nearest rank: the ceil(q·n)-th smallest value.
  const auto rank = [n](double q) {
    const auto r = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
    return std::min(n - 1, r == 0 ? 0 : r - 1);
  };
  out.median = samples[rank(0.5)];
  out.p95 = samples[rank(0.95)];
  out.mean = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(n);
  return out;
}

QueryStats compareStates(const CollisionChecker& analytic, const CollisionChecker& mesh,
                         const std::vector<LiftedState>& states, const std::vector<geometry::EngagementZone>& zones,
                         double clearance_bound, std::size_t max_listed_cases) {
  return compareAll(
      analytic, mesh, states, clearance_bound, max_listed_cases,
      [](const CollisionChecker& c, const LiftedState& s) { return c.checkState(s); },
      [&zones](const LiftedState& s) { return stateClearance(s, zones); }, stateAsPiece,
      [](std::size_t, int, double) {});
}

QueryStats compareMotions(const CollisionChecker& analytic, const CollisionChecker& mesh,
                          const std::vector<MotionPiece>& pieces, const std::vector<geometry::EngagementZone>& zones,
                          double clearance_bound, std::size_t max_listed_cases) {
  Confusion seam, by_turn[3];
  std::optional<double> by_turn_clearance[3];
  std::size_t seam_pieces = 0;
  QueryStats stats = compareAll(
      analytic, mesh, pieces, clearance_bound, max_listed_cases,
      [](const CollisionChecker& c, const MotionPiece& p) { return c.checkPiece(p); },
      [&zones](const MotionPiece& p) { return pieceClearance(p, zones); }, [](const MotionPiece& p) { return p; },
      [&](std::size_t i, int outcome, double clearance) {
        const int t = static_cast<int>(pieces[i].turn);
        count(by_turn[t], outcome);
        if (outcome == 2 && (!by_turn_clearance[t] || clearance > *by_turn_clearance[t])) {
          by_turn_clearance[t] = clearance;
        }
        if (onHeadingSeam(pieces[i])) {
          ++seam_pieces;
          count(seam, outcome);
        }
      });
  stats.seam_pieces = seam_pieces;
  stats.seam_confusion = seam;
  for (int t = 0; t < 3; ++t) {
    stats.by_turn[t] = by_turn[t];
    stats.by_turn_max_mesh_only_clearance[t] = by_turn_clearance[t];
  }
  return stats;
}

double timerOverheadNs() {
  std::vector<double> d;
  d.reserve(2001);
  for (int i = 0; i < 2001; ++i) {
    const auto a = Clock::now();
    const auto b = Clock::now();
    d.push_back(nsBetween(a, b));
  }
  return summarizeTimes(std::move(d)).median;
}

MeshWorldBuilder givenMeshWorlds(std::vector<meshes::NamedMesh> zone_meshes, std::string source) {
  auto given = std::make_shared<const std::vector<meshes::NamedMesh>>(std::move(zone_meshes));
  return [given, source = std::move(source)](const std::vector<geometry::EngagementZone>& zones,
                                             const geometry::Domain& domain, const meshes::MeshWorldOptions& options) {
    // Zone i's mesh is the one named zoneMeshName(i) ("ez_<i>"), as `ezlift mesh` names them.
    const std::vector<const meshes::NamedMesh*> of_zone =
        meshes::zoneMeshesByIndex(*given, zones.size(), source, "<file>", meshes::OtherMeshNames::kRefuse);
    auto world = std::make_unique<meshes::MeshWorld>(std::vector<geometry::EngagementZone>{}, domain, options);
    for (const meshes::NamedMesh* m : of_zone) world->addObstacle(m->name, m->mesh);
    return world;
  };
}

void validateCompareOptions(const CompareOptions& o) {
  if (o.max_errors.empty()) throw InputError("<argument>", "--max-error", "needs at least one value");
  for (double e : o.max_errors) {
    if (!(std::isfinite(e) && e > 0.0)) {
      std::ostringstream msg;
      msg << "every value must be a finite number > 0 (got " << e << ")";
      throw InputError("<argument>", "--max-error", msg.str());
    }
  }
  if (o.states > kMaxQueries) throw InputError("<argument>", "--states", "must be at most 100000000");
  if (o.motions > kMaxQueries) throw InputError("<argument>", "--motions", "must be at most 100000000");
  if (!(std::isfinite(o.max_motion_length) && o.max_motion_length > 0.0 && o.max_motion_length <= 1e6)) {
    throw InputError("<argument>", "--max-length", "must be a finite number of LU in (0, 1e6]");
  }
  if (!(o.seam_fraction >= 0.0 && o.seam_fraction <= 1.0)) {
    throw InputError("<argument>", "--seam-fraction", "must be in [0, 1]");
  }
}

std::vector<ComparisonEntry> compareCheckers(const geometry::Scenario& scenario, const CompareOptions& options,
                                             void (*progress)(const std::string&)) {
  const MeshWorldBuilder conservative = [](const std::vector<geometry::EngagementZone>& zones,
                                           const geometry::Domain& domain, const meshes::MeshWorldOptions& o) {
    return meshes::makeMeshWorld(zones, domain, o, "<scenario>");
  };
  return compareCheckers(scenario, options, conservative, progress);
}

std::vector<ComparisonEntry> compareCheckers(const geometry::Scenario& scenario, const CompareOptions& options,
                                             const MeshWorldBuilder& build_mesh_world,
                                             void (*progress)(const std::string&)) {
  validateCompareOptions(options);
  const auto say = [progress](const std::string& line) {
    if (progress) progress(line);
  };
  const geometry::AnalyticChecker analytic(scenario.zones, scenario.domain);
  const std::vector<LiftedState> states = sampleStates(scenario.domain, options.states, options.seed);
  MotionSamplingOptions motion_options;
  motion_options.max_length = options.max_motion_length;
  motion_options.turn_radius = scenario.vehicle.turn_radius;
  motion_options.seam_fraction = options.seam_fraction;
  const std::vector<MotionPiece> pieces =
      sampleMotions(scenario.domain, options.motions, options.seed, motion_options);
  double r_max = 0.0;
  for (const auto& z : scenario.zones) r_max = std::max(r_max, z.maxRange());

  std::vector<ComparisonEntry> entries;
  for (double max_error : options.max_errors) {
    ComparisonEntry entry;
    meshes::MeshWorldOptions world_options;
    world_options.max_error = max_error;
    entry.mesh.max_error = max_error;
    entry.mesh.helix_chord_error = world_options.helix_chord_error;
    // The proven bounds (meshing again is cheap next to the BVHs; not part of build_s).
    try {
      for (const auto& z : scenario.zones) {
        entry.mesh.error_bound =
            std::max(entry.mesh.error_bound, meshes::meshZone(z, meshes::ZoneMeshOptions{max_error}).error_bound);
      }
    } catch (const std::invalid_argument& e) {
      throw InputError("<argument>", "--max-error", e.what());
    }
    const auto t0 = Clock::now();
    const std::unique_ptr<meshes::MeshWorld> world = build_mesh_world(scenario.zones, scenario.domain, world_options);
    entry.mesh.build_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!world) throw std::invalid_argument("compareCheckers: the mesh world builder returned no world");
    entry.mesh.triangles = world->triangleCount();
    {
      std::ostringstream msg;
      msg << "mesh max_error " << max_error << ": " << entry.mesh.triangles << " triangles, built in "
          << entry.mesh.build_s << " s";
      say(msg.str());
    }
    entry.states = compareStates(analytic, *world, states, scenario.zones, entry.mesh.error_bound,
                                 options.max_listed_cases);
    say("  states done");
    const double motion_bound = meshPieceClearanceBound(entry.mesh.error_bound, world_options, r_max);
    entry.motions = compareMotions(analytic, *world, pieces, scenario.zones, motion_bound, options.max_listed_cases);
    say("  motions done");
    entries.push_back(std::move(entry));
  }
  return entries;
}

}  // namespace ezlift::compare
