#pragma once
/// \file analytic_clearance.h
/// How far a state or a motion piece is from the analytic engagement-zone solids, measured the
/// way the mesh error bound is: on heading planes.
///
/// Definition. The *clearance* of a state (x, y, ψ) is the Euclidean distance (LU), on its
/// heading plane ψ, from (x, y) to the union of the zones' cross-sections
/// C_i(ψ) = {p : |p − c_i| ≤ ρ_i(ψ − λ_i(p))} on that plane; 0 inside a zone. The clearance of a
/// motion piece is the minimum over the piece of the clearance of its states, each on its own
/// heading plane (a helix changes plane as it climbs).
///
/// Why this quantity. docs/mesh_error_bound.md proves that every point of a zone mesh's slice on a
/// plane ψ has d − ρ(ψ − λ) ≤ error_bound ≤ max_error, and the point at the same body angle with
/// radius ρ lies in C(ψ); so a state the mesh calls inside has clearance ≤ max_error. For a piece
/// the mesh sweeps capsules (see mesh_world.h) whose points lie a little off the piece, and since
/// C(ψ') is C(ψ) rotated by ψ' − ψ about the centre, a contact at lifted distance δ from the piece
/// gives a clearance ≤ error_bound + δ·√(1 + r_max²); see meshPieceClearanceBound().
///
/// Accuracy. The distance to one cross-section is minimised numerically over the boundary curve
/// λ ↦ c + ρ(ψ − λ)·(cos λ, sin λ) (96 samples plus golden-section refinement of the two best
/// brackets, and the radial point on the line of sight), and a piece's minimum over 64 samples
/// plus refinement of the three best brackets. Every value is the distance between an actual point
/// of the query and an actual point of a cross-section, so the computed clearance is never below
/// the true one: a computed clearance within a bound proves the true one is.

#include <vector>

#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/motion_piece.h"
#include "ezlift/meshes/mesh_world.h"

namespace ezlift::compare {

/// Heading-plane distance (LU) from the state to one zone's cross-section; 0 inside it.
/// Precondition: finite state. Thread-safe.
double headingPlaneDistance(const geometry::LiftedState& state, const geometry::EngagementZone& zone);

/// Minimum of headingPlaneDistance over `zones` (+∞ when there are none).
double stateClearance(const geometry::LiftedState& state, const std::vector<geometry::EngagementZone>& zones);

/// Minimum over the piece of stateClearance (see the file comment for how it is computed).
/// Precondition: finite piece, length ≥ 0, turn_radius > 0. Thread-safe.
double pieceClearance(const geometry::MotionPiece& piece, const std::vector<geometry::EngagementZone>& zones);

/// The largest clearance a piece that the mesh world reports hit may have:
/// error_bound + δ·√(1 + r_max²), where δ = meshes::capsuleCoverDeviation(options) bounds how
/// far a point of the piece's capsule cover lies from the piece in the lifted frame (the mesh
/// world's own figure, so this bound follows any change to its cover). `error_bound` is the
/// meshes' proven error (LU), `r_max` the largest zone range (LU).
double meshPieceClearanceBound(double error_bound, const meshes::MeshWorldOptions& options, double r_max);

}  // namespace ezlift::compare
