#pragma once
/// \file compact_obb_tree.h
/// Internal (not installed): a cache-friendly copy of an FCL BVHModel<OBB>'s hierarchy for the
/// mesh world's capsule queries.
///
/// FCL stores a node as 136 bytes (three ints and an OBB of doubles: axes, centre, extents),
/// so testing one node touches three cache lines; at N = 1000 zones the trees hold ~11 million
/// nodes (≈ 1.5 GB) and a swept-segment query is bound by those memory reads. This copy keeps
/// the same tree (same nodes, same child order: FCL's two children are adjacent, and so are
/// they here) with each node in one 64-byte cache line: the OBB in single precision, its
/// extents grown so that the single-precision box contains the double-precision one, which
/// keeps every rejection sound. The leaves still refer to FCL's triangles and vertices
/// (doubles), which the exact leaf test reads, so the answers equal capsuleTouchesMesh's.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBB.h>

namespace ezlift::meshes::detail {

/// The hierarchy of one FCL BVHModel<OBB>, one cache line per node. Immutable after
/// construction and thread-safe to query. Refers to the model's triangles and vertices: the
/// model must outlive this tree and stay unchanged.
class CompactObbTree {
 public:
  /// Copies the hierarchy of `bvh`. Precondition: `bvh` is a built (endModel) triangle model.
  /// Throws MeshError for a node with a non-finite OBB, coordinates beyond float range or a
  /// child index out of range.
  explicit CompactObbTree(const fcl::BVHModel<fcl::OBB<double>>& bvh);

  /// Same contract and same answers as capsuleTouchesMesh(bvh, p, q, radius): true iff some
  /// triangle lies within `radius` (plus the same 1e-9 LU allowance) of the segment [p, q].
  /// A node is skipped only when the capsule's box in the node's (single-precision) frame misses
  /// its (grown) extents. Precondition: radius ≥ 0.
  bool capsuleTouches(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius) const;

  /// Number of nodes (FCL's getNumBVs()).
  std::size_t size() const { return nodes_.size(); }
  /// Bytes held by the nodes.
  std::size_t bytes() const { return nodes_.size() * sizeof(Node); }

 private:
  struct alignas(64) Node {
    float axis[3][3];     ///< axis[k]: the OBB's k-th unit axis (FCL's axis.col(k)), rounded
    float center[3];      ///< the OBB's centre, rounded
    float extent[3];      ///< half-widths, grown to cover the rounding of axes and centre
    std::int32_t link;    ///< ≥ 0: the first child (the second is link + 1); < 0: leaf ~link
  };
  static_assert(sizeof(Node) == 64, "one node per cache line");

  std::vector<Node> nodes_;
  const fcl::BVHModel<fcl::OBB<double>>* bvh_;
};

}  // namespace ezlift::meshes::detail
