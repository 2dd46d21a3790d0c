#include "ezlift/meshes/point_in_mesh.h"

#include "unit_roundoff.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "ezlift/geometry/planar_grid.h"

// Point-in-solid by ray parity along +x.
//
// Exactness. The query point p is perturbed symbolically to p' = p + (0, ε, ε²) (0 < ε ≪ 1), so
// the ray never passes through an edge or a vertex of the (y, ψ) projection: the side of p' with
// respect to a projected edge a → b is the sign of orient(a, b, p) when that is non-zero, else of
// (a_ψ − b_ψ), else of (b_y − a_y). Every sign is computed exactly (a floating-point filter with
// a proven error bound, falling back to exact integer arithmetic on the doubles' mantissas), and
// each edge is evaluated with its endpoints in a canonical order (lexicographic in (y, ψ)) so the
// two triangles sharing it get bit-identical answers. A triangle is crossed iff p' lies on
// the same side of its three edges (that side is the sign of its projected area, so triangles
// parallel to the ray never count) and the plane of the triangle is ahead of p along +x. For a
// closed mesh the parity of the crossings of the perturbed ray is the exact inside/outside
// answer for every point not on the surface.

namespace ezlift::meshes {
namespace {

__extension__ typedef unsigned __int128 U128;  // GCC/Clang 128-bit integer

constexpr double kMaxCoordinate = 0x1p200;  // keeps every product below overflow
// Filter bounds (see the comments at the use): relative parts well above the worst case 4u (2D)
// and 8u (3D), absolute parts above the worst underflow error of the products involved.
constexpr double kErr2 = 8.0 * kUnitRoundoff;
constexpr double kErr3 = 16.0 * kUnitRoundoff;
constexpr double kTiny2 = 0x1p-1060;
constexpr double kTiny3 = 0x1p-800;
constexpr double kCellsPerTriangle = 2.0;  // grid density

// ---- exact sign of a sum of products of doubles -------------------------------------------
// Each double is m·2^k with an integer mantissa m < 2^53 and k ∈ [−1074, 971]. A product of
// three has a mantissa below 2^159 and an exponent in [−3222, 2913]; it is added at bit offset
// k + 3222 into one of two wide unsigned accumulators (positive and negative terms), compared
// at the end. 104 limbs of 64 bits hold offsets up to 6135 plus 192 bits plus carries.
class ExactSum {
 public:
  static constexpr int kLimbs = 104;
  static constexpr int kExpBias = 3222;

  ExactSum() {
    std::memset(pos_, 0, sizeof pos_);
    std::memset(neg_, 0, sizeof neg_);
  }

  /// Adds sign·x·y·z (sign ±1).
  void add(int sign, double x, double y, double z) {
    std::uint64_t mx, my, mz;
    int ex, ey, ez;
    bool nx, ny, nz;
    if (!split(x, mx, ex, nx) || !split(y, my, ey, ny) || !split(z, mz, ez, nz)) return;  // a zero
    if (nx != ny) sign = -sign;
    if (nz) sign = -sign;
    const U128 p = static_cast<U128>(mx) * my;  // < 2^106
    const std::uint64_t p_lo = static_cast<std::uint64_t>(p);
    const std::uint64_t p_hi = static_cast<std::uint64_t>(p >> 64);
    const U128 a = static_cast<U128>(p_lo) * mz;
    const U128 b = static_cast<U128>(p_hi) * mz;  // < 2^95
    const U128 mid = (a >> 64) + static_cast<std::uint64_t>(b);
    const std::uint64_t r[3] = {static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(mid),
                                static_cast<std::uint64_t>(mid >> 64) + static_cast<std::uint64_t>(b >> 64)};
    addShifted(sign > 0 ? pos_ : neg_, r, ex + ey + ez + kExpBias);
  }
  /// Adds sign·x·y.
  void add(int sign, double x, double y) { add(sign, x, y, 1.0); }

  int sign() const {
    for (int i = kLimbs - 1; i >= 0; --i) {
      if (pos_[i] != neg_[i]) return pos_[i] > neg_[i] ? 1 : -1;
    }
    return 0;
  }

 private:
  static bool split(double v, std::uint64_t& m, int& e, bool& negative) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    negative = (bits >> 63) != 0;
    const int biased = static_cast<int>((bits >> 52) & 0x7ff);
    const std::uint64_t frac = bits & ((std::uint64_t{1} << 52) - 1);
    if (biased == 0) {
      if (frac == 0) return false;
      m = frac;
      e = -1074;
    } else {
      m = frac | (std::uint64_t{1} << 52);
      e = biased - 1075;
    }
    return true;
  }

  static void addShifted(std::uint64_t* acc, const std::uint64_t r[3], int offset) {
    const int q = offset / 64;
    const int s = offset % 64;
    std::uint64_t w[4];
    if (s == 0) {
      w[0] = r[0];
      w[1] = r[1];
      w[2] = r[2];
      w[3] = 0;
    } else {
      w[0] = r[0] << s;
      w[1] = (r[1] << s) | (r[0] >> (64 - s));
      w[2] = (r[2] << s) | (r[1] >> (64 - s));
      w[3] = r[2] >> (64 - s);
    }
    unsigned carry = 0;
    int i = 0;
    for (; i < 4; ++i) {
      const std::uint64_t before = acc[q + i];
      const std::uint64_t sum = before + w[i];
      const unsigned c1 = sum < before;
      const std::uint64_t sum2 = sum + carry;
      const unsigned c2 = sum2 < sum;
      acc[q + i] = sum2;
      carry = c1 | c2;
    }
    for (int k = q + i; carry != 0 && k < kLimbs; ++k) {
      acc[k] += 1;
      carry = acc[k] == 0;
    }
  }

  std::uint64_t pos_[kLimbs];
  std::uint64_t neg_[kLimbs];
};

inline int signOf(double v) { return (v > 0.0) - (v < 0.0); }

/// Exact sign of orient(a, b, p) when the filter could not decide (rare: out of line).
[[gnu::noinline]] int orient2dSlow(double ay, double az, double by, double bz, double py, double pz) {
  const double dby = by - ay;
  const double dbz = bz - az;
  const double dpy = py - ay;
  const double dpz = pz - az;
  // A rounded difference is zero iff the operands are equal, and its sign is always exact, so
  // a product with a zero factor is exactly zero and otherwise has an exact sign.
  const bool z1 = dby == 0.0 || dpz == 0.0;
  const bool z2 = dbz == 0.0 || dpy == 0.0;
  if (z1 && z2) return 0;
  if (z1) return -signOf(dbz) * signOf(dpy);
  if (z2) return signOf(dby) * signOf(dpz);
  // Exact: by·pz − by·az − ay·pz − bz·py + bz·ay + az·py (the ay·az terms cancel).
  ExactSum s;
  s.add(1, by, pz);
  s.add(-1, by, az);
  s.add(-1, ay, pz);
  s.add(-1, bz, py);
  s.add(1, bz, ay);
  s.add(1, az, py);
  return s.sign();
}

/// Exact sign of orient(a, b, p) = (b_y − a_y)(p_z − a_z) − (b_z − a_z)(p_y − a_y) in the
/// (y, z = ψ) projection.
inline int orient2dSign(double ay, double az, double by, double bz, double py, double pz) {
  const double t1 = (by - ay) * (pz - az);
  const double t2 = (bz - az) * (py - ay);
  const double det = t1 - t2;
  // Each rounded difference, product and the final subtraction contribute at most u relative
  // (4u in all, second-order terms aside) plus an absolute 2^-1074 per underflowing product.
  const double bound = kErr2 * (std::abs(t1) + std::abs(t2)) + kTiny2;
  if (det > bound) return 1;
  if (det < -bound) return -1;
  return orient2dSlow(ay, az, by, bz, py, pz);
}

void addDet3(ExactSum& s, int sign, const Eigen::Vector3d& x, const Eigen::Vector3d& y, const Eigen::Vector3d& z) {
  // det[x; y; z] = x0(y1 z2 − y2 z1) − x1(y0 z2 − y2 z0) + x2(y0 z1 − y1 z0)
  s.add(sign, x[0], y[1], z[2]);
  s.add(-sign, x[0], y[2], z[1]);
  s.add(-sign, x[1], y[0], z[2]);
  s.add(sign, x[1], y[2], z[0]);
  s.add(sign, x[2], y[0], z[1]);
  s.add(-sign, x[2], y[1], z[0]);
}

int orient3dSlow(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                 const Eigen::Vector3d& p);

/// Exact sign of (p − a)·((b − a) × (c − a)).
inline int orient3dSign(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                 const Eigen::Vector3d& p) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = p[0] - a[0], wy = p[1] - a[1], wz = p[2] - a[2];
  const double m1 = uy * vz, m2 = uz * vy, m3 = uz * vx, m4 = ux * vz, m5 = ux * vy, m6 = uy * vx;
  const double det = wx * (m1 - m2) + wy * (m3 - m4) + wz * (m5 - m6);
  // Each of the six monomials passes through 3 rounded differences, 2 products, 1 subtraction
  // and 2 additions: at most ~8u relative of the permanent, plus underflow of the products
  // (at most 2^-1074 each, times a factor below 2^201 when it is multiplied again).
  const double perm = std::abs(wx) * (std::abs(m1) + std::abs(m2)) + std::abs(wy) * (std::abs(m3) + std::abs(m4)) +
                      std::abs(wz) * (std::abs(m5) + std::abs(m6));
  const double bound = kErr3 * perm + kTiny3;
  if (det > bound) return 1;
  if (det < -bound) return -1;
  return orient3dSlow(a, b, c, p);
}

/// Exact: det[b−a; c−a; p−a] = det[b; c; p] − det[a; c; p] − det[b; a; p] − det[b; c; a].
[[gnu::noinline]] int orient3dSlow(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                   const Eigen::Vector3d& p) {
  ExactSum s;
  addDet3(s, 1, b, c, p);
  addDet3(s, -1, a, c, p);
  addDet3(s, -1, b, a, p);
  addDet3(s, -1, b, c, a);
  return s.sign();
}

// The data a query reads for one candidate triangle, one cache line: its projected vertices and
// its x-range.
struct alignas(64) CellTri {
  double y[3], z[3];   // vertices in the mesh's order (counter-clockwise from outside)
  float xmin, xmax;    // x-range rounded outward
  std::uint32_t id;    // index of its x-coordinates in Impl::xs
};
static_assert(sizeof(CellTri) == 64, "one cache line");

float floatBelow(double v) {
  if (!(v > -3e38)) return -HUGE_VALF;
  if (v > 3e38) return 3e38f;
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -HUGE_VALF);
  return f;
}
float floatAbove(double v) {
  if (!(v < 3e38)) return HUGE_VALF;
  if (v < -3e38) return -3e38f;
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, HUGE_VALF);
  return f;
}

/// Side of p' (the perturbed query) of the directed edge P → Q, in canonical order.
inline int edgeSide(double Py, double Pz, double Qy, double Qz, double py, double pz) {
  const int o = orient2dSign(Py, Pz, Qy, Qz, py, pz);
  if (o != 0) return o;
  // orient(P, Q, p') = orient(P, Q, p) − ε (Q_z − P_z) + ε² (Q_y − P_y).
  if (Pz != Qz) return Pz > Qz ? 1 : -1;
  return signOf(Qy - Py);  // 0 only for an edge parallel to the ray
}

}  // namespace

struct PointInMesh::Impl {
  std::vector<CellTri> tris;                 // triangles with a non-zero projected area
  std::vector<std::array<double, 3>> xs;     // their vertices' x, for orient3d
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0, zmin = 0, zmax = 0;
  // The ray test's grid over the (y, ψ) box (the shared planar grid with x := y, y := ψ):
  // indices into tris, cell by cell.
  geometry::PlanarGridLayout yz;
  geometry::PlanarCellLists<std::uint32_t> cell_tris;

  // Classification grid over the 3D box: cells whose (slightly grown) box meets no triangle's
  // bounding box lie wholly on one side of the closed surface, so one exact test at a cell of
  // each connected run of such cells classifies all of them; only cells near the surface
  // (kBoundary) fall back to the ray test. Answers are exactly those of the ray test.
  // (Three-dimensional, so not the shared planar grid.)
  enum Class : std::uint8_t { kBoundary = 0, kOutside = 1, kInside = 2 };
  std::vector<std::uint8_t> klass;  // gx·gy·gz cells, x fastest
  int grid_nx = 0, grid_ny = 0, grid_nz = 0;
  double grid_sx = 0, grid_sy = 0, grid_sz = 0;  // cells per unit along x, y, ψ

  std::size_t gridCell(double x, double y, double z) const {
    const auto index = [](double t, int n) {
      const int k = t > 0.0 ? static_cast<int>(t) : 0;
      return k < n ? k : n - 1;
    };
    return (static_cast<std::size_t>(index((z - zmin) * grid_sz, grid_nz)) * grid_ny +
            index((y - ymin) * grid_sy, grid_ny)) * grid_nx +
           index((x - xmin) * grid_sx, grid_nx);
  }
  bool rayParity(double px, double py, double pz) const;
  void buildClassificationGrid(const TriangleMesh& mesh);

  // A rectangle containing every point whose cell is (cy, cz), generously inflated against the
  // rounding of the layout's cell map (monotone: a point inside a triangle's projected bounding
  // box always falls in one of the cells that box was registered in).
  void cellRect(int cy, int cz, double& y0, double& y1, double& z0, double& z1) const {
    const double wy = yz.cellWidth(), wz = yz.cellHeight();
    const double gy = 1e-6 * wy + 16.0 * kUnitRoundoff * (std::abs(ymin) + std::abs(ymax));
    const double gz = 1e-6 * wz + 16.0 * kUnitRoundoff * (std::abs(zmin) + std::abs(zmax));
    y0 = cy == 0 ? -HUGE_VAL : ymin + cy * wy - gy;
    y1 = cy == yz.nx() - 1 ? HUGE_VAL : ymin + (cy + 1) * wy + gy;
    z0 = cz == 0 ? -HUGE_VAL : zmin + cz * wz - gz;
    z1 = cz == yz.ny() - 1 ? HUGE_VAL : zmin + (cz + 1) * wz + gz;
  }
};

namespace {

// True if a line of an edge of the projected triangle (orientation `side`) strictly separates
// it from the rectangle (exact predicates; infinite rectangle sides are clamped to the box).
bool separated(const CellTri& t, int side, double y0, double y1, double z0, double z1) {
  const double cy[4] = {y0, y1, y1, y0}, cz[4] = {z0, z0, z1, z1};
  for (int k = 0; k < 3; ++k) {
    const int k1 = k == 2 ? 0 : k + 1;
    bool all_out = true;
    for (int c = 0; c < 4 && all_out; ++c) {
      all_out = orient2dSign(t.y[k], t.z[k], t.y[k1], t.z[k1], cy[c], cz[c]) * side < 0;
    }
    if (all_out) return true;
  }
  return false;
}

}  // namespace

// See Impl::klass. Cell sizes follow the triangles (about twice their mean extent per axis, at
// most kGridCellsPerTriangle cells per triangle, at most 1024 per axis).
void PointInMesh::Impl::buildClassificationGrid(const TriangleMesh& mesh) {
  Impl& m = *this;
  constexpr double kGridCellsPerTriangle = 8.0;
  const double w[3] = {m.xmax - m.xmin, m.ymax - m.ymin, m.zmax - m.zmin};
  if (!(w[0] > 0.0 && w[1] > 0.0 && w[2] > 0.0) || mesh.triangles.empty()) return;
  double mean[3] = {0, 0, 0};
  for (const auto& t : mesh.triangles) {
    for (int a = 0; a < 3; ++a) {
      const double v0 = mesh.vertices[t[0]][a], v1 = mesh.vertices[t[1]][a], v2 = mesh.vertices[t[2]][a];
      mean[a] += std::max({v0, v1, v2}) - std::min({v0, v1, v2});
    }
  }
  const double nt = static_cast<double>(mesh.triangles.size());
  double n[3];
  for (int a = 0; a < 3; ++a) n[a] = w[a] / std::max(2.0 * mean[a] / nt, w[a] / 1024.0);
  const double total = n[0] * n[1] * n[2], budget = kGridCellsPerTriangle * nt;
  const double f = total > budget ? std::cbrt(budget / total) : 1.0;
  int g[3];
  for (int a = 0; a < 3; ++a) g[a] = static_cast<int>(std::clamp(std::floor(n[a] * f), 1.0, 1024.0));
  m.grid_nx = g[0], m.grid_ny = g[1], m.grid_nz = g[2];
  m.grid_sx = g[0] / w[0], m.grid_sy = g[1] / w[1], m.grid_sz = g[2] / w[2];
  const std::size_t cells = static_cast<std::size_t>(g[0]) * g[1] * g[2];
  m.klass.assign(cells, kOutside);
  std::vector<std::uint8_t> near(cells, 0);
  // Mark every cell that a triangle's bounding box, grown by a margin far above the rounding of
  // gridCell (a few ulp of the coordinates), may overlap.
  const double lo[3] = {m.xmin, m.ymin, m.zmin};
  const double c[3] = {m.grid_sx, m.grid_sy, m.grid_sz};
  const auto clampCell = [&](double v, int a) {
    const double t = std::floor((v - lo[a]) * c[a]);
    return static_cast<int>(std::clamp(t, 0.0, static_cast<double>(g[a] - 1)));
  };
  for (const auto& t : mesh.triangles) {
    int c0[3], c1[3];
    for (int a = 0; a < 3; ++a) {
      const double v0 = mesh.vertices[t[0]][a], v1 = mesh.vertices[t[1]][a], v2 = mesh.vertices[t[2]][a];
      const double margin = 1e-9 * w[a] + 64.0 * kUnitRoundoff * (std::abs(lo[a]) + w[a]);
      c0[a] = clampCell(std::min({v0, v1, v2}) - margin, a);
      c1[a] = clampCell(std::max({v0, v1, v2}) + margin, a);
    }
    for (int k = c0[2]; k <= c1[2]; ++k) {
      for (int j = c0[1]; j <= c1[1]; ++j) {
        for (int i = c0[0]; i <= c1[0]; ++i) near[(static_cast<std::size_t>(k) * g[1] + j) * g[0] + i] = 1;
      }
    }
  }
  // Flood-fill the cells that meet no triangle (6-connected runs); classify each run by one
  // exact ray test at the centre of its first cell.
  std::vector<std::uint8_t> seen(cells, 0);
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < cells; ++start) {
    if (near[start]) {
      m.klass[start] = kBoundary;
      continue;
    }
    if (seen[start]) continue;
    const int si = static_cast<int>(start % g[0]);
    const int sj = static_cast<int>((start / g[0]) % g[1]);
    const int sk = static_cast<int>(start / (static_cast<std::size_t>(g[0]) * g[1]));
    const bool inside = m.rayParity(m.xmin + (si + 0.5) / m.grid_sx, m.ymin + (sj + 0.5) / m.grid_sy,
                                    m.zmin + (sk + 0.5) / m.grid_sz);
    const auto label = inside ? kInside : kOutside;
    stack.assign(1, start);
    seen[start] = 1;
    while (!stack.empty()) {
      const std::size_t cell = stack.back();
      stack.pop_back();
      m.klass[cell] = label;
      const int i = static_cast<int>(cell % g[0]);
      const int j = static_cast<int>((cell / g[0]) % g[1]);
      const int k = static_cast<int>(cell / (static_cast<std::size_t>(g[0]) * g[1]));
      const auto visit = [&](int ii, int jj, int kk) {
        if (ii < 0 || jj < 0 || kk < 0 || ii >= g[0] || jj >= g[1] || kk >= g[2]) return;
        const std::size_t next = (static_cast<std::size_t>(kk) * g[1] + jj) * g[0] + ii;
        if (near[next] || seen[next]) return;
        seen[next] = 1;
        stack.push_back(next);
      };
      visit(i - 1, j, k), visit(i + 1, j, k), visit(i, j - 1, k), visit(i, j + 1, k), visit(i, j, k - 1),
          visit(i, j, k + 1);
    }
  }
}

PointInMesh::PointInMesh(const TriangleMesh& mesh, const std::string& name) : impl_(std::make_unique<Impl>()) {
  validateClosedMesh(mesh, name);
  for (const auto& v : mesh.vertices) {
    if (!(v.cwiseAbs().maxCoeff() <= kMaxCoordinate)) {
      throw MeshError("mesh '" + name + "': vertex coordinate beyond 2^200 (exact predicates would overflow)");
    }
  }
  Impl& m = *impl_;
  m.xmin = m.xmax = mesh.vertices.front().x();
  m.ymin = m.ymax = mesh.vertices.front().y();
  m.zmin = m.zmax = mesh.vertices.front().z();
  for (const auto& v : mesh.vertices) {
    m.xmin = std::min(m.xmin, v.x());
    m.xmax = std::max(m.xmax, v.x());
    m.ymin = std::min(m.ymin, v.y());
    m.ymax = std::max(m.ymax, v.y());
    m.zmin = std::min(m.zmin, v.z());
    m.zmax = std::max(m.zmax, v.z());
  }

  // Only triangles with a non-zero projected area can ever be crossed (for the others the three
  // edge sides of p' are never all equal): skip them.
  std::vector<CellTri>& tris = m.tris;
  std::vector<int> sides;
  tris.reserve(mesh.triangles.size());
  m.xs.reserve(mesh.triangles.size());
  double sum_wy = 0.0, sum_wz = 0.0;
  for (const auto& t : mesh.triangles) {
    CellTri h;
    const Eigen::Vector3d* v[3];
    for (int k = 0; k < 3; ++k) {
      v[k] = &mesh.vertices[static_cast<std::size_t>(t[k])];
      h.y[k] = v[k]->y();
      h.z[k] = v[k]->z();
    }
    const int side = orient2dSign(h.y[0], h.z[0], h.y[1], h.z[1], h.y[2], h.z[2]);
    if (side == 0) continue;
    h.xmin = floatBelow(std::min({v[0]->x(), v[1]->x(), v[2]->x()}));
    h.xmax = floatAbove(std::max({v[0]->x(), v[1]->x(), v[2]->x()}));
    h.id = static_cast<std::uint32_t>(tris.size());
    m.xs.push_back({v[0]->x(), v[1]->x(), v[2]->x()});
    sum_wy += std::max({h.y[0], h.y[1], h.y[2]}) - std::min({h.y[0], h.y[1], h.y[2]});
    sum_wz += std::max({h.z[0], h.z[1], h.z[2]}) - std::min({h.z[0], h.z[1], h.z[2]});
    tris.push_back(h);
    sides.push_back(side);
  }

  // Grid over the (y, ψ) box: cells about the size of an average projected triangle, about
  // kCellsPerTriangle cells per triangle in all.
  const double wy = m.ymax - m.ymin;
  const double wz = m.zmax - m.zmin;
  const std::size_t nt = tris.size();
  int ny = 1, nz = 1;
  if (nt > 0 && wy > 0.0 && wz > 0.0) {
    const double ay = std::max(sum_wy / nt, wy * 1e-6);
    const double az = std::max(sum_wz / nt, wz * 1e-6);
    const double target = kCellsPerTriangle * static_cast<double>(nt);
    const double f = std::sqrt(target * ay * az / (wy * wz));
    ny = static_cast<int>(std::clamp(std::round(wy / ay * f), 1.0, 2048.0));
    nz = static_cast<int>(std::clamp(std::round(wz / az * f), 1.0, 2048.0));
  }
  m.yz = geometry::PlanarGridLayout::withCounts({m.ymin, m.zmin, m.ymax, m.zmax}, ny, nz);
  // Register each triangle in the cells its projection may touch: the cells of its bounding box
  // (the cells of its extreme coordinates) minus those an edge line separates from it.
  geometry::PlanarCellLists<std::uint32_t>::Builder cell_tris(m.yz);
  for (std::size_t i = 0; i < nt; ++i) {
    const CellTri& h = tris[i];
    const double ylo = std::min({h.y[0], h.y[1], h.y[2]}), yhi = std::max({h.y[0], h.y[1], h.y[2]});
    const double zlo = std::min({h.z[0], h.z[1], h.z[2]}), zhi = std::max({h.z[0], h.z[1], h.z[2]});
    const geometry::PlanarCellRange r = m.yz.cellsOf({ylo, zlo, yhi, zhi});
    const int cy0 = r.ix0, cy1 = r.ix1, cz0 = r.iy0, cz1 = r.iy1;
    const bool single = r.single();
    for (int cz = cz0; cz <= cz1; ++cz) {
      for (int cy = cy0; cy <= cy1; ++cy) {
        if (!single) {
          double y0, y1, z0, z1;
          m.cellRect(cy, cz, y0, y1, z0, z1);
          if (separated(h, sides[i], std::max(y0, ylo), std::min(y1, yhi), std::max(z0, zlo), std::min(z1, zhi))) {
            continue;
          }
        }
        cell_tris.add(m.yz.cellIndex(cy, cz), static_cast<std::uint32_t>(i));
      }
    }
  }
  m.cell_tris = std::move(cell_tris).finish();

  m.buildClassificationGrid(mesh);
}

PointInMesh::~PointInMesh() = default;
PointInMesh::PointInMesh(PointInMesh&&) noexcept = default;
PointInMesh& PointInMesh::operator=(PointInMesh&&) noexcept = default;

bool PointInMesh::contains(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  const double px = p.x(), py = p.y(), pz = p.z();
  // Outside the box (or NaN): outside. A point before the box in x sees every crossing of the
  // closed surface, an even number; the other sides see none.
  if (!(px >= m.xmin && px <= m.xmax && py >= m.ymin && py <= m.ymax && pz >= m.zmin && pz <= m.zmax)) {
    return false;
  }
  if (!m.klass.empty()) {
    const std::uint8_t k = m.klass[m.gridCell(px, py, pz)];
    if (k != Impl::kBoundary) return k == Impl::kInside;
  }
  return m.rayParity(px, py, pz);
}

bool PointInMesh::Impl::rayParity(double px, double py, double pz) const {
  const Impl& m = *this;
  const Eigen::Vector3d p(px, py, pz);
  const std::size_t cell = m.yz.cellOf(py, pz);
  const std::uint32_t* it = m.cell_tris.begin(cell);
  const std::uint32_t* const end = m.cell_tris.end(cell);
  bool inside = false;
  for (; it != end; ++it) {
    const CellTri& h = m.tris[*it];
    if (px > h.xmax) continue;  // the triangle is behind p whatever the crossing point
    int side = 0;
    bool crossed = true;
    for (int k = 0; k < 3; ++k) {
      const int k1 = k == 2 ? 0 : k + 1;
      // Canonical endpoint order (lexicographic in (y, ψ)) so both triangles sharing the edge
      // compute bit-identical results.
      const bool forward = h.y[k] < h.y[k1] || (h.y[k] == h.y[k1] && h.z[k] < h.z[k1]);
      const int s = forward ? edgeSide(h.y[k], h.z[k], h.y[k1], h.z[k1], py, pz)
                            : -edgeSide(h.y[k1], h.z[k1], h.y[k], h.z[k], py, pz);
      if (s == 0 || (side != 0 && s != side)) {
        crossed = false;
        break;
      }
      side = s;
    }
    if (!crossed) continue;
    // p' is inside the projection, whose orientation is `side` (the sign of the x-component of
    // the triangle's normal). The plane meets the ray at p + s·e_x with s = −orient3d/n_x: ahead
    // iff orient3d and n_x have opposite signs; certainly ahead if p.x < xmin.
    if (px < h.xmin) {
      inside = !inside;
    } else {
      const std::array<double, 3>& x = m.xs[h.id];
      const Eigen::Vector3d a(x[0], h.y[0], h.z[0]), b(x[1], h.y[1], h.z[1]), c(x[2], h.y[2], h.z[2]);
      if (orient3dSign(a, b, c, p) * side < 0) inside = !inside;
    }
  }
  return inside;
}

}  // namespace ezlift::meshes
