#include "compact_obb_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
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

CompactObbTree::CompactObbTree(const fcl::BVHModel<fcl::OBB<double>>& bvh, int leaf_triangles)
    : bvh_(&bvh), leaf_triangles_(leaf_triangles) {
  if (leaf_triangles < 1 || leaf_triangles > 16) {
    throw std::invalid_argument("CompactObbTree: leaf_triangles must be in [1, 16], got " + std::to_string(leaf_triangles));
  }
  // A leaf's link packs first << 4 | (count − 1) into 31 bits.
  if (bvh.num_tris > (1 << 27)) {
    throw MeshError("BVH of " + std::to_string(bvh.num_tris) + " triangles: more than 2^27 in one mesh");
  }
  const int n = bvh.getNumBVs();
  if (n <= 0) return;
  triangles_.reserve(static_cast<std::size_t>(std::max(bvh.num_tris, 0)));
  nodes_.emplace_back();
  copySubtree(0, 0, 0);
  nodes_.shrink_to_fit();  // a few nodes per leaf of up to leaf_triangles: far fewer than FCL's
  if (triangles_.size() != static_cast<std::size_t>(bvh.num_tris)) {
    throw MeshError("BVH leaves hold " + std::to_string(triangles_.size()) + " triangles, the model " +
                    std::to_string(bvh.num_tris));
  }
}

int CompactObbTree::checkedLeftChild(int src) const {
  const auto& node = bvh_->getBV(src);
  const int left = node.leftChild();
  if (left <= src || node.rightChild() != left + 1 || node.rightChild() >= bvh_->getNumBVs()) {
    throw MeshError("BVH node " + std::to_string(src) + " has children out of order or out of range");
  }
  return left;
}

void CompactObbTree::copySubtree(int src, std::size_t dst, int depth) {
  // FCL's trees here are a few tens of levels deep; far deeper means a corrupt tree.
  if (depth > 512) throw MeshError("BVH deeper than 512 levels");
  const auto& node = bvh_->getBV(src);
  const fcl::OBB<double>& obb = node.bv;
  {
    Node& out = nodes_[dst];
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 3; ++j) out.axis[k][j] = static_cast<float>(obb.axis(j, k));
      out.center[k] = static_cast<float>(obb.To[k]);
    }
    if (!obb.axis.allFinite() || !obb.To.allFinite() || !obb.extent.allFinite()) {
      throw MeshError("BVH node " + std::to_string(src) + " has a non-finite bounding box");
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
      out.extent[k] = roundUp(obb.extent[k] + spread);
      // Beyond float range (|x| > 3.4e38) a rounded centre would be infinite and the slab test
      // meaningless: a hard error, never a silent "no collision".
      if (!std::isfinite(out.center[k]) || !std::isfinite(out.extent[k])) {
        throw MeshError("BVH node " + std::to_string(src) + ": coordinates beyond single precision (3.4e38)");
      }
    }
  }
  // A node's box covers its whole subtree, so a node of few triangles can stand for it.
  if (node.isLeaf() || node.num_primitives <= leaf_triangles_) {
    const std::size_t first = triangles_.size();
    collectTriangles(src, depth);
    const std::size_t count = triangles_.size() - first;
    if (count < 1 || count > static_cast<std::size_t>(leaf_triangles_)) {
      throw MeshError("BVH node " + std::to_string(src) + " declares " + std::to_string(node.num_primitives) +
                      " triangles but its subtree holds " + std::to_string(count));
    }
    nodes_[dst].link = ~static_cast<std::int32_t>((first << 4) | (count - 1));
    return;
  }
  const int left = checkedLeftChild(src);
  const int right = left + 1;
  // Children adjacent, allocated when their parent is visited: with leaf_triangles = 1 this is
  // FCL's own numbering.
  const std::size_t child = nodes_.size();
  nodes_.emplace_back();
  nodes_.emplace_back();
  nodes_[dst].link = static_cast<std::int32_t>(child);
  copySubtree(left, child, depth + 1);
  copySubtree(right, child + 1, depth + 1);
}

void CompactObbTree::collectTriangles(int src, int depth) {
  if (depth > 512) throw MeshError("BVH deeper than 512 levels");
  const auto& node = bvh_->getBV(src);
  if (node.isLeaf()) {
    const int id = node.primitiveId();
    if (id < 0 || id >= bvh_->num_tris) {
      throw MeshError("BVH leaf " + std::to_string(src) + " refers to a triangle out of range");
    }
    const fcl::Triangle& t = bvh_->tri_indices[id];
    triangles_.push_back({bvh_->vertices[t[0]], bvh_->vertices[t[1]], bvh_->vertices[t[2]]});
    return;
  }
  const int left = checkedLeftChild(src);
  const int right = left + 1;
  collectTriangles(left, depth + 1);
  collectTriangles(right, depth + 1);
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
#if defined(__GNUC__)
    // A leaf's triangles are one contiguous run: start reading it while the box is tested.
    if (node.link < 0) __builtin_prefetch(triangles_.data() + (static_cast<std::uint32_t>(~node.link) >> 4));
#endif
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
      const auto code = static_cast<std::uint32_t>(~node.link);
      const Triangle* t = triangles_.data() + (code >> 4);
      const Triangle* const end = t + (code & 15u) + 1;
      for (; t != end; ++t) {
        if (segmentTriangleDistanceSquared(p, q, t->a, t->b, t->c) <= reach_sq) return true;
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
