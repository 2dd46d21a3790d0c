// The analytic state check's fast per-model tests (geometry/src/zone_state_index.h, white-box):
// For every model (cardioid, BEZ, tables, scaled), the fast test and
// AnalyticChecker::zoneContaining against a brute-force long-double evaluation of the model's
// formula (issue 16's text) on random states, states within 10⁻¹⁵ … 10⁻³ of the zone boundary,
// on the table's sample angles and the angle buckets' edges, near the centre and at the cusp;
// zoneContaining equal to EngagementZone::contains on every state; a grid of mixed zones; a cell
// of 150 zones.
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/bez_range.h"
#include "ezlift/geometry/cardioid_range.h"
#include "ezlift/geometry/scaled_range.h"
#include "ezlift/geometry/table_range.h"
#include "fast_trig.h"
#include "test_case_count.h"
#include "zone_state_index.h"

using namespace ezlift::geometry;
using ezlift::test::caseCount;

namespace {

using Real = long double;
const Real kPiL = 3.141592653589793238462643383279502884L;

// ρ(α) from the formulas, in long double.
struct Formula {
  enum { kCardioid, kBez, kTable } kind = kCardioid;
  double p0 = 0, p1 = 0, p2 = 0;  // cardioid (r_max, r_min); BEZ (R, μ, r)
  std::vector<double> table;
  double scale = 1;

  Real rho(Real alpha) const {
    Real v = 0;
    if (kind == kCardioid) {
      v = p1 + (Real(p0) - p1) * (1 - std::cos(alpha)) / 2;
    } else if (kind == kBez) {
      const Real a = Real(p1) * p0, b = Real(p0) + p2, s = std::sin(alpha);
      v = -a * std::cos(alpha) + std::sqrt(b * b - a * a * s * s);
    } else {
      Real x = std::fmod(std::fabs(alpha), 2 * kPiL);
      if (x > kPiL) x = 2 * kPiL - x;
      const Real u = x * (table.size() - 1) / kPiL;
      const std::size_t i = std::min(static_cast<std::size_t>(u), table.size() - 2);
      v = table[i] + (u - i) * (Real(table[i + 1]) - table[i]);
    }
    return v * scale;
  }
};

Formula cardioidFormula(double r_max, double r_min) {
  Formula f;
  f.kind = Formula::kCardioid;
  f.p0 = r_max;
  f.p1 = r_min;
  return f;
}

Formula bezFormula(double big_r, double mu, double r) {
  Formula f;
  f.kind = Formula::kBez;
  f.p0 = big_r;
  f.p1 = mu;
  f.p2 = r;
  return f;
}

Formula tableFormula(std::vector<double> v) {
  Formula f;
  f.kind = Formula::kTable;
  f.table = std::move(v);
  return f;
}

struct Model {
  std::string name;
  std::shared_ptr<const RangeModel> range;
  Formula formula;
};

std::vector<Model> models() {
  std::vector<Model> out;
  const auto add = [&](std::string name, std::shared_ptr<const RangeModel> m, Formula f) {
    out.push_back({std::move(name), std::move(m), std::move(f)});
  };
  add("cardioid 0.15", std::make_shared<CardioidRange>(0.15), cardioidFormula(0.15, 0.0));
  add("cardioid 0.15/0.04", std::make_shared<CardioidRange>(0.15, 0.04), cardioidFormula(0.15, 0.04));
  add("cardioid 3 (disc)", std::make_shared<CardioidRange>(3.0, 3.0), cardioidFormula(3.0, 3.0));
  for (const auto& p : {std::array<double, 3>{0.1, 0.5, 0.02}, {0.1, 0.95, 0.0}, {1.0, 0.999, 0.0}, {0.2, 0.05, 0.3}}) {
    add("bez " + std::to_string(p[1]), std::make_shared<BezRange>(p[0], p[1], p[2]), bezFormula(p[0], p[1], p[2]));
  }
  const BezRange bez(0.1, 0.5, 0.02);
  std::vector<double> sampled;
  for (int k = 0; k < 37; ++k) sampled.push_back(bez.range(kPi * k / 36));
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 0.2);
  std::vector<double> random9(9), random1001(1001);
  for (auto& x : random9) x = u(rng);
  for (auto& x : random1001) x = u(rng);
  const std::vector<std::vector<double>> tables = {
      sampled, random9, random1001, {0.0, 0.15}, {0.15, 0.0}, {0.2, 0.0, 0.2, 0.0, 0.2}, {0.1, 0.0, 0.0, 0.1}};
  for (const auto& t : tables) {
    add("table K=" + std::to_string(t.size()) + " [" + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", …]",
        std::make_shared<TableRange>(t), tableFormula(t));
  }
  // Scaled models (ScaledRange, as `--range-scale` and the risk levels build them), nested once.
  const std::size_t unscaled = out.size();
  for (std::size_t i = 0; i < unscaled; i += 3) {
    Model m = out[i];
    m.name = "scaled 1.3 × " + m.name;
    m.range = std::make_shared<ScaledRange>(std::make_shared<ScaledRange>(m.range, 2.6), 0.5);
    m.formula.scale = 1.3;
    out.push_back(m);
  }
  return out;
}

// A state at distance d and relative angle α from c, with line of sight λ.
LiftedState stateAt(const Eigen::Vector2d& c, double d, double lambda, double alpha) {
  return {c.x() + d * std::cos(lambda), c.y() + d * std::sin(lambda), lambda + alpha};
}

// g = ρ(α) − d of the state in long double (α from the state as stored).
Real exactMargin(const EngagementZone& z, const Formula& f, const LiftedState& s) {
  const Real dx = Real(s.x) - z.center().x(), dy = Real(s.y) - z.center().y();
  const Real d = std::sqrt(dx * dx + dy * dy);
  if (d == 0) return 1;
  return f.rho(Real(s.psi) - std::atan2(dy, dx)) - d;
}

}  // namespace


// Every model: the fast test decides almost every state, every decision agrees with the exact
// (long-double) d ≤ ρ(α) test, and zoneContaining equals contains on every state.
TEST(ZoneStateIndex, FastTestMatchesTheFormulaOnEveryModel) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0), ang(-kPi, kPi), heading(-20.0, 20.0);
  const Eigen::Vector2d c(0.37, -0.61);
  for (const Model& m : models()) {
    SCOPED_TRACE(m.name);
    const EngagementZone z(c, m.range);
    const ZoneStateIndex index({z});
    const AnalyticChecker checker({z}, Domain{-10, 10, -10, 10});
    EXPECT_NE(index.kind(0), ZoneStateIndex::Kind::kContains);  // the fast test is in use
    const double r_max = m.range->maxRange();
    // Below this |g| the double evaluations may differ from the exact test (rounding).
    const double band = 1e-13 * (r_max + m.range->slopeBound());
    std::vector<double> sample_angles;  // the table's α_k, the buckets' β_j, 0 and π
    if (m.formula.kind == Formula::kTable) {
      const std::size_t k = m.formula.table.size();
      for (std::size_t i = 0; i < k; ++i) sample_angles.push_back(kPi * i / (k - 1));
    }
    for (int j = 0; j <= 128; ++j) {
      const double p = 1.0 - 2.0 * j / 128;
      sample_angles.push_back(std::atan2(1.0 - std::abs(p), p));
    }
    int decided = 0, undecided_far = 0, inside = 0, cases = 0;
    const int n = caseCount(60000);
    for (int i = 0; i < n; ++i) {
      LiftedState s;
      const double lambda = ang(rng);
      switch (i % 6) {
        case 0:  // uniform in the disc's box
          s = {c.x() + r_max * (2 * unit(rng) - 1), c.y() + r_max * (2 * unit(rng) - 1), heading(rng)};
          break;
        case 1:
        case 2: {  // near the boundary: d = ρ(α)(1 + ε), |ε| from 1e-15 to 1e-3
          const double alpha = ang(rng);
          const double eps = std::pow(10.0, -15 + 12 * unit(rng)) * (unit(rng) < 0.5 ? -1 : 1);
          s = stateAt(c, static_cast<double>(m.formula.rho(alpha)) * (1 + eps), lambda, alpha);
          break;
        }
        case 3: {  // on a sample angle (± a few ulp), near the boundary
          double alpha = sample_angles[static_cast<std::size_t>(unit(rng) * sample_angles.size()) % sample_angles.size()];
          alpha = (unit(rng) < 0.5 ? -alpha : alpha) * (1 + (unit(rng) - 0.5) * 1e-15);
          const double eps = (unit(rng) - 0.5) * std::pow(10.0, -14 + 10 * unit(rng));
          s = stateAt(c, static_cast<double>(m.formula.rho(alpha)) * (1 + eps), lambda, alpha);
          break;
        }
        case 4:  // near the centre, and at the cusp side (α ≈ 0)
          s = stateAt(c, r_max * std::pow(10.0, -12 * unit(rng)), lambda, (unit(rng) - 0.5) * 0.2);
          break;
        default:  // just outside and inside the conservative disc
          s = stateAt(c, r_max * (1 + (unit(rng) - 0.5) * 1e-9), lambda, ang(rng));
      }
      const bool reference = z.contains(s);
      ASSERT_EQ(checker.zoneContaining(s) == 0, reference) << s.x << " " << s.y << " " << s.psi;
      const Real g = exactMargin(z, m.formula, s);
      const double dx = s.x - c.x(), dy = s.y - c.y();
      double cs_sin, cs_cos;
      detail::sinCos(s.psi, cs_sin, cs_cos);
      const int fast = dx * dx + dy * dy > r_max * r_max * (1 + 1e-12) ? 0 : index.fastTest(0, dx, dy, cs_cos, cs_sin);
      if (fast >= 0) {
        ++decided;
        // A decision is never wrong, wherever the state is (the margin T ≫ rounding).
        if (std::fabs(g) > 1e-16L * (r_max + m.range->slopeBound())) {
          ASSERT_EQ(fast == 1, g >= 0) << s.x << " " << s.y << " " << s.psi << " g " << static_cast<double>(g);
        }
      } else if (std::fabs(g) > 1e-6L * r_max && dx * dx + dy * dy >= 0x1p-900) {
        // Only states within T ≈ 10⁻⁹(ρ_max + σ) of the boundary and (almost) at the centre
        // (d < 2⁻⁴⁵⁰, where d² loses precision) are left to contains.
        ++undecided_far;
      }
      if (std::fabs(g) > band) {
        ASSERT_EQ(reference, g >= 0) << s.x << " " << s.y << " " << s.psi << " g " << static_cast<double>(g);
      }
      inside += reference;
      ++cases;
    }
    EXPECT_EQ(undecided_far, 0);
    EXPECT_GT(decided, cases / 2);  // the near-boundary cases (|ε| ≲ 10⁻⁹) go to contains
    EXPECT_GT(inside, cases / 5);
    EXPECT_LT(inside, cases * 4 / 5);
  }
}

// Random states in the disc's box: the fast test decides all but a vanishing fraction.
TEST(ZoneStateIndex, FastTestDecidesRandomStates) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), heading(0.0, kTwoPi);
  for (const Model& m : models()) {
    SCOPED_TRACE(m.name);
    const ZoneStateIndex index({EngagementZone({0, 0}, m.range)});
    const double r = m.range->maxRange();
    int undecided = 0;
    const int n = caseCount(100000);
    for (int i = 0; i < n; ++i) {
      const double dx = r * unit(rng), dy = r * unit(rng);
      if (dx * dx + dy * dy > r * r) continue;
      double cs_sin, cs_cos;
      detail::sinCos(heading(rng), cs_sin, cs_cos);
      undecided += index.fastTest(0, dx, dy, cs_cos, cs_sin) < 0;
    }
    EXPECT_LE(undecided, 2);
  }
}

// Mixed models on a grid (with unknown models left to contains, zones far from the origin and
// non-finite input): zoneContaining is the first zone whose contains accepts.
TEST(ZoneStateIndex, GridEqualsFirstContainingZone) {
  struct OtherModel final : RangeModel {  // a model without a fast test
    double range(double a) const override { return 0.1 + 0.02 * std::sin(3 * a) * std::sin(3 * a); }
    double rangeDerivative(double a) const override { return 0.12 * std::sin(3 * a) * std::cos(3 * a); }
    double maxRange() const override { return 0.12; }
    double minRange() const override { return 0.1; }
    double slopeBound() const override { return 0.06; }
    double curvatureBound() const override { return 0.36; }
    std::string name() const override { return "other"; }
  };
  const std::vector<Model> ms = models();
  for (const double offset : {0.0, 1e6}) {
    SCOPED_TRACE(offset);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 3.0), h(-kPi, 3 * kPi), unit(0.0, 1.0);
    std::vector<EngagementZone> zones;
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector2d c(offset + u(rng), u(rng));
      if (i % 10 == 9) {
        zones.emplace_back(c, std::make_shared<OtherModel>());
      } else {
        zones.emplace_back(c, ms[static_cast<std::size_t>(i) % ms.size()].range);
      }
    }
    const AnalyticChecker checker(zones, Domain{offset, offset + 3, 0, 3});
    const ZoneStateIndex index(zones);
    EXPECT_EQ(index.kind(9), ZoneStateIndex::Kind::kContains);
    int hits = 0;
    const int n = caseCount(100000);
    for (int i = 0; i < n; ++i) {
      LiftedState s{offset + u(rng), u(rng), h(rng)};
      if (i % 4 == 0) {  // near some zone's boundary or its disc's edge
        const EngagementZone& z = zones[static_cast<std::size_t>(unit(rng) * zones.size()) % zones.size()];
        const double lambda = h(rng), alpha = h(rng);
        const double d = (i % 8 == 0 ? z.range().range(alpha) : z.maxRange()) * (1 + (unit(rng) - 0.5) * 1e-12);
        s = stateAt(z.center(), d, lambda, alpha);
      }
      int brute = -1;
      for (int k = 0; k < static_cast<int>(zones.size()) && brute < 0; ++k) {
        if (zones[static_cast<std::size_t>(k)].contains(s)) brute = k;
      }
      ASSERT_EQ(checker.zoneContaining(s), brute) << s.x << " " << s.y << " " << s.psi;
      hits += brute >= 0;
    }
    EXPECT_GT(hits, n / 5);
    // Headings beyond the fast sin/cos range, NaN, and centres exactly.
    const EngagementZone& z0 = zones[0];
    for (double psi : {1e7, -1e300, static_cast<double>(NAN)}) {
      const LiftedState s{z0.center().x(), z0.center().y(), psi};
      EXPECT_EQ(checker.zoneContaining(s), 0) << psi;  // the centre belongs to the solid
    }
    EXPECT_EQ(checker.zoneContaining({NAN, 1.0, 0.0}), -1);
    EXPECT_EQ(checker.zoneContaining({offset + 1e3, 1.0, 0.0}), -1);
  }
}

TEST(ZoneStateIndex, EmptyAndDegenerateZones) {
  EXPECT_EQ(AnalyticChecker({}, Domain{}).zoneContaining({0.5, 0.5, 0}), -1);
  // r_max = 0: the zone is its centre only.
  const AnalyticChecker point({EngagementZone::cardioid({0.5, 0.5}, 0.0)}, Domain{});
  EXPECT_EQ(point.zoneContaining({0.5, 0.5, 1.0}), 0);
  EXPECT_EQ(point.zoneContaining({0.5 + 1e-12, 0.5, 1.0}), -1);
  // A table zero at α = 0: flying straight away from the centre is safe at any d > 0.
  const AnalyticChecker v({EngagementZone({0, 0}, std::make_shared<TableRange>(std::vector<double>{0.0, 0.15}))},
                          Domain{-1, 1, -1, 1});
  EXPECT_EQ(v.zoneContaining({1e-9, 0, 0}), -1);
  EXPECT_EQ(v.zoneContaining({1e-9, 0, kPi}), 0);
  EXPECT_EQ(v.zoneContaining({0, 0, 0}), 0);
}

// More than 64 zones in one cell (the disc tests run in chunks of 64): still the first zone
// whose contains accepts.
TEST(ZoneStateIndex, CrowdedCell) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-0.01, 0.01), h(0.0, kTwoPi), r(0.02, 0.2);
  std::vector<EngagementZone> zones;
  for (int i = 0; i < 150; ++i) {
    const Eigen::Vector2d c(0.5 + u(rng), 0.5 + u(rng));
    if (i % 3 == 0) zones.push_back(EngagementZone::cardioid(c, r(rng)));
    if (i % 3 == 1) zones.emplace_back(c, std::make_shared<BezRange>(r(rng), 0.5, 0.0));
    if (i % 3 == 2) zones.emplace_back(c, std::make_shared<TableRange>(std::vector<double>{r(rng), 0.0, r(rng)}));
  }
  const AnalyticChecker checker(zones, Domain{});
  std::uniform_real_distribution<double> p(0.2, 0.8);
  int late = 0;
  for (int i = 0; i < caseCount(20000); ++i) {
    const LiftedState s{p(rng), p(rng), h(rng)};
    int brute = -1;
    for (int k = 0; k < static_cast<int>(zones.size()) && brute < 0; ++k) {
      if (zones[static_cast<std::size_t>(k)].contains(s)) brute = k;
    }
    ASSERT_EQ(checker.zoneContaining(s), brute) << s.x << " " << s.y << " " << s.psi;
    late += brute >= 64;
  }
  EXPECT_GT(late, 0);  // some answers come from the second chunk
}
