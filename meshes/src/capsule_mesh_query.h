#pragma once
/// \file capsule_mesh_query.h
/// Internal (not installed): the exact narrowphase of the mesh world's swept-piece query. Does a
/// capsule (a segment with a radius) touch a triangle of a mesh held in an FCL BVH?
///
/// FCL builds and owns the bounding-volume hierarchy (BVHModel<OBB>); the traversal and the
/// leaf test are ezlift's own. FCL's capsule–mesh collision goes through GJK per triangle, which
/// missed 3 % of surface crossings with its independent solver here and costs most of a piece
/// query with libccd; the leaf test below is a closed-form segment–triangle distance instead.

#include <Eigen/Core>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBB.h>

namespace ezlift::meshes::detail {

/// Rounding allowance (LU) added to every capsule radius: a capsule touches a triangle within
/// radius + kCapsuleAllowance. Far above the rounding of the few products of the leaf test at
/// coordinates up to 1e6, far below any tolerance a user sets (max_error, capsule radii).
inline constexpr double kCapsuleAllowance = 1e-9;

/// Squared Euclidean distance between the segment [p, q] and the triangle (a, b, c), all in one
/// frame. Exact up to rounding (relative error a few ulp of the coordinates involved): the
/// minimum is 0 when the segment pierces the triangle, else attained at a segment end against
/// the triangle or at the segment against one of the triangle's edges, and each case is a
/// closed-form projection. Precondition: the triangle is non-degenerate.
double segmentTriangleDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                                      const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& c);

/// True iff some triangle of `bvh` lies within `radius` of the segment [p, q] (the capsule
/// touches the mesh surface), in the BVH's frame. Never a false "no": the traversal rejects a
/// node only when the segment's box in the node's OBB frame, grown by `radius` plus a rounding
/// allowance, misses the OBB, and leaves are tested with segmentTriangleDistanceSquared against
/// (radius + allowance)². Preconditions: `bvh` is built (endModel) as a triangle model;
/// radius ≥ 0. Thread-safe on a shared const BVH.
bool capsuleTouchesMesh(const fcl::BVHModel<fcl::OBB<double>>& bvh, const Eigen::Vector3d& p,
                        const Eigen::Vector3d& q, double radius);

}  // namespace ezlift::meshes::detail
