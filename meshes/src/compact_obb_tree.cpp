#include "compact_obb_tree.h"

#include <cmath>
#include <limits>
#include <string>

#include "capsule_mesh_query.h"
#include "ezlift/meshes/triangle_mesh.h"

namespace ezlift::meshes::detail {
namespace {

using Eigen::Vector3d;

/// The smallest float ≥ v (v finite, ≥ 0).
float roundUp(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

/// A rounded axis has length ≤ 1 + 2^-24·√3: a capsule's half-width along it is at most
/// radius · (1 + 2^-24·√3); this factor covers it.
constexpr double kAxisLengthFactor = 1.0 + 1e-6;

}  // namespace

CompactObbTree::CompactObbTree(const fcl::BVHModel<fcl::OBB<double>>& bvh) : bvh_(&bvh) {
  const int n = bvh.getNumBVs();
  nodes_.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  for (int i = 0; i < n; ++i) {
    const auto& src = bvh.getBV(i);
    const fcl::OBB<double>& obb = src.bv;
    Node& dst = nodes_[static_cast<std::size_t>(i)];
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 3; ++j) dst.axis[k][j] = static_cast<float>(obb.axis(j, k));
      dst.center[k] = static_cast<float>(obb.To[k]);
    }
    if (!obb.axis.allFinite() || !obb.To.allFinite() || !obb.extent.allFinite()) {
      throw MeshError("BVH node " + std::to_string(i) + " has a non-finite bounding box");
    }
    // Rounding to float moves each component by at most u|x| (u = 2^-24, plus 1e-38 where the
    // float is subnormal), so with A_j FCL's unit axes, A'_k, c' the rounded axis and centre:
    // |A'_k − A_k| ≤ u, |To − c'| ≤ u|To| + 2e-38, and every point x = To + Σ_j t_j A_j
    // (|t_j| ≤ e_j) of FCL's box has |A'_k·(x − c')| ≤ Σ_j e_j |A'_k·A_j| + |A'_k| |To − c'|
    //   ≤ e_k + u Σ_j e_j + (1 + u)(u|To| + 2e-38).
    // The slab half-width below takes 2u for u (FCL's axes are orthonormal to ~1e-15, and the
    // bound's own rounding), rounded up to a float.
    constexpr double k2u = 2.0 * 0x1p-24;
    const double spread = k2u * (obb.extent.sum() + obb.To.norm()) + 1e-37;
    for (int k = 0; k < 3; ++k) {
      dst.extent[k] = roundUp(obb.extent[k] + spread);
      // Beyond float range (|x| > 3.4e38) a rounded centre would be infinite and the slab test
      // meaningless: a hard error, never a silent "no collision".
      if (!std::isfinite(dst.center[k]) || !std::isfinite(dst.extent[k])) {
        throw MeshError("BVH node " + std::to_string(i) + ": coordinates beyond single precision (3.4e38)");
      }
    }
    if (src.isLeaf()) {
      dst.link = ~static_cast<std::int32_t>(src.primitiveId());
      if (src.primitiveId() < 0 || src.primitiveId() >= bvh.num_tris) {
        throw MeshError("BVH leaf " + std::to_string(i) + " refers to a triangle out of range");
      }
    } else {
      dst.link = static_cast<std::int32_t>(src.leftChild());
      if (src.leftChild() <= i || src.rightChild() != src.leftChild() + 1 || src.rightChild() >= n) {
        throw MeshError("BVH node " + std::to_string(i) + " has children out of order or out of range");
      }
    }
  }
}

bool CompactObbTree::capsuleTouches(const Vector3d& p, const Vector3d& q, double radius) const {
  if (nodes_.empty()) return false;
  const double grow = radius + kCapsuleAllowance;
  const double reach_sq = grow * grow;
  const double grow_axis = grow * kAxisLengthFactor;
  std::int32_t stack[128];  // children index above their parent: depth ≤ 2 log2 n on FCL's trees
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    bool disjoint = false;
    for (int k = 0; k < 3 && !disjoint; ++k) {
      const double lp = node.axis[k][0] * (p.x() - node.center[0]) + node.axis[k][1] * (p.y() - node.center[1]) +
                        node.axis[k][2] * (p.z() - node.center[2]);
      const double lq = node.axis[k][0] * (q.x() - node.center[0]) + node.axis[k][1] * (q.y() - node.center[1]) +
                        node.axis[k][2] * (q.z() - node.center[2]);
      const double e = node.extent[k];
      disjoint = std::min(lp, lq) - grow_axis > e || std::max(lp, lq) + grow_axis < -e;
    }
    if (disjoint) continue;
    if (node.link < 0) {
      const fcl::Triangle& t = bvh_->tri_indices[~node.link];
      if (segmentTriangleDistanceSquared(p, q, bvh_->vertices[t[0]], bvh_->vertices[t[1]], bvh_->vertices[t[2]]) <=
          reach_sq) {
        return true;
      }
      continue;
    }
    if (top + 2 > static_cast<int>(sizeof stack / sizeof stack[0])) {
      // Deeper than any tree FCL builds here: the exact answer by FCL's own tree instead.
      return capsuleTouchesMesh(*bvh_, p, q, radius);
    }
#if defined(__GNUC__)
    __builtin_prefetch(&nodes_[static_cast<std::size_t>(node.link)]);  // both children: 128 adjacent bytes
#endif
    stack[top++] = node.link + 1;
    stack[top++] = node.link;
  }
  return false;
}

}  // namespace ezlift::meshes::detail
