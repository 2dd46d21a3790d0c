#pragma once
/// \file cardioid_mesher.h
/// Conservative triangle meshes of engagement-zone solids ("twisted cardioids") in the lifted
/// space (x, y, ψ), with a proven bound on the outward deviation on every heading plane.
///
/// Construction: N-vertex rings on the heading planes ψ_i = (i − 1)·2π/N spanning [−Δ, 2π + Δ],
/// vertices at ρ + e, closed by flat caps outside [0, 2π]; derivation and proof in
/// docs/mesh_error_bound.md, "Notation and construction".

#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/geometry/range_model.h"
#include "ezlift/meshes/triangle_mesh.h"

namespace ezlift::meshes {

/// Options of meshZone.
struct ZoneMeshOptions {
  /// Largest allowed outward deviation (LU) of the mesh from the solid on any heading plane.
  /// Finite and > 0. The resolution follows from it (≈ 1/√max_error vertices per ring).
  double max_error = 1e-3;
  /// LU, finite and ≥ 0: the rounding allowance of the bound covers zone centres up to this
  /// magnitude (max(|x_c|, |y_c|)) even when the zone's own centre is smaller. A mesh built at
  /// the origin and placed by translation at centres up to this magnitude keeps its proven bound
  /// (docs/mesh_error_bound.md, "Shared meshes").
  double center_allowance = 0.0;
};

/// A conservative mesh of one zone's solid and the facts proven about it.
struct ZoneMesh {
  /// Closed, watertight, outward-oriented (passes validateClosedMesh); lifted frame, unscaled.
  TriangleMesh mesh;
  /// Heading range (rad) covered by the tube: psi_min < 0 and psi_max > 2π, so queries with ψ
  /// wrapped into [0, 2π] never lie on a cap. On every plane ψ ∈ [psi_min, psi_max] the slice of
  /// the mesh contains the analytic cross-section.
  double psi_min = 0.0;  ///< rad, < 0
  double psi_max = 0.0;  ///< rad, > 2π
  /// N: vertices per ring (and rings per 2π of heading).
  int angular_steps = 0;
  /// Δ = 2π/N (rad): both the body-angle step within a ring and the heading step between rings.
  double step_rad = 0.0;
  /// e (LU): vertices lie at ρ + e.
  double radial_offset = 0.0;
  /// Proven maximum (LU) of d − ρ(ψ − λ) over points (x, y, ψ) inside the mesh with ψ in
  /// [psi_min, psi_max]: on every heading plane the slice lies within this distance of the
  /// analytic cross-section. Never larger than the requested max_error.
  double error_bound = 0.0;
};

/// Meshes `zone` so that the mesh contains the solid on every heading plane ψ ∈ [psi_min,
/// psi_max] ⊃ [0, 2π] and deviates from it by at most options.max_error there. Works for any
/// RangeModel honouring its documented contract (it uses maxRange, minRange, slopeBound and
/// curvatureBound, never sampled extrema).
/// Throws std::invalid_argument for a non-finite or non-positive max_error, for a max_error so
/// small that more than kMaxZoneMeshSteps vertices per ring would be needed (the message names
/// max_error and the resolution required), or for a range model whose bounds are not finite or
/// contradict its values.
/// Pure and thread-safe (zones on several threads at once are fine).
ZoneMesh meshZone(const geometry::EngagementZone& zone, const ZoneMeshOptions& options = {});

/// The ring size N that meshZone(zone, options) builds (its mesh has 2N(N + 3) triangles),
/// without building it. Throws as meshZone does.
int zoneMeshRingSize(const geometry::EngagementZone& zone, const ZoneMeshOptions& options = {});

/// Largest ring size meshZone builds (≈ 2·N² triangles: 2.1 million at the cap).
inline constexpr int kMaxZoneMeshSteps = 1024;

/// The proven quantities of the construction for a ring size N (N ≥ 8): the radial offset e that
/// makes the mesh conservative and the resulting error bound (both LU), as meshZone uses them
/// (meshZone also floors e at min(max_error, max(r_max, 1 LU))/1000, which only matters for a
/// zone of zero range).
/// Evaluates ρ at the N ring nodes. Exposed for tests and for choosing resolutions; see
/// docs/mesh_error_bound.md.
struct ZoneMeshBound {
  double radial_offset = 0.0;  ///< e (LU): the offset that makes the mesh conservative
  double error_bound = 0.0;    ///< LU: the proven deviation with that offset
};
/// `center_magnitude` (LU) is max(|x_c|, |y_c|) of the zone centre; it only sizes the allowance
/// for floating-point rounding of the vertex coordinates. Throws std::invalid_argument if
/// N < 8 or the range model's bounds are not finite and non-negative.
ZoneMeshBound zoneMeshBound(const geometry::RangeModel& range, int angular_steps,
                            double center_magnitude = 0.0);

}  // namespace ezlift::meshes
