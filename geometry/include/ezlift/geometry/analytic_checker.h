#pragma once
/// \file analytic_checker.h
/// The analytic collision checker: exact state checks and certified piece checks against a set
/// of engagement zones and the operating domain.

#include <memory>
#include <vector>

#include "ezlift/geometry/analytic_piece_check.h"
#include "ezlift/geometry/checker_kind.h"
#include "ezlift/geometry/collision_checker.h"
#include "ezlift/geometry/collision_result.h"
#include "ezlift/geometry/domain.h"
#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/motion_piece.h"
#include "ezlift/geometry/planar_grid.h"

namespace ezlift::geometry {

class ZoneStateIndex;  // internal (geometry/src/zone_state_index.h)

/// Answers "is this state / this piece free?" exactly (states) or certifiably (pieces; see
/// analytic_piece_check.h). Zones are indexed in the order given. A uniform grid over the zones'
/// conservative discs keeps the cost per query near-constant in the number of zones.
/// Immutable after construction; all queries are const and thread-safe.
class AnalyticChecker final : public CollisionChecker {
 public:
  /// Builds the zone grid. `zones` (lifted frame, LU) may be empty; `domain` is the closed
  /// operating rectangle (LU). Preconditions (not checked): options.tolerance > 0, max_evaluations > 0.
  AnalyticChecker(std::vector<EngagementZone> zones, Domain domain,
                  AnalyticCheckOptions options = {});

  /// The zones, in the order given (zone indices in results refer to it).
  const std::vector<EngagementZone>& zones() const { return zones_; }
  /// The closed operating domain (LU).
  const Domain& domain() const { return domain_; }
  /// The options of the certified piece checks.
  const AnalyticCheckOptions& options() const { return options_; }

  /// Index of the first zone (lowest index) whose closed solid contains the state, or −1: the
  /// first i with zones()[i].contains(state), computed by a per-model fast test
  /// (docs/zone_models.md, "The state check"). Does not look at the domain.
  int zoneContaining(const LiftedState& state) const;
  /// Free = finite, inside the domain and in no zone.
  CollisionResult checkState(const LiftedState& state) const override;
  /// Free = the whole piece is inside the domain and threatened by no zone. On a hit, reports
  /// the zone whose threat begins earliest along the piece (domain exits take part in the same
  /// ordering).
  CollisionResult checkPiece(const MotionPiece& piece) const override;
  /// checkPiece(piece).free, sooner: the first zone found to threaten the piece ends the query,
  /// each zone is asked with pieceAvoidsZone, and a turn's candidates come from its arc's own
  /// box instead of its whole turning circle's.
  bool isPieceFree(const MotionPiece& piece) const override;
  std::string name() const override { return checkerKindName(CheckerKind::kAnalytic); }

  /// Indices (increasing) of every zone whose conservative disc comes within `margin` LU of the
  /// planar bounding box of `piece` (for a turn, its whole turning circle's): a superset of the
  /// zones that can threaten the piece or come within `margin` of it. The grid's broadphase.
  std::vector<int> zonesNearPiece(const MotionPiece& piece, double margin) const;

 private:
  /// Calls visit(i) once for every zone whose grid cells meet the box, while visit returns true.
  template <typename Visitor>
  void forCandidates(double x_min, double x_max, double y_min, double y_max, Visitor&& visit) const;

  std::vector<EngagementZone> zones_;
  Domain domain_;
  AnalyticCheckOptions options_;
  // The pieces' grid: zone indices over the zones' disc boxes (rounded outwards), and each
  // zone's cell range (a zone is visited only in the first query cell it shares).
  PlanarGridLayout grid_;
  PlanarCellLists<int> cells_;
  std::vector<PlanarCellRange> zone_cells_;
  // The state queries' own grid and per-model tests (shared: immutable).
  std::shared_ptr<const ZoneStateIndex> state_index_;
};

}  // namespace ezlift::geometry
