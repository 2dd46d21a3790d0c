// The zone mesher checked against the analytic solid: exact mesh slices (the build-time
// self-check of the proven bound), a point-in-solid oracle on random states, volumes, and the
// resolution rule, for the cardioid and for range models defined here.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/bez_range.h"
#include "ezlift/geometry/cardioid_range.h"
#include "ezlift/geometry/table_range.h"
#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/meshes/cardioid_mesher.h"
#include "ezlift/meshes/zone_meshes.h"
#include "ezlift/meshes/point_in_mesh.h"

using namespace ezlift;
using geometry::EngagementZone;
using geometry::kPi;
using geometry::kTwoPi;
using geometry::LiftedState;
using geometry::RangeModel;
using meshes::meshZone;
using meshes::PointInMesh;
using meshes::ZoneMesh;
using meshes::ZoneMeshOptions;

namespace {

// ρ(α) = R sin⁴(α/2): a flat (fourth-order) zero instead of the cardioid's cusp.
// ρ' = 2R sin³(α/2) cos(α/2), |ρ'| ≤ 0.6495 R; ρ'' = R s²(3 − 4s²) with s = sin(α/2), |ρ''| ≤ R.
class Sin4Range final : public RangeModel {
 public:
  explicit Sin4Range(double r) : r_(r) {}
  double range(double a) const override { return r_ * std::pow(std::sin(0.5 * a), 4); }
  double rangeDerivative(double a) const override {
    return 2.0 * r_ * std::pow(std::sin(0.5 * a), 3) * std::cos(0.5 * a);
  }
  double maxRange() const override { return r_; }
  double minRange() const override { return 0.0; }
  double slopeBound() const override { return 0.65 * r_; }
  double curvatureBound() const override { return r_; }
  std::string name() const override { return "sin4"; }

 private:
  double r_;
};

// ρ(α) = 0.05 + 0.04 cos α + 0.02 cos 2α: not a cardioid, never zero (min 0.02 at cos α = −½,
// max 0.11 at α = 0), with a dent behind the zone. |ρ'| ≤ 0.08, |ρ''| ≤ 0.12.
class TrigRange final : public RangeModel {
 public:
  double range(double a) const override { return 0.05 + 0.04 * std::cos(a) + 0.02 * std::cos(2.0 * a); }
  double rangeDerivative(double a) const override { return -0.04 * std::sin(a) - 0.04 * std::sin(2.0 * a); }
  double maxRange() const override { return 0.11; }
  double minRange() const override { return 0.02; }
  double slopeBound() const override { return 0.08; }
  double curvatureBound() const override { return 0.12; }
  std::string name() const override { return "trig"; }
};

// ρ(α) = 0.1 + 0.05 cos 5α: five lobes, large curvature for its size. |ρ'| ≤ 0.25, |ρ''| ≤ 1.25.
class LobedRange final : public RangeModel {
 public:
  double range(double a) const override { return 0.1 + 0.05 * std::cos(5.0 * a); }
  double rangeDerivative(double a) const override { return -0.25 * std::sin(5.0 * a); }
  double maxRange() const override { return 0.15; }
  double minRange() const override { return 0.05; }
  double slopeBound() const override { return 0.25; }
  double curvatureBound() const override { return 1.25; }
  std::string name() const override { return "lobed"; }
};

// A model that lies about its bounds.
class BrokenRange final : public RangeModel {
 public:
  explicit BrokenRange(double slope) : slope_(slope) {}
  double range(double) const override { return 0.1; }
  double rangeDerivative(double) const override { return 0.0; }
  double maxRange() const override { return 0.1; }
  double minRange() const override { return 0.1; }
  double slopeBound() const override { return slope_; }
  double curvatureBound() const override { return 0.0; }
  std::string name() const override { return "broken"; }

 private:
  double slope_;
};

// ½∫ρ² and ∫ρ over a period (trapezoid rule: spectrally accurate for smooth periodic ρ, and
// exact to rounding for trigonometric polynomials of low degree).
struct Moments {
  double area;
  double integral;
};
Moments moments(const RangeModel& range) {
  constexpr int kN = 1 << 16;
  double a = 0.0, s = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double r = range.range(kTwoPi * i / kN);
    a += r * r;
    s += r;
  }
  return {0.5 * a * kTwoPi / kN, s * kTwoPi / kN};
}

double clearance(const EngagementZone& zone, double x, double y, double psi) {
  return -zone.constraint(LiftedState{x, y, psi});  // d − ρ(ψ − λ)
}

// Exact slices of the mesh on the plane ψ: every triangle crossing it gives a segment; sampled
// densely, each boundary point must be outside the analytic solid (margin ≥ 0) and within the
// proven error bound of it.
struct SliceStats {
  double min_margin = HUGE_VAL;
  double max_excess = -HUGE_VAL;
  int segments = 0;
};
void sliceCheck(const ZoneMesh& zm, const EngagementZone& zone, double psi, int samples, SliceStats& st) {
  const auto& V = zm.mesh.vertices;
  for (const auto& t : zm.mesh.triangles) {
    Eigen::Vector3d pts[3];
    int np = 0;
    for (int k = 0; k < 3 && np < 3; ++k) {
      const Eigen::Vector3d& a = V[static_cast<std::size_t>(t[k])];
      const Eigen::Vector3d& b = V[static_cast<std::size_t>(t[(k + 1) % 3])];
      const double sa = a.z() - psi, sb = b.z() - psi;
      if (sa == 0.0) pts[np++] = a;
      if ((sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0)) pts[np++] = a + (b - a) * (sa / (sa - sb));
    }
    if (np != 2 || (pts[0] - pts[1]).norm() == 0.0) continue;
    ++st.segments;
    for (int s = 0; s <= samples; ++s) {
      const Eigen::Vector3d x = pts[0] + (pts[1] - pts[0]) * (static_cast<double>(s) / samples);
      const double c = clearance(zone, x.x(), x.y(), psi);
      st.min_margin = std::min(st.min_margin, c);
      st.max_excess = std::max(st.max_excess, c);
    }
  }
}

// The sampled margins over planes covering one band densely (every band is the same in body
// coordinates) and random planes over the whole heading range.
SliceStats sliceSweep(const ZoneMesh& zm, const EngagementZone& zone, int planes_per_band, int random_planes,
                      int samples) {
  SliceStats st;
  const double d = zm.step_rad;
  for (int k = 0; k <= planes_per_band; ++k) sliceCheck(zm, zone, 3.0 * d + d * k / planes_per_band, samples, st);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, kTwoPi);
  for (int k = 0; k < random_planes; ++k) sliceCheck(zm, zone, u(rng), samples, st);
  sliceCheck(zm, zone, 0.0, samples, st);
  sliceCheck(zm, zone, kTwoPi, samples, st);
  return st;
}

// Random states around the zone: uniform in the conservative box, near the boundary, near the
// cusp direction (body angle ≈ 0), near the seam ψ ≈ 0 and ψ ≈ 2π, and exactly on the analytic
// boundary (d = ρ), half of those on ring planes or half-way between.
struct OracleStats {
  long states = 0;
  long missed = 0;      // analytic inside, mesh outside: must be 0
  long extra = 0;       // mesh inside, analytic outside (allowed within error_bound)
  double worst_extra = 0.0;
};
OracleStats oracle(const ZoneMesh& zm, const EngagementZone& zone, long n, std::uint64_t seed) {
  PointInMesh pim(zm.mesh, "zone");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double rmax = zone.maxRange();
  const double eb = zm.error_bound;
  const Eigen::Vector2d c = zone.center();
  OracleStats st;
  for (long i = 0; i < n; ++i) {
    double x, y, psi;
    const int kind = static_cast<int>(i % 6);
    psi = kTwoPi * u01(rng);
    if (kind == 5 && (i / 6) % 2 == 0) {  // on a ring plane (ring i at (i − 1)Δ) or half-way
      const int ring = static_cast<int>(u01(rng) * zm.angular_steps);
      psi = (ring + ((i / 12) % 2 == 0 ? 0.0 : 0.5)) * zm.step_rad;
    }
    if (kind == 3) {  // seam
      const double w = 1e-3 * u01(rng);
      const int side = static_cast<int>(i / 6) % 4;
      psi = side == 0 ? w : side == 1 ? kTwoPi - w : side == 2 ? 0.0 : kTwoPi;
    }
    if (kind == 0) {
      const double h = rmax + 3.0 * eb;
      x = c.x() + h * (2.0 * u01(rng) - 1.0);
      y = c.y() + h * (2.0 * u01(rng) - 1.0);
    } else {
      double body;  // u = λ − ψ
      if (kind == 2) {
        body = 0.3 * (2.0 * u01(rng) - 1.0);  // around the cusp line
      } else {
        body = kTwoPi * u01(rng);
      }
      const double rho = zone.range().range(-body);
      double d;
      if (kind == 2 && (i / 6) % 2 == 0) {
        d = (rho + 3.0 * eb) * u01(rng);
      } else if (kind == 5) {
        d = rho;  // exactly on the analytic boundary: inside (closed solid)
      } else {
        d = std::max(0.0, rho + 3.0 * eb * (2.0 * u01(rng) - 1.0));
      }
      const double lambda = body + psi;
      x = c.x() + d * std::cos(lambda);
      y = c.y() + d * std::sin(lambda);
    }
    const bool analytic = zone.contains(LiftedState{x, y, psi});
    const bool mesh = pim.contains({x, y, psi});
    ++st.states;
    if (analytic && !mesh) ++st.missed;
    if (mesh && !analytic) {
      ++st.extra;
      st.worst_extra = std::max(st.worst_extra, clearance(zone, x, y, psi));
    }
  }
  return st;
}

void checkStructure(const ZoneMesh& zm, double max_error) {
  ASSERT_NO_THROW(meshes::validateClosedMesh(zm.mesh, "zone"));
  const int n = zm.angular_steps;
  EXPECT_GE(n, 8);
  EXPECT_DOUBLE_EQ(zm.step_rad, kTwoPi / n);
  EXPECT_LT(zm.psi_min, 0.0);
  EXPECT_GT(zm.psi_max, kTwoPi);
  EXPECT_GT(zm.radial_offset, 0.0);
  EXPECT_LT(zm.radial_offset, zm.error_bound);
  EXPECT_LE(zm.error_bound, max_error);
  EXPECT_EQ(zm.mesh.triangles.size(), static_cast<std::size_t>(2 * n * (n + 3)));
  EXPECT_EQ(zm.mesh.vertices.size(), static_cast<std::size_t>(n * (n + 3) + 2));
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& v : zm.mesh.vertices) {
    lo = std::min(lo, v.z());
    hi = std::max(hi, v.z());
  }
  EXPECT_DOUBLE_EQ(lo, zm.psi_min);
  EXPECT_DOUBLE_EQ(hi, zm.psi_max);
}

// Runs every check on one zone and tolerance.
void checkZone(const EngagementZone& zone, double max_error, long oracle_states, const char* label) {
  SCOPED_TRACE(label);
  const ZoneMesh zm = meshZone(zone, ZoneMeshOptions{max_error});
  checkStructure(zm, max_error);

  // Resolution: the smallest N meeting the tolerance.
  const double cm = std::max(std::abs(zone.center().x()), std::abs(zone.center().y()));
  if (zm.angular_steps > 8) {
    EXPECT_GT(meshes::zoneMeshBound(zone.range(), zm.angular_steps - 1, cm).error_bound, max_error);
  }

  // Exact slices: the self-check of the proof.
  const int planes = zm.angular_steps > 150 ? 16 : 48;
  const SliceStats sl = sliceSweep(zm, zone, planes, 8, 24);
  EXPECT_GE(sl.min_margin, 0.0) << "a slice boundary point lies inside the analytic solid";
  EXPECT_LE(sl.max_excess, zm.error_bound);
  EXPECT_GT(sl.segments, 0);

  // Volume: every slice lies between the solid's section and its radial dilation by the bound.
  const Moments mo = moments(zone.range());
  const double h = zm.psi_max - zm.psi_min;
  const double eb = zm.error_bound;
  const double vol = meshes::signedVolume(zm.mesh);
  EXPECT_GE(vol, h * mo.area * (1.0 - 1e-12));
  EXPECT_LE(vol, h * (mo.area + eb * mo.integral + kPi * eb * eb) * (1.0 + 1e-12));

  // Point-in-solid oracle.
  const OracleStats os = oracle(zm, zone, oracle_states, 12345);
  EXPECT_EQ(os.missed, 0) << "states inside the analytic solid reported outside the mesh";
  EXPECT_LE(os.worst_extra, eb + 1e-12);
  EXPECT_GT(os.extra, 0);  // the mesh is not the solid: near-boundary samples must show it

  std::printf(
      "[%s] max_error %.0e: N = %d, triangles %zu, e = %.4g, error_bound = %.4g | slices: min margin %.3g, "
      "max excess %.4g (%.0f%% of bound) | oracle: %ld states, %ld extra (worst %.3g), volume excess %.3g%%\n",
      label, max_error, zm.angular_steps, zm.mesh.triangles.size(), zm.radial_offset, zm.error_bound, sl.min_margin,
      sl.max_excess, 100.0 * sl.max_excess / zm.error_bound, os.states, os.extra, os.worst_extra,
      100.0 * (vol / (h * mo.area) - 1.0));
}

}  // namespace

TEST(CardioidMesher, PaperZoneAtDefaultTolerance) {
  const auto zone = EngagementZone::cardioid({0.5, 0.4}, 0.15);
  checkZone(zone, 1e-3, 1000000, "cardioid r_max 0.15");
  const ZoneMesh zm = meshZone(zone);
  // About 60 vertices per ring and well under 10k triangles; a first-order construction would
  // need ~100× more.
  EXPECT_GE(zm.angular_steps, 40);
  EXPECT_LE(zm.angular_steps, 80);
  EXPECT_LT(zm.mesh.triangles.size(), 13000u);
}

TEST(CardioidMesher, PaperZoneAtSeveralTolerances) {
  const auto zone = EngagementZone::cardioid({-0.2, 0.7}, 0.15);
  checkZone(zone, 1e-2, 100000, "cardioid r_max 0.15");
  checkZone(zone, 1e-4, 100000, "cardioid r_max 0.15");
  // The resolution grows like 1/√max_error.
  const int n3 = meshZone(zone, {1e-3}).angular_steps;
  const int n4 = meshZone(zone, {1e-4}).angular_steps;
  EXPECT_NEAR(static_cast<double>(n4) / n3, std::sqrt(10.0), 0.3);
}

TEST(CardioidMesher, CardioidWithPositiveMinimumRange) {
  checkZone(EngagementZone::cardioid({0.62, 0.45}, 0.15, 0.03), 1e-3, 100000, "cardioid 0.15/0.03");
  checkZone(EngagementZone::cardioid({3.0, -2.0}, 0.2, 0.2), 1e-3, 100000, "disc r 0.2");
}

TEST(CardioidMesher, FarCentreAndLargeZone) {
  checkZone(EngagementZone::cardioid({250.0, -120.0}, 0.15), 1e-3, 100000, "cardioid far centre");
  checkZone(EngagementZone::cardioid({0.0, 0.0}, 2.0, 0.5), 1e-2, 100000, "cardioid r_max 2");
}

TEST(CardioidMesher, OtherRangeModels) {
  checkZone(EngagementZone({0.3, 0.3}, std::make_shared<Sin4Range>(0.15)), 1e-3, 100000, "sin^4");
  checkZone(EngagementZone({0.3, 0.3}, std::make_shared<TrigRange>()), 1e-3, 100000, "trig");
  checkZone(EngagementZone({0.3, 0.3}, std::make_shared<TrigRange>()), 1e-4, 100000, "trig");
  checkZone(EngagementZone({-1.0, 2.0}, std::make_shared<LobedRange>()), 1e-3, 100000, "lobed");
}

TEST(CardioidMesher, BezZones) {
  using geometry::BezRange;
  checkZone(EngagementZone({0.4, 0.6}, std::make_shared<BezRange>(0.1, 0.5, 0.02)), 1e-3, 100000, "bez 0.1/0.5/0.02");
  checkZone(EngagementZone({0.4, 0.6}, std::make_shared<BezRange>(0.1, 0.9, 0.0)), 1e-3, 100000, "bez 0.1/0.9/0");
  checkZone(EngagementZone({-3.0, 2.0}, std::make_shared<BezRange>(0.3, 0.2, 0.05)), 1e-3, 50000, "bez 0.3/0.2/0.05");
}

TEST(CardioidMesher, TableZonesWithKinks) {
  using geometry::TableRange;
  // The table has no curvature bound: the mesher charges its kinks' slope jumps instead.
  std::vector<double> card;
  for (int i = 0; i < 19; ++i) card.push_back(geometry::CardioidRange(0.15).range(kPi * i / 18));
  checkZone(EngagementZone({0.5, 0.4}, std::make_shared<TableRange>(card)), 1e-3, 100000, "table cardioid K=19");
  checkZone(EngagementZone({0.5, 0.4}, std::make_shared<TableRange>(std::vector<double>{0.0, 0.15})), 1e-3, 100000,
            "table K=2");
  checkZone(EngagementZone({0.5, 0.4}, std::make_shared<TableRange>(std::vector<double>{0.1, 0.03, 0.15, 0.02, 0.12})),
            1e-3, 100000, "table zigzag, no zero");
  checkZone(EngagementZone({0.5, 0.4}, std::make_shared<TableRange>(std::vector<double>{0.1, 0.02, 0.15, 0.0, 0.12})),
            1e-2, 50000, "table zigzag");
}

TEST(CardioidMesher, TriangleEstimateCountsEveryModelsOwnRingSize) {
  // A narrow, fast-closing BEZ needs more vertices per ring than the wider cardioid: the estimate
  // must count each shape's own N, not the widest zone's.
  using geometry::BezRange;
  using geometry::TableRange;
  std::vector<EngagementZone> zones = {
      EngagementZone::cardioid({0.2, 0.2}, 0.15), EngagementZone::cardioid({0.7, 0.2}, 0.15),
      EngagementZone({0.4, 0.6}, std::make_shared<BezRange>(0.06, 0.95, 0.0)),
      EngagementZone({0.8, 0.8}, std::make_shared<TableRange>(std::vector<double>{0.1, 0.03, 0.15, 0.02, 0.12})),
      EngagementZone({0.1, 0.9}, std::make_shared<BezRange>(0.06, 0.95, 0.0))};
  std::size_t actual = 0;
  for (const auto& z : zones) {
    const ZoneMesh zm = meshZone(z);
    EXPECT_EQ(meshes::zoneMeshRingSize(z), zm.angular_steps);
    actual += zm.mesh.triangles.size();
  }
  EXPECT_GT(meshes::zoneMeshRingSize(zones[2]), meshes::zoneMeshRingSize(zones[0]));
  EXPECT_EQ(meshes::estimateZoneMeshTriangles(zones), actual);
}

TEST(CardioidMesher, TheBoundFollowsTheProof) {
  // e and the bound shrink like Δ²; e is at least the linear-interpolation error κΔ²/8.
  const geometry::CardioidRange card(0.15);
  const auto b64 = meshes::zoneMeshBound(card, 64);
  const auto b128 = meshes::zoneMeshBound(card, 128);
  EXPECT_NEAR(b64.error_bound / b128.error_bound, 4.0, 0.2);
  EXPECT_NEAR(b64.radial_offset / b128.radial_offset, 4.0, 0.2);
  const double d = kTwoPi / 64;
  EXPECT_GT(b64.radial_offset, 0.075 * d * d / 8.0);
  EXPECT_LT(b64.radial_offset, b64.error_bound);
  EXPECT_THROW(meshes::zoneMeshBound(card, 7), std::invalid_argument);
}

TEST(CardioidMesher, RejectsBadTolerances) {
  const auto zone = EngagementZone::cardioid({0.5, 0.5}, 0.15);
  for (double bad : {0.0, -1e-3, std::nan(""), HUGE_VAL, -HUGE_VAL, 1e-6, 1e-7}) {
    try {
      (void)meshZone(zone, ZoneMeshOptions{bad});
      ADD_FAILURE() << "accepted max_error " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("max_error"), std::string::npos) << e.what();
    }
  }
}

TEST(CardioidMesher, RejectsModelsWithBadBounds) {
  const auto make = [](double slope) { return EngagementZone({0.0, 0.0}, std::make_shared<BrokenRange>(slope)); };
  EXPECT_THROW((void)meshZone(make(std::nan(""))), std::invalid_argument);
  EXPECT_THROW((void)meshZone(make(-1.0)), std::invalid_argument);
  EXPECT_NO_THROW((void)meshZone(make(0.0)));  // a disc of radius 0.1 is fine
}

TEST(CardioidMesher, ZeroRangeZoneGivesAThinTube) {
  const auto zone = EngagementZone::cardioid({0.5, 0.5}, 0.0);
  const ZoneMesh zm = meshZone(zone, {1e-3});
  checkStructure(zm, 1e-3);
  PointInMesh pim(zm.mesh);
  EXPECT_TRUE(pim.contains({0.5, 0.5, 1.0}));
  EXPECT_FALSE(pim.contains({0.5 + 1e-3, 0.5, 1.0}));
}
