#pragma once
/// \file analytic_piece_check.h
/// Certified analytic collision checks of one motion piece against one engagement zone and
/// against the operating domain.
///
/// Guarantee (for any RangeModel satisfying its documented bounds): a piece reported free has a
/// clearance d − ρ of at least `tolerance` wherever d ≤ ρ_max, so a collision is never missed
/// and the answer is robust to rounding of that size; a piece that comes within about
/// `tolerance` of a zone without entering it may be reported hit. Past `max_evaluations` a
/// piece is reported hit (conservative), so the check never hangs. The soundness proof:
/// docs/design_notes.md, "analytic_piece_check.h".

#include "ezlift/geometry/collision_result.h"
#include "ezlift/geometry/domain.h"
#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/geometry/motion_piece.h"

namespace ezlift::geometry {

/// Tuning of the certified checks. Defaults suit domains of size ~1 LU.
struct AnalyticCheckOptions {
  /// Clearance (LU) below which a grazing piece is reported as a hit. > 0.
  double tolerance = 1e-9;
  /// Safety cap on G evaluations per (piece, zone) pair.
  int max_evaluations = 200000;
};

/// Certified check of `piece` against `zone`. Returns the smallest visited arc length at which
/// the piece is (or may be, within tolerance) threatened, or a negative value when the whole
/// piece is free. Preconditions: finite piece, length ≥ 0, turn_radius > 0. Thread-safe.
double firstThreatArcLength(const MotionPiece& piece, const EngagementZone& zone,
                            const AnalyticCheckOptions& options = {});

/// The same certified check as a yes/no answer: true iff firstThreatArcLength would report the
/// whole piece free (the same certificate; ties at exactly the floor aside, where this one is
/// the more conservative). A hit is found sooner: where the clearance falls towards a crossing,
/// a probe past the extrapolated crossing that lands in the zone ends the search, instead of
/// the certified steps that shrink with the margin (hundreds of evaluations on a piece that
/// enters a zone at a shallow angle). Preconditions as for firstThreatArcLength. Thread-safe.
bool pieceAvoidsZone(const MotionPiece& piece, const EngagementZone& zone, const AnalyticCheckOptions& options = {});

/// Rounding allowance (LU) of the domain check: positions computed in floating point may lie
/// this far outside the closed domain (why: docs/design_notes.md, "analytic_piece_check.h").
inline constexpr double kDomainRoundingTolerance = 1e-12;

/// Exact check that the planar projection of `piece` stays inside the closed `domain` grown by
/// `tolerance` (LU). Returns the smallest arc length at which it leaves (a point beyond which it
/// is outside), or a negative value when it stays inside. Thread-safe.
double firstDomainExitArcLength(const MotionPiece& piece, const Domain& domain,
                                double tolerance = kDomainRoundingTolerance);

/// Minimum distance (LU) from `point` to the planar projection of `piece` (exact).
double minDistanceToPoint(const MotionPiece& piece, const Eigen::Vector2d& point);

}  // namespace ezlift::geometry
