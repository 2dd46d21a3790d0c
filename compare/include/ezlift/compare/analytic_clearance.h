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
/// What it bounds: a state the mesh world calls inside has clearance ≤ the mesh's error_bound,
/// and a piece it reports hit at most meshPieceClearanceBound() (why:
/// docs/design_notes.md, "analytic_clearance.h"). The computed clearance is the distance between
/// actual points of the query and of a cross-section, so it is never below the true one: a
/// computed clearance within a bound proves the true one is.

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
