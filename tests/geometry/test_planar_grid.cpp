// The shared planar grid (geometry/include/ezlift/geometry/planar_grid.h) against brute-force
// oracles: a point's cell against the exact (long double) floor((v − origin)/cell), clamped, on
// random points, points on and next to cell edges, outside the box, ±∞ and NaN; monotonicity;
// every point of a box (and of a disc, up to its exact rim) in the cells of the box (disc);
// PlanarCellLists queries equal to a brute-force overlap scan; huge, tiny, zero-width and
// non-finite extents. Part of test_zone_state_index (no test program of its own).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/geometry/planar_grid.h"

using namespace ezlift::geometry;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The exact cell of v on an axis of n cells of width w/n from lo, clamped; `near_edge` when v is
// within a relative 1e-12 of a cell edge (the computed cell may then be either neighbour).
int exactCell(double v, double lo, double w, int n, bool& near_edge) {
  near_edge = false;
  if (std::isnan(v)) return 0;
  const long double t = (static_cast<long double>(v) - lo) * n / w;
  const long double f = std::floor(t);
  near_edge = std::abs(t - std::round(t)) <= 1e-12L * std::max<long double>(1.0L, std::abs(t));
  if (t < 0) return 0;
  if (t >= n) return n - 1;
  return static_cast<int>(f);
}

void expectCell(int got, double v, double lo, double w, int n) {
  bool near_edge = false;
  const int want = exactCell(v, lo, w, n, near_edge);
  ASSERT_GE(got, 0);
  ASSERT_LT(got, n);
  if (near_edge) {
    EXPECT_LE(std::abs(got - want), 1) << "v=" << v;
  } else {
    EXPECT_EQ(got, want) << "v=" << v << " lo=" << lo << " w=" << w << " n=" << n;
  }
}

// Sample coordinates on one axis of [lo, lo + w] cut into n cells: uniform, on the edges and one
// ulp either side, outside, far outside, ±∞ and NaN.
std::vector<double> samples(double lo, double w, int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  std::vector<double> v;
  for (int k = 0; k < 200; ++k) v.push_back(lo + u(rng) * w);
  for (int k = 0; k <= n; k += std::max(1, n / 40)) {
    const double e = lo + w * k / n;
    v.push_back(e);
    v.push_back(std::nextafter(e, -kInf));
    v.push_back(std::nextafter(e, kInf));
  }
  for (double x : {lo, lo + w, lo - w, lo + 2 * w, -1e308, 1e308, -kInf, kInf,
                   std::numeric_limits<double>::quiet_NaN()}) {
    v.push_back(x);
  }
  return v;
}

struct Case {
  PlanarBox box;
  double cell;
};

std::vector<Case> cases() {
  return {{{0, 0, 10, 10}, 1},           {{-3, 2, 7.5, 2.25}, 0.37},   {{-1e300, -1e300, 1e300, 1e300}, 1e298},
          {{1e-300, 0, 3e-300, 1e-300}, 1e-302}, {{5, 5, 5, 9}, 0.5}, {{-2, -2, 2, 2}, 1e-9},
          {{1e15, -1e15, 1e15 + 3, -1e15 + 7}, 0.1}, {{0, 0, 1, 1}, 3.0}};
}

}  // namespace

TEST(PlanarGrid, PointCellsEqualTheExactFloorFittedAndWithCounts) {
  std::mt19937_64 rng(11);
  for (const Case& c : cases()) {
    for (const int max_cells : {1, 7, 512}) {
      const PlanarGridLayout g = PlanarGridLayout::fitted(c.box, c.cell, max_cells);
      const double wx = c.box.x1 - c.box.x0, wy = c.box.y1 - c.box.y0;
      ASSERT_GE(g.nx(), 1);
      ASSERT_LE(g.nx(), max_cells);
      ASSERT_LE(g.ny(), max_cells);
      EXPECT_EQ(g.cellCount(), static_cast<std::size_t>(g.nx()) * g.ny());
      // The count is ⌈w / cell⌉ clamped (1 for a zero width).
      const double want_nx = wx > 0 ? std::clamp(std::ceil(wx / c.cell), 1.0, double(max_cells)) : 1.0;
      EXPECT_EQ(g.nx(), static_cast<int>(want_nx));
      for (const double x : samples(c.box.x0, wx, g.nx(), rng)) {
        if (g.nx() == 1) {
          EXPECT_EQ(g.cellX(x), 0);
        } else {
          expectCell(g.cellX(x), x, c.box.x0, wx, g.nx());
        }
        if (x >= c.box.x0) {
          EXPECT_EQ(g.cellOfInBounds(x, c.box.y1), g.cellOf(x, c.box.y1)) << x;
        }
      }
      for (const double y : samples(c.box.y0, wy, g.ny(), rng)) {
        if (g.ny() == 1) {
          EXPECT_EQ(g.cellY(y), 0);
        } else {
          expectCell(g.cellY(y), y, c.box.y0, wy, g.ny());
        }
        EXPECT_EQ(g.cellOf(c.box.x0, y), g.cellIndex(0, g.cellY(y)));
        if (y >= c.box.y0) {
          EXPECT_EQ(g.cellOfInBounds(c.box.x0, y), g.cellOf(c.box.x0, y));
          EXPECT_EQ(g.cellOfInBounds(c.box.x1, y), g.cellOf(c.box.x1, y));
        }
      }
    }
  }
  const PlanarGridLayout g = PlanarGridLayout::withCounts({-1, 0, 1, 4}, 4, 3);
  EXPECT_EQ(g.cellX(-0.5), 1);
  EXPECT_EQ(g.cellX(0.0), 2);
  EXPECT_EQ(g.cellY(4.0), 2);
  EXPECT_EQ(g.cellY(-100.0), 0);
  EXPECT_EQ(g.cellIndex(3, 2), 11u);
  EXPECT_THROW(PlanarGridLayout::withCounts({0, 0, 1, 1}, 0, 1), std::invalid_argument);
}

TEST(PlanarGrid, SquareCellsHaveTheGivenSide) {
  std::mt19937_64 rng(12);
  for (const Case& c : cases()) {
    const PlanarGridLayout g = PlanarGridLayout::square(c.box, c.cell, 512);
    const double wx = c.box.x1 - c.box.x0;
    if (g.nx() > 1) {
      EXPECT_EQ(g.cellWidth(), 1.0 / (1.0 / c.cell));
      // The square layout's exact cell is floor((x − x0)/cell), clamped to nx − 1.
      for (const double x : samples(c.box.x0, wx, g.nx(), rng)) {
        expectCell(g.cellX(x), x, c.box.x0, c.cell * g.nx(), g.nx());
      }
    }
  }
  // Non-finite bounds or cell: one cell.
  for (const PlanarBox b : {PlanarBox{-kInf, 0, 1, 1}, PlanarBox{0, 0, 1, kInf}}) {
    const PlanarGridLayout g = PlanarGridLayout::square(b, 0.1, 512);
    EXPECT_EQ(g.cellCount(), 1u);
    EXPECT_EQ(g.cellOf(0.5, 0.5), 0u);
  }
  EXPECT_EQ(PlanarGridLayout::square({0, 0, 1, 1}, 0.0, 512).cellCount(), 1u);
  EXPECT_EQ(PlanarGridLayout::square({0, 0, 1, 1}, std::nan(""), 512).cellCount(), 1u);
  EXPECT_EQ(PlanarGridLayout::fitted({0, 0, 1, 1}, kInf, 512).cellCount(), 1u);
  EXPECT_EQ(PlanarGridLayout::fitted({0, 0, kInf, 1}, 1.0, 512).cellCount(), 1u);
  EXPECT_EQ(PlanarGridLayout().cellOf(1e300, -kInf), 0u);
}

TEST(PlanarGrid, CellsAreMonotoneAndBoxesHoldTheirPoints) {
  std::mt19937_64 rng(13);
  for (const Case& c : cases()) {
    const PlanarGridLayout g = PlanarGridLayout::fitted(c.box, c.cell, 64);
    const double wx = c.box.x1 - c.box.x0, wy = c.box.y1 - c.box.y0;
    std::vector<double> xs = samples(c.box.x0, wx, g.nx(), rng);
    xs.erase(std::remove_if(xs.begin(), xs.end(), [](double v) { return std::isnan(v); }), xs.end());
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 1; k < xs.size(); ++k) ASSERT_LE(g.cellX(xs[k - 1]), g.cellX(xs[k])) << xs[k];
    std::uniform_real_distribution<double> u(-0.3, 1.3), f(0.0, 1.0);
    for (int k = 0; k < 300; ++k) {
      double ax = c.box.x0 + u(rng) * wx, bx = c.box.x0 + u(rng) * wx;
      double ay = c.box.y0 + u(rng) * wy, by = c.box.y0 + u(rng) * wy;
      if (ax > bx) std::swap(ax, bx);
      if (ay > by) std::swap(ay, by);
      const PlanarCellRange r = g.cellsOf({ax, ay, bx, by});
      ASSERT_LE(r.ix0, r.ix1);
      ASSERT_LE(r.iy0, r.iy1);
      for (int s = 0; s < 10; ++s) {
        const double px = s == 0 ? ax : s == 1 ? bx : std::clamp(ax + f(rng) * (bx - ax), ax, bx);
        const double py = s == 0 ? ay : s == 1 ? by : std::clamp(ay + f(rng) * (by - ay), ay, by);
        const int ix = g.cellX(px), iy = g.cellY(py);
        EXPECT_TRUE(ix >= r.ix0 && ix <= r.ix1 && iy >= r.iy0 && iy <= r.iy1);
      }
    }
  }
}

TEST(PlanarGrid, DiscCellsHoldTheExactDisc) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const double scale : {1e-200, 1e-3, 1.0, 1e6, 1e200}) {
    const PlanarGridLayout g = PlanarGridLayout::fitted({-scale, -scale, scale, scale}, scale / 37, 512);
    for (int k = 0; k < 300; ++k) {
      const double cx = u(rng) * scale, cy = u(rng) * scale, r = std::abs(u(rng)) * scale / 3;
      const PlanarCellRange range = g.cellsOfDisc(cx, cy, r);
      // Extreme points of the exact disc (long double c ± r, rounded outwards to doubles as the
      // farthest double not beyond the rim) and random points of the disc.
      const auto rim = [](double c, double rad, double dir) {
        const long double e = static_cast<long double>(c) + dir * static_cast<long double>(rad);
        double d = static_cast<double>(e);
        if (dir > 0 && d > e) d = std::nextafter(d, -kInf);
        if (dir < 0 && d < e) d = std::nextafter(d, kInf);
        return d;
      };
      const double xs[] = {rim(cx, r, -1), rim(cx, r, 1), cx};
      const double ys[] = {rim(cy, r, -1), rim(cy, r, 1), cy};
      for (const double x : xs) {
        const int ix = g.cellX(x);
        EXPECT_TRUE(ix >= range.ix0 && ix <= range.ix1) << x;
      }
      for (const double y : ys) {
        const int iy = g.cellY(y);
        EXPECT_TRUE(iy >= range.iy0 && iy <= range.iy1) << y;
      }
      for (int s = 0; s < 8; ++s) {
        const double a = u(rng) * 3.2, t = std::abs(u(rng));
        const int ix = g.cellX(cx + t * r * std::cos(a)), iy = g.cellY(cy + t * r * std::sin(a));
        EXPECT_TRUE(ix >= range.ix0 && ix <= range.ix1 && iy >= range.iy0 && iy <= range.iy1);
      }
    }
  }
}

TEST(PlanarGrid, CellListsFindExactlyTheOverlappingBoxes) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(0.0, 100.0), w(0.0, 12.0);
  for (int round = 0; round < 4; ++round) {
    std::vector<PlanarBox> boxes;
    for (int i = 0; i < 150; ++i) {
      const double x = u(rng), y = u(rng);
      // Some points, some huge boxes, mostly ordinary ones.
      const double bw = i % 17 == 0 ? 0.0 : i % 23 == 0 ? 150.0 : w(rng), bh = i % 17 == 0 ? 0.0 : w(rng);
      boxes.push_back({x, y, x + bw, y + bh});
    }
    PlanarBox all = boxes[0];
    for (const PlanarBox& b : boxes) all = {std::min(all.x0, b.x0), std::min(all.y0, b.y0), std::max(all.x1, b.x1), std::max(all.y1, b.y1)};
    const PlanarGridLayout g = round % 2 ? PlanarGridLayout::fitted(all, 4.0 + round, 1024)
                                         : PlanarGridLayout::square(all, 3.0 + round, 16);
    PlanarCellLists<int>::Builder builder(g);
    for (int i = 0; i < static_cast<int>(boxes.size()); ++i) builder.add(g, g.cellsOf(boxes[i]), i);
    const PlanarCellLists<int> lists = std::move(builder).finish();
    ASSERT_EQ(lists.cellCount(), g.cellCount());
    for (std::size_t c = 0; c < lists.cellCount(); ++c) {
      ASSERT_TRUE(std::is_sorted(lists.begin(c), lists.end(c)));  // in the order added
      ASSERT_LE(lists.offset(c), lists.offset(c) + (lists.end(c) - lists.begin(c)));
    }
    for (int k = 0; k < 400; ++k) {
      double ax = u(rng) * 1.4 - 20, bx = ax + (k % 5 == 0 ? 0.0 : w(rng) * (k % 7 == 0 ? 20 : 1));
      double ay = u(rng) * 1.4 - 20, by = ay + (k % 3 == 0 ? 0.0 : w(rng));
      if (k % 11 == 0) {  // on a cell edge
        ax = bx = g.bounds().x0 + g.cellWidth() * (k % 9);
      }
      const PlanarBox q{ax, ay, bx, by};
      std::set<int> found, want;
      g.forEachCell(g.cellsOf(q), [&](std::size_t c) {
        for (const int* it = lists.begin(c); it != lists.end(c); ++it) {
          if (boxes[static_cast<std::size_t>(*it)].overlaps(q)) found.insert(*it);
        }
      });
      for (int i = 0; i < static_cast<int>(boxes.size()); ++i) {
        if (boxes[static_cast<std::size_t>(i)].overlaps(q)) want.insert(i);
      }
      EXPECT_EQ(found, want) << "query " << ax << " " << ay << " " << bx << " " << by;
    }
  }
  const PlanarCellLists<int> empty;
  EXPECT_EQ(empty.cellCount(), 1u);
  EXPECT_EQ(empty.begin(0), empty.end(0));
}
