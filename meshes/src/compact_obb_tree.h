#pragma once
/// \file compact_obb_tree.h
/// Internal (not installed): a cache-friendly copy of an FCL BVHModel<OBB>'s hierarchy for the
/// mesh world's capsule queries.
///
/// FCL stores a node as 136 bytes (three ints and an OBB of doubles: axes, centre, extents),
/// so testing one node touches three cache lines, and a leaf's triangle is three more scattered
/// reads (its index triple and three vertices); with many zones a swept-segment query is bound
/// by those memory reads (sizes: docs/design_notes.md, "compact_obb_tree.h"). This copy keeps
/// FCL's boxes and child order (the two children of a node are adjacent) with each node in one
/// 64-byte cache line: the OBB in single precision, its extents grown so that the
/// single-precision box contains the double-precision one, which keeps every rejection sound.
/// It also stops the hierarchy at subtrees of at most `leaf_triangles` triangles: such a node
/// becomes a leaf whose triangles (FCL's double-precision vertices, copied) lie next to each
/// other in one array, so the bottom levels of a descent read one contiguous run instead of
/// scattered nodes and vertices. Leaves are tested with the exact segment–triangle distance on
/// the same doubles, so the answers equal capsuleTouchesMesh's.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBB.h>

namespace ezlift::meshes::detail {

/// Triangles per leaf of CompactObbTree by default: chosen on bench_collision's swept
/// segments against 1, 4 and 16 (docs/benchmarks.md, "Leaf buckets").
inline constexpr int kCompactTreeLeafTriangles = 8;

/// The hierarchy of one FCL BVHModel<OBB>, one cache line per node, cut at subtrees of at most
/// `leaf_triangles` triangles. Immutable after construction and thread-safe to query. Refers to
/// the model (for the fallback on a tree deeper than its stack): the model must outlive this
/// tree and stay unchanged.
class CompactObbTree {
 public:
  /// Copies the hierarchy of `bvh`. Preconditions: `bvh` is a built (endModel) triangle model;
  /// 1 ≤ leaf_triangles ≤ 16 (else std::invalid_argument). With leaf_triangles = 1 the nodes
  /// are FCL's, one for one. Throws MeshError for a node with a non-finite OBB, coordinates
  /// beyond float range, a child or triangle index out of range, or more than 2^27 triangles.
  explicit CompactObbTree(const fcl::BVHModel<fcl::OBB<double>>& bvh, int leaf_triangles = kCompactTreeLeafTriangles);

  /// Same contract and same answers as capsuleTouchesMesh(bvh, p, q, radius): true iff some
  /// triangle lies within `radius` (plus the same 1e-9 LU allowance) of the segment [p, q].
  /// A node is skipped only when the capsule's box in the node's (single-precision) frame misses
  /// its (grown) extents. Precondition: radius ≥ 0.
  bool capsuleTouches(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius) const;

  /// Number of nodes (FCL's getNumBVs() when leaf_triangles = 1).
  std::size_t size() const { return nodes_.size(); }
  /// Number of triangles (every triangle of the model, each in exactly one leaf).
  std::size_t triangles() const { return triangles_.size(); }
  /// Bytes held by the nodes and the leaves' triangles.
  std::size_t bytes() const { return nodes_.size() * sizeof(Node) + triangles_.size() * sizeof(Triangle); }

 private:
  struct alignas(64) Node {
    float axis[3][3];     ///< axis[k]: the OBB's k-th unit axis (FCL's axis.col(k)), rounded
    float center[3];      ///< the OBB's centre, rounded
    float extent[3];      ///< half-widths, grown to cover the rounding of axes and centre
    /// ≥ 0: the first child (the second is link + 1); < 0: a leaf, ~link = first << 4 | (count − 1)
    /// over triangles_[first, first + count).
    std::int32_t link;
  };
  static_assert(sizeof(Node) == 64, "one node per cache line");
  struct Triangle {
    Eigen::Vector3d a, b, c;  ///< FCL's vertices, exactly
  };

  /// Appends the copy of FCL node `src` as node `dst` (already allocated), and its subtree.
  void copySubtree(int src, std::size_t dst, int depth);
  /// FCL internal node `src`'s first child (the second is the next index); throws MeshError
  /// unless both lie after `src` and within the tree.
  int checkedLeftChild(int src) const;
  /// Appends the triangles of FCL node `src`'s subtree to triangles_.
  void collectTriangles(int src, int depth);

  std::vector<Node> nodes_;
  std::vector<Triangle> triangles_;
  const fcl::BVHModel<fcl::OBB<double>>* bvh_;
  int leaf_triangles_;
};

}  // namespace ezlift::meshes::detail
