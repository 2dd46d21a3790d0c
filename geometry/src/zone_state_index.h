#pragma once
/// \file zone_state_index.h
/// (Internal.) The analytic checker's state query: the lowest-index zone whose closed solid
/// contains a lifted state, answered exactly as EngagementZone::contains answers it, by a
/// per-model fast test without libm calls that hands the rare near-boundary case to contains.
///
/// Each model with a fast test (cardioid, BEZ, table, and any of them inside ScaledRange)
/// evaluates a quantity whose sign is that of g = ρ(α) − d, with a proven bound on how far the
/// computed value can be from the exact one (docs/zone_models.md, "The state check"). It decides
/// only when the computed g is further than T = 2⁻³⁰(ρ_max + σ) (σ the slope bound) from 0: there
/// both the fast test and contains (whose own rounding is below 2⁻⁴⁸(ρ_max + σ)) agree with the
/// exact d ≤ ρ(α), so the answer is contains' answer. Closer than T, and for other models,
/// contains decides. Hence firstContaining(s) is the lowest i with zones[i].contains(s), for every
/// input (the disc reject and the grid are inflated by 2⁻⁴⁰ relative, so they never drop a state
/// contains would accept).
///
/// Immutable after construction, thread-safe. Keeps copies of the zones (which share the models).

#include <cstdint>
#include <map>
#include <vector>

#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/planar_grid.h"
#include "ezlift/geometry/table_range.h"

namespace ezlift::geometry {

class ZoneStateIndex {
 public:
  explicit ZoneStateIndex(std::vector<EngagementZone> zones);

  /// Index of the first zone (lowest index) whose closed solid contains the state, or −1;
  /// equal to the first i with zones[i].contains(state) (NaN anywhere: as contains answers).
  int firstContaining(const LiftedState& state) const;

  /// How each zone is tested (for tests and benchmarks).
  enum class Kind : std::int32_t { kContains = 0, kCardioid = 1, kBez = 2, kTable = 3 };
  /// The test used for zone i.
  Kind kind(int zone) const { return kinds_[static_cast<std::size_t>(zone)]; }

  /// One zone's fast test on the offsets (dx, dy) = p − c with D2 = dx² + dy² (as computed) and
  /// (c, s) ≈ (cos ψ, sin ψ): 1 inside, 0 outside, −1 undecided (contains must decide).
  /// Exposed for the white-box tests.
  int fastTest(int zone, double dx, double dy, double c, double s) const;

 private:
  // One zone in one grid cell: 64 bytes, everything the fast test needs.
  struct Entry {
    double cx, cy;  // centre (LU)
    double r2;      // (ρ_max (1 + 2⁻⁴⁰))², +∞ when that would overflow
    double p0, p1, p2;  // the model's constants (see zone_state_index.cpp)
    std::int32_t zone;
    Kind kind;
    std::int32_t table;  // index into tables_ (Kind::kTable)
    std::int32_t unused;
  };
  struct Table {
    const double* rho;  // the samples (owned by the TableRange, which zones_ keeps alive)
    double inv_step;    // (K − 1)/π
    std::int32_t last;  // K − 1
    std::vector<double> bounds;  // per angle bucket j: min and max of ρ over it (widened), unscaled
  };

  std::int32_t tableIndex(const TableRange& model, std::map<const TableRange*, std::int32_t>& known);
  int decide(const Entry& e, double dx, double dy, double d2, double c, double s) const;
  int firstContainingSlow(const LiftedState& state, std::size_t cell) const;

  std::vector<EngagementZone> zones_;
  std::vector<Kind> kinds_;
  std::vector<Entry> by_zone_;  // one Entry per zone (fastTest)
  std::vector<Table> tables_;
  std::vector<double> buckets_;  // the table test's angle buckets: β_j, cos β_j, sin β_j
  // Square cells (side: the largest inflated disc box's half-width) over the union of the
  // inflated disc boxes; each cell lists its entries in increasing zone order.
  PlanarGridLayout grid_;
  PlanarCellLists<Entry> cells_;
};

}  // namespace ezlift::geometry
