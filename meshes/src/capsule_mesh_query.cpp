#include "capsule_mesh_query.h"

#include <algorithm>

namespace ezlift::meshes::detail {
namespace {

using Eigen::Vector3d;

constexpr double kAllowance = kCapsuleAllowance;

double clamp01(double t) { return t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t); }

// Squared distance from p to the triangle (a, b, c): the closest point by the Voronoi region of
// the triangle that holds p (vertex, edge or face), with barycentric coordinates from dot products.
double pointTriangleDistanceSquared(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.squaredNorm();  // vertex a
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.squaredNorm();  // vertex b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {  // edge ab
    const double v = d1 / (d1 - d3);
    return (p - (a + v * ab)).squaredNorm();
  }
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.squaredNorm();  // vertex c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {  // edge ac
    const double w = d2 / (d2 - d6);
    return (p - (a + w * ac)).squaredNorm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {  // edge bc
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return (p - (b + w * (c - b))).squaredNorm();
  }
  const double denom = 1.0 / (va + vb + vc);  // face
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).squaredNorm();
}

double pointSegmentDistanceSquared(const Vector3d& x, const Vector3d& p, const Vector3d& q) {
  const Vector3d d = q - p;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? clamp01(d.dot(x - p) / dd) : 0.0;
  return (x - (p + t * d)).squaredNorm();
}

// Squared distance between segments [p1, q1] and [p2, q2]: the clamped minimiser of the
// quadratic in (s, t). Near-parallel segments are also covered by the end-point distances the
// caller takes (the minimum of two parallel segments is attained at an end point).
double segmentSegmentDistanceSquared(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2, const Vector3d& q2) {
  const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= 0.0 && e <= 0.0) return r.squaredNorm();
  if (a <= 0.0) {
    t = clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= 0.0) {
      s = clamp01(-c / a);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0.0 ? clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = clamp01(-c / a);
      } else if (t > 1.0) {
        t = 1.0;
        s = clamp01((b - c) / a);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).squaredNorm();
}

// Does the segment [p, q] cross the triangle's plane inside the triangle?
bool segmentPiercesTriangle(const Vector3d& p, const Vector3d& q, const Vector3d& a, const Vector3d& b,
                            const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if ((dp > 0.0 && dq > 0.0) || (dp < 0.0 && dq < 0.0) || dp == dq) return false;
  const Vector3d x = p + (dp / (dp - dq)) * (q - p);
  // x is inside iff it is on the inner side of all three edges (same sign as n).
  return n.dot((b - a).cross(x - a)) >= 0.0 && n.dot((c - b).cross(x - b)) >= 0.0 &&
         n.dot((a - c).cross(x - c)) >= 0.0;
}

// Conservative overlap of the capsule (segment p–q grown by `grow`) with the OBB: the segment's
// box in the OBB's frame, grown, against the OBB's extents. False only when they are certainly
// disjoint. (Adding the three axes d × e_k of a full separating-axis test cost more than it
// pruned on these short chords: measured 7.2k against 8.0k instructions per piece query.)
bool segmentMayTouchObb(const fcl::OBB<double>& obb, const Vector3d& p, const Vector3d& q, double grow) {
  const Vector3d lp = obb.axis.transpose() * (p - obb.To);
  const Vector3d lq = obb.axis.transpose() * (q - obb.To);
  for (int k = 0; k < 3; ++k) {
    const double lo = std::min(lp[k], lq[k]) - grow, hi = std::max(lp[k], lq[k]) + grow;
    if (lo > obb.extent[k] || hi < -obb.extent[k]) return false;
  }
  return true;
}

}  // namespace

double segmentTriangleDistanceSquared(const Vector3d& p, const Vector3d& q, const Vector3d& a, const Vector3d& b,
                                      const Vector3d& c) {
  if (segmentPiercesTriangle(p, q, a, b, c)) return 0.0;
  double d = std::min(pointTriangleDistanceSquared(p, a, b, c), pointTriangleDistanceSquared(q, a, b, c));
  d = std::min({d, pointSegmentDistanceSquared(a, p, q), pointSegmentDistanceSquared(b, p, q),
                pointSegmentDistanceSquared(c, p, q)});
  d = std::min({d, segmentSegmentDistanceSquared(p, q, a, b), segmentSegmentDistanceSquared(p, q, b, c),
                segmentSegmentDistanceSquared(p, q, c, a)});
  return d;
}

bool capsuleTouchesMesh(const fcl::BVHModel<fcl::OBB<double>>& bvh, const Vector3d& p, const Vector3d& q,
                        double radius) {
  if (bvh.getNumBVs() <= 0) return false;
  const double grow = radius + kAllowance;
  const double reach_sq = grow * grow;
  int stack[128];  // a BVH over n triangles is at most n deep; FCL's median splits keep it ~2 log2 n
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const auto& node = bvh.getBV(stack[--top]);
    if (!segmentMayTouchObb(node.bv, p, q, grow)) continue;
    if (node.isLeaf()) {
      const fcl::Triangle& t = bvh.tri_indices[node.primitiveId()];
      if (segmentTriangleDistanceSquared(p, q, bvh.vertices[t[0]], bvh.vertices[t[1]], bvh.vertices[t[2]]) <=
          reach_sq) {
        return true;
      }
      continue;
    }
    if (top + 2 > static_cast<int>(sizeof stack / sizeof stack[0])) {
      // Deeper than any tree FCL builds here: answer by testing every triangle instead.
      for (int i = 0; i < bvh.num_tris; ++i) {
        const fcl::Triangle& t = bvh.tri_indices[i];
        if (segmentTriangleDistanceSquared(p, q, bvh.vertices[t[0]], bvh.vertices[t[1]], bvh.vertices[t[2]]) <=
            reach_sq) {
          return true;
        }
      }
      return false;
    }
    stack[top++] = node.rightChild();
    stack[top++] = node.leftChild();
  }
  return false;
}

}  // namespace ezlift::meshes::detail
