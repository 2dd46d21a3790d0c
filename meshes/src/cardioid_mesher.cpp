#include "ezlift/meshes/cardioid_mesher.h"

#include "unit_roundoff.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ezlift/geometry/angle.h"

namespace ezlift::meshes {
namespace {

using geometry::kTwoPi;

constexpr int kMinSteps = 8;                 // Δ ≤ π/4: the proof needs Δ < π/2

struct ModelBounds {
  double r_max;  // M0 = sup ρ
  double r_min;  // r_m = inf ρ lower bound
  double slope;  // σ ≥ sup |ρ'|
  double curv;   // κ ≥ sup |ρ''| (+∞ for a model with kinks)
  const geometry::RangeModel* range;  // for interpolationErrorBound(Δ)
};

ModelBounds readBounds(const geometry::RangeModel& range) {
  const ModelBounds b{range.maxRange(), range.minRange(), range.slopeBound(), range.curvatureBound(), &range};
  const auto ok = [](double v) { return std::isfinite(v) && v >= 0.0; };
  // The curvature bound may be +∞ (a table's kinks): only interpolationErrorBound uses it.
  if (!ok(b.r_max) || !ok(b.r_min) || !ok(b.slope) || !(b.curv >= 0.0) || b.r_min > b.r_max) {
    std::ostringstream msg;
    msg << "meshZone: range model '" << range.name()
        << "' has bounds that are not finite and non-negative with minRange <= maxRange (maxRange "
        << b.r_max << ", minRange " << b.r_min << ", slopeBound " << b.slope << ", curvatureBound "
        << b.curv << ")";
    throw std::invalid_argument(msg.str());
  }
  return b;
}

/// Smallest e ≥ 0 with (1 − β) e ≥ α + γ / (e + r_m), i.e. the positive root of
/// (1 − β) e (e + r_m) − α (e + r_m) − γ = 0 (the left side minus the right is increasing in e).
double solveOffset(double alpha, double beta, double gamma, double r_m) {
  const double a = 1.0 - beta;
  const double b = a * r_m - alpha;
  const double c = alpha * r_m + gamma;  // ≥ 0
  const double disc = b * b + 4.0 * a * c;
  // Numerically stable root of a e² + b e − c = 0 (the larger one).
  double e;
  if (b <= 0.0) {
    e = (-b + std::sqrt(disc)) / (2.0 * a);
  } else {
    e = (c > 0.0) ? (2.0 * c) / (b + std::sqrt(disc)) : 0.0;
  }
  // Guard the rounding of the root: step up until the inequality holds in floating point too.
  const auto holds = [&](double x) {
    const double den = x + r_m;
    const double g = den > 0.0 ? gamma / den : (gamma > 0.0 ? HUGE_VAL : 0.0);
    return a * x >= alpha + g;
  };
  for (int k = 0; k < 64 && !holds(e); ++k) e = std::max(e * (1.0 + 4.0 * kUnitRoundoff), e + 0x1p-1070);
  return e;
}

/// ρ at the body angles u_j = jΔ of a ring (evaluated at α = −u_j), checked against the model's
/// own bounds. These exact node values are the vertex radii minus e, and the bound uses them.
std::vector<double> nodeRanges(const geometry::RangeModel& range, const ModelBounds& m, int n) {
  const double delta = kTwoPi / n;
  std::vector<double> rho(static_cast<std::size_t>(n));
  const double tol = 1e-9 * (m.r_max + 1.0);
  for (int j = 0; j < n; ++j) {
    const double v = range.range(-j * delta);
    if (!std::isfinite(v) || v < m.r_min - tol || v > m.r_max + tol) {
      std::ostringstream msg;
      msg << "meshZone: range model '" << range.name() << "' returns " << v << " at relative angle " << -j * delta
          << ", outside its own [minRange, maxRange] = [" << m.r_min << ", " << m.r_max << "]";
      throw std::invalid_argument(msg.str());
    }
    rho[static_cast<std::size_t>(j)] = std::max(v, 0.0);
  }
  return rho;
}

/// The bound of docs/mesh_error_bound.md (section "The bound"), with `e_floor` as a lower limit
/// on the offset. `rho` holds the node values ρ_j, j = 0 … N − 1.
ZoneMeshBound computeBound(const ModelBounds& m, const std::vector<double>& rho, double center_magnitude,
                           double e_floor) {
  const int n = static_cast<int>(rho.size());
  const double delta = kTwoPi / n;
  const double d2 = delta * delta;
  const double c = std::cos(0.5 * delta);  // chord factor cos(Δ/2)
  const double eta = d2 * delta / 16.0;     // |φ_D − tΔ| ≤ Δ³/16
  const double eps = d2 / (8.0 * c);        // q − |D| ≤ ε q
  const double sigma = m.slope;
  const double onep = (1.0 + eps) * (1.0 + eps);
  const double sag = (delta + eta) * (delta + eta) / (8.0 * c);
  // Allowance for rounding of the vertex coordinates, ring headings and node values (LU).
  const double fp = 64.0 * kUnitRoundoff * (center_magnitude + m.r_max + sigma);

  // |ρ − Iρ| ≤ I(Δ): κΔ²/8 for a smooth model, the kinks' slope jumps for a table.
  const double interp = m.range->interpolationErrorBound(delta);
  if (!std::isfinite(interp) || !(interp >= 0.0)) {
    throw std::invalid_argument("meshZone: range model '" + m.range->name() +
                                "' has no finite interpolation error bound");
  }
  const double kink = sigma * eta;         // shift of the interpolant's kink from tΔ to φ_D
  // Coefficient of e common to all pairs: ŵ-vs-linear weight term, harmonic-mean term and
  // sagitta (each grows with the radii, which contain e).
  const double beta = (d2 / 16.0) * eps + eps * eps / (4.0 * c) + sag;

  // One pair of consecutive nodes (ρ_lo, ρ_hi, X = ρ_hi − ρ_lo) per slice-polygon edge family:
  //   deficit ≤ κΔ²/8 + ση + (Δ²/16)(X + ε(ρ_hi + e)) + [(1+ε)X + ε(e + ρ_lo)]²/(4c(e + ρ_lo))
  //             + (ρ_hi + e)(Δ + η)²/(8c)
  // and e must be at least the deficit; the square expands to the γ/(e + ρ_lo) form solved below.
  double e = 0.0;
  double excess_x = 0.0;  // max over pairs of (Δ²/16)(X + ε ρ_hi)
  for (int j = 0; j < n; ++j) {
    const double r0 = rho[static_cast<std::size_t>(j)];
    const double r1 = rho[static_cast<std::size_t>((j + 1) % n)];
    const double lo = std::min(r0, r1), hi = std::max(r0, r1), x = hi - lo;
    const double weight = (d2 / 16.0) * (x + eps * hi);
    const double alpha = interp + kink + weight + (1.0 + eps) * eps * x / (2.0 * c) + eps * eps * lo / (4.0 * c) +
                         hi * sag + fp;
    const double gamma = onep * x * x / (4.0 * c);
    e = std::max(e, solveOffset(alpha, beta, gamma, lo));
    excess_x = std::max(excess_x, weight);
  }
  e = std::max({e, e_floor, fp});

  // Outward deviation: R − ρ ≤ e + κΔ²/8 + ση + (Δ²/16)(X + ε(ρ_hi + e)).
  ZoneMeshBound out;
  out.radial_offset = e;
  out.error_bound = e + interp + kink + excess_x + (d2 / 16.0) * eps * e + fp;
  // Round the sum up a little so that the reported bound is an upper bound in exact arithmetic.
  out.error_bound *= 1.0 + 16.0 * kUnitRoundoff;
  return out;
}

}  // namespace

ZoneMeshBound zoneMeshBound(const geometry::RangeModel& range, int angular_steps, double center_magnitude) {
  if (angular_steps < kMinSteps) {
    throw std::invalid_argument("zoneMeshBound: angular_steps must be >= " + std::to_string(kMinSteps));
  }
  if (!std::isfinite(center_magnitude) || center_magnitude < 0.0) {
    throw std::invalid_argument("zoneMeshBound: center_magnitude must be finite and >= 0");
  }
  const ModelBounds bounds = readBounds(range);
  return computeBound(bounds, nodeRanges(range, bounds, angular_steps), center_magnitude, 0.0);
}

namespace {

/// The ring size N meshZone picks for `zone` and its proven bound (the resolution search).
std::pair<int, ZoneMeshBound> chooseRingSize(const geometry::EngagementZone& zone, const ZoneMeshOptions& options) {
  const double max_error = options.max_error;
  if (!std::isfinite(max_error) || !(max_error > 0.0)) {
    std::ostringstream msg;
    msg << "meshZone: max_error must be finite and > 0 (got " << max_error << ")";
    throw std::invalid_argument(msg.str());
  }
  const geometry::RangeModel& range = zone.range();
  const ModelBounds bounds = readBounds(range);
  const Eigen::Vector2d center = zone.center();
  if (!std::isfinite(options.center_allowance) || options.center_allowance < 0.0) {
    std::ostringstream msg;
    msg << "meshZone: center_allowance must be finite and >= 0 (got " << options.center_allowance << ")";
    throw std::invalid_argument(msg.str());
  }
  const double center_magnitude =
      std::max({std::abs(center.x()), std::abs(center.y()), options.center_allowance});
  // A floor on e keeps the tube non-degenerate for a zone of zero range; it never binds for a
  // zone of non-trivial size (there e is of the order of max_error). A tolerance far above the
  // zone's size (max_error 1e300) must not push the vertices out by max_error/1000 (their
  // triangles' areas overflowed to a "degenerate" mesh): the floor is a thousandth of the
  // tolerance or of the zone's size (at least 1 LU), whichever is smaller.
  const double e_floor = 1e-3 * std::min(max_error, std::max(bounds.r_max, 1.0));

  // Smallest N whose proven bound meets the tolerance.
  int n = kMinSteps;
  ZoneMeshBound bound{};
  const auto boundAt = [&](int steps) {
    return computeBound(bounds, nodeRanges(range, bounds, steps), center_magnitude, e_floor);
  };
  if (!std::isfinite(bounds.curv)) {
    // A model with kinks (a table): its interpolation bound is not monotone in N (it drops when
    // the nodes fall on the kinks), so scan N upwards and take the first that meets it.
    for (n = kMinSteps; n <= kMaxZoneMeshSteps; ++n) {
      bound = boundAt(n);
      if (bound.error_bound <= max_error) break;
    }
    if (n > kMaxZoneMeshSteps) {
      std::ostringstream msg;
      msg << "meshZone: max_error " << max_error << " LU is too small for a zone of range " << bounds.r_max
          << " LU with kinks: no ring size up to " << kMaxZoneMeshSteps << " meets it (bound at the cap "
          << bound.error_bound << " LU)";
      throw std::invalid_argument(msg.str());
    }
  } else {
  // The bound decreases with N (its terms grow with Δ; the node values only shift it slightly),
  // so: jump near the answer, then walk.
  bound = boundAt(n);
  while (bound.error_bound > max_error) {
    if (n >= kMaxZoneMeshSteps) {
      // Estimate the resolution that would be needed (the bound is ~ C/N²).
      const double needed = n * std::sqrt(bound.error_bound / max_error);
      std::ostringstream msg;
      msg << "meshZone: max_error " << max_error << " LU is too small for a zone of range "
          << bounds.r_max << " LU: it would need "
          << (needed < 1e15 ? "about " + std::to_string(static_cast<long long>(std::ceil(needed))) : "more than 1e15")
          << " vertices per ring (cap " << kMaxZoneMeshSteps << ", bound at the cap "
          << bound.error_bound << " LU)";
      throw std::invalid_argument(msg.str());
    }
    // Jump close to the answer (bound ~ 1/N²), then refine one step at a time.
    // (Clamped as a double first: for a tiny max_error the jump exceeds int's range.)
    const double jump = std::floor(n * std::sqrt(bound.error_bound / max_error) * 0.98);
    const int guess = jump < kMaxZoneMeshSteps ? static_cast<int>(jump) : kMaxZoneMeshSteps;
    n = std::min(kMaxZoneMeshSteps, std::max(n + 1, guess));
    bound = boundAt(n);
  }
  // The jump may overshoot by a step or two: walk back while the smaller N still works.
  while (n > kMinSteps) {
    const ZoneMeshBound smaller = boundAt(n - 1);
    if (smaller.error_bound > max_error) break;
    --n;
    bound = smaller;
  }
  }

  return {n, bound};
}

}  // namespace

int zoneMeshRingSize(const geometry::EngagementZone& zone, const ZoneMeshOptions& options) {
  return chooseRingSize(zone, options).first;
}

ZoneMesh meshZone(const geometry::EngagementZone& zone, const ZoneMeshOptions& options) {
  const std::pair<int, ZoneMeshBound> chosen = chooseRingSize(zone, options);
  const int n = chosen.first;
  const ZoneMeshBound bound = chosen.second;
  const geometry::RangeModel& range = zone.range();
  const ModelBounds bounds = readBounds(range);
  const Eigen::Vector2d center = zone.center();
  const double delta = kTwoPi / n;
  const double e = bound.radial_offset;

  // Radii r_j = ρ(α = −u_j) + e (the node values the bound was computed from).
  std::vector<double> radius = nodeRanges(range, bounds, n);
  for (double& r : radius) r += e;
  // World directions of the N wedge boundaries, shared bit-for-bit by the vertices on each.
  std::vector<double> cos_m(static_cast<std::size_t>(n)), sin_m(static_cast<std::size_t>(n));
  for (int m = 0; m < n; ++m) {
    const double a = kTwoPi * m / n;
    cos_m[static_cast<std::size_t>(m)] = std::cos(a);
    sin_m[static_cast<std::size_t>(m)] = std::sin(a);
  }

  constexpr int kMargin = 1;  // rings beyond [0, 2π] on each side
  const int rings = n + 2 * kMargin + 1;
  ZoneMesh out;
  out.angular_steps = n;
  out.step_rad = delta;
  out.radial_offset = e;
  out.error_bound = bound.error_bound;
  out.psi_min = -kMargin * delta;
  out.psi_max = (n + kMargin) * delta;

  TriangleMesh& mesh = out.mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(rings) * n + 2);
  mesh.triangles.reserve(static_cast<std::size_t>(2) * n * rings);
  for (int i = 0; i < rings; ++i) {
    const double psi = (i - kMargin) * delta;
    for (int j = 0; j < n; ++j) {
      // World angle index (i + j − margin) mod N: vertex (i, j) and (i + 1, j − 1) share it.
      const int m = ((i + j - kMargin) % n + n) % n;
      const double r = radius[static_cast<std::size_t>(j)];
      mesh.vertices.emplace_back(center.x() + r * cos_m[static_cast<std::size_t>(m)],
                                 center.y() + r * sin_m[static_cast<std::size_t>(m)], psi);
    }
  }
  const int bottom = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(center.x(), center.y(), out.psi_min);
  const int top = bottom + 1;
  mesh.vertices.emplace_back(center.x(), center.y(), out.psi_max);

  const auto v = [n](int i, int j) { return i * n + ((j % n) + n) % n; };
  for (int i = 0; i + 1 < rings; ++i) {
    for (int j = 0; j < n; ++j) {
      // Quad in one world wedge: bottom (i, j) → (i, j + 1), top (i + 1, j − 1) → (i + 1, j);
      // diagonal (i, j)–(i + 1, j) at constant body angle u_j. Counter-clockwise from outside.
      mesh.triangles.push_back({v(i, j), v(i, j + 1), v(i + 1, j)});
      mesh.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j - 1)});
    }
  }
  for (int j = 0; j < n; ++j) {
    mesh.triangles.push_back({bottom, v(0, j + 1), v(0, j)});                  // normal −ψ
    mesh.triangles.push_back({top, v(rings - 1, j), v(rings - 1, j + 1)});     // normal +ψ
  }
  validateClosedMesh(mesh, "zone mesh");
  return out;
}

}  // namespace ezlift::meshes
