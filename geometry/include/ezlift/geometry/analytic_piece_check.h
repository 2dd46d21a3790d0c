#pragma once
/// \file analytic_piece_check.h
/// Certified analytic collision checks of one motion piece against one engagement zone and
/// against the operating domain.
///
/// Soundness argument (for any RangeModel satisfying its documented bounds). Let w = p − c be the
/// position relative to the zone centre, d = |w|, λ = arg w, α = ψ − λ, and
///   G(w, ψ) = d² − d·ρ(α)  (LU²),  G ≤ 0 ⇔ threatened.
/// G is Lipschitz even at the cusp d → 0 (where g = ρ − d is not): with L₁ = slopeBound(),
///   |∇_w G| ≤ 2d + ρ_max + L₁,   |∂G/∂ψ| = d·|ρ'(α)| ≤ d·L₁,
/// because ∇_w(dρ) = ρ·ŵ − ρ'·(d∇λ) and |d∇λ| = 1. Only the slope bound is used, and only
/// almost everywhere, so the argument holds for any Lipschitz ρ, kinks included (a TableRange:
/// docs/zone_models.md). Along a piece parametrised by arc length s
/// the position moves at unit speed and ψ at |κ| rad/LU, so over an advance σ from a point at
/// distance d:
///   G(s + σ) ≥ G(s) − σ·(2(d + σ) + ρ_max + L₁ + |κ|(d + σ)L₁).
/// With the floor F = tolerance·ρ_max, the check advances by the largest σ for which that bound
/// stays above F (a quadratic in σ, solved in closed form), and never less than the exact
/// distance to the conservative disc grown by the tolerance, d − ρ_max − tolerance, when outside
/// it. It declares a hit as soon as G ≤ F at a visited point. So a reported "free" piece has
/// G ≥ F everywhere, i.e. a clearance d − ρ of at least `tolerance` wherever d ≤ ρ_max (and
/// beyond ρ_max + tolerance trivially): it never misses a collision, and its answers are robust
/// to rounding of that size. It may report a hit for a piece that comes within about
/// `tolerance` of a zone without entering it. The number of evaluations is bounded by `max_evaluations`;
/// past it the piece is reported hit (conservative), so the check never hangs.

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

/// Rounding allowance (LU) of the domain check: positions computed in floating point may lie
/// this far outside the closed domain. Without it, a turn that ends exactly on the boundary with
/// a tangent heading — every path into the paper's goal (1, 1, 0) at the domain's corner — is
/// rejected for an overshoot of ~1e-16 LU.
inline constexpr double kDomainRoundingTolerance = 1e-12;

/// Exact check that the planar projection of `piece` stays inside the closed `domain` grown by
/// `tolerance` (LU). Returns the smallest arc length at which it leaves (a point beyond which it
/// is outside), or a negative value when it stays inside. Thread-safe.
double firstDomainExitArcLength(const MotionPiece& piece, const Domain& domain,
                                double tolerance = kDomainRoundingTolerance);

/// Minimum distance (LU) from `point` to the planar projection of `piece` (exact).
double minDistanceToPoint(const MotionPiece& piece, const Eigen::Vector2d& point);

}  // namespace ezlift::geometry
