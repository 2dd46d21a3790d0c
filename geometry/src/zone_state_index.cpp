#include "zone_state_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/bez_range.h"
#include "ezlift/geometry/cardioid_range.h"
#include "ezlift/geometry/scaled_range.h"
#include "ezlift/geometry/table_range.h"
#include "fast_trig.h"

namespace ezlift::geometry {
namespace {

constexpr int kMaxGridCellsPerAxis = 512;
// Decision margin T = kDecisionMargin·(ρ_max + σ) and the disc/box inflation (see the header and
// docs/zone_models.md for why these dominate every rounding error by a factor of ≥ 2¹⁷).
constexpr double kDecisionMargin = 0x1p-30;
constexpr double kDiscInflation = 0x1p-40;
constexpr double kBoxSlack = 0x1p-50;
// Below this d² (d < 2⁻⁴⁵⁰) contains decides: d² may have lost its relative precision.
constexpr double kTinyD2 = 0x1p-900;
// Beyond this radius r² could overflow: such zones are left to contains.
constexpr double kMaxFastRadius = 0x1p500;

// The table's angle α ∈ [0, π] from (W, Q) = d(cos α, sin α) without atan2: the diamond angle
// P = W/(|W| + Q) decreases from 1 to −1 with |dα/dP| ≤ 2, so the kBuckets buckets of P of width
// 2/kBuckets span at most 4/kBuckets = 1/32 rad of α each. Bucket j starts at the angle β_j with
// P(β_j) = 1 − 2j/kBuckets; rotating (W, Q) by −β_j gives d(cos δ, sin δ), δ = α − β_j ∈
// [−ε, 1/32 + ε] (ε: the rounding of P), and δ = atan t, t = tan δ, |t| < 0.0313, by its
// alternating series to t⁹ (truncation ≤ |t|¹¹/11 < 3·10⁻¹⁸).
constexpr int kBuckets = 128;
// Bucket j's range of ρ is taken over [β_j − ε, β_{j+1} + ε]: the computed bucket of a state holds
// its exact α to within the rounding of (W, Q) and P (a few 2⁻⁵³ rad).
constexpr double kBucketWidening = 0x1p-30;

double bucketStart(int j) {
  const double p = 1.0 - 2.0 * j / kBuckets;
  return j >= kBuckets ? kPi : std::atan2(1.0 - std::abs(p), p);  // the diamond |x| + y = 1 at x = p
}

struct Unwrapped {
  const RangeModel* base;
  double scale;
};

Unwrapped unwrap(const RangeModel& model) {
  Unwrapped u{&model, 1.0};
  while (const auto* s = dynamic_cast<const ScaledRange*>(u.base)) {
    u.scale *= s->scale();
    u.base = &s->base();
  }
  return u;
}

}  // namespace

ZoneStateIndex::ZoneStateIndex(std::vector<EngagementZone> zones) : zones_(std::move(zones)) {
  const int n = static_cast<int>(zones_.size());
  kinds_.resize(zones_.size(), Kind::kContains);
  by_zone_.resize(zones_.size());
  std::vector<double> box_r(zones_.size());
  std::map<const TableRange*, std::int32_t> table_of;  // one Table per distinct TableRange
  for (int i = 0; i < n; ++i) {
    const EngagementZone& z = zones_[static_cast<std::size_t>(i)];
    const RangeModel& m = z.range();
    const double r_max = m.maxRange();
    const double r_disc = r_max * (1.0 + kDiscInflation);
    Entry e{};
    e.cx = z.center().x();
    e.cy = z.center().y();
    e.zone = i;
    e.kind = Kind::kContains;
    e.table = -1;
    const bool fast = r_max > 0.0 && r_disc <= kMaxFastRadius && std::isfinite(m.slopeBound());
    e.r2 = r_disc <= kMaxFastRadius ? r_disc * r_disc : std::numeric_limits<double>::infinity();
    if (fast) {
      const double t = kDecisionMargin * (r_max + m.slopeBound());
      const Unwrapped u = unwrap(m);
      if (const auto* c = dynamic_cast<const CardioidRange*>(u.base)) {
        // ρ = A − k cos α, A = r_min + k, k = (r_max − r_min)/2; f = A·d − k·w − d² = d·(ρ − d).
        const double r_min = u.scale * c->rMin(), k = 0.5 * (u.scale * c->rMax() - r_min);
        e.kind = Kind::kCardioid;
        e.p0 = r_min + k;
        e.p1 = k;
        e.p2 = t;
      } else if (const auto* b = dynamic_cast<const BezRange*>(u.base)) {
        // f = (b² − a²) − d² − 2a·w = b² − ‖p − c + a(cos ψ, sin ψ)‖² = (ρ − d)(d − ρ₋), where
        // ρ₋ = −a cos α − S is the other root: b − a ≤ d − ρ₋ ≤ d + a + b ≤ 2(a + b)(1 + 2⁻⁴⁰).
        const double a = u.scale * (b->speedRatio() * b->pursuerRange());
        const double bb = u.scale * (b->pursuerRange() + b->captureRadius());
        e.kind = Kind::kBez;
        e.p0 = (bb - a) * (bb + a);
        e.p1 = 2.0 * a;
        e.p2 = t * 2.0 * (a + bb) * (1.0 + 0x1p-20);
      } else if (const auto* tab = dynamic_cast<const TableRange*>(u.base)) {
        e.kind = Kind::kTable;
        e.p0 = u.scale;
        e.p1 = t;
        e.table = tableIndex(*tab, table_of);
      }
    }
    kinds_[static_cast<std::size_t>(i)] = e.kind;
    by_zone_[static_cast<std::size_t>(i)] = e;
    // The box covers the inflated disc even after the rounding of c ± r.
    box_r[static_cast<std::size_t>(i)] =
        r_disc * (1.0 + kBoxSlack) + kBoxSlack * (std::abs(e.cx) + std::abs(e.cy));
  }
  if (n == 0) return;
  buckets_.resize(3 * kBuckets);
  for (int j = 0; j < kBuckets; ++j) {
    const double beta = bucketStart(j);
    buckets_[3 * static_cast<std::size_t>(j)] = beta;
    buckets_[3 * static_cast<std::size_t>(j) + 1] = std::cos(beta);
    buckets_[3 * static_cast<std::size_t>(j) + 2] = std::sin(beta);
  }
  PlanarBox all{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  double max_r = 0.0;
  for (int i = 0; i < n; ++i) {
    const Entry& e = by_zone_[static_cast<std::size_t>(i)];
    const double r = box_r[static_cast<std::size_t>(i)];
    max_r = std::max(max_r, r);
    all = {std::min(all.x0, e.cx - r), std::min(all.y0, e.cy - r), std::max(all.x1, e.cx + r), std::max(all.y1, e.cy + r)};
  }
  const double extent = std::max(all.x1 - all.x0, all.y1 - all.y0);
  // (A non-finite extent or cell gives one cell.)
  grid_ = PlanarGridLayout::square(all, std::max({max_r, extent / kMaxGridCellsPerAxis, 1e-12}), kMaxGridCellsPerAxis);
  // The box of every entry (already covering the inflated disc after rounding: box_r) onto its
  // cell range: the layout's cells are monotone, so every query point of the box finds it.
  PlanarCellLists<Entry>::Builder cells(grid_);
  for (int i = 0; i < n; ++i) {
    const Entry& e = by_zone_[static_cast<std::size_t>(i)];
    const double r = box_r[static_cast<std::size_t>(i)];
    cells.add(grid_, grid_.cellsOf({e.cx - r, e.cy - r, e.cx + r, e.cy + r}), e);
  }
  cells_ = std::move(cells).finish();
}

std::int32_t ZoneStateIndex::tableIndex(const TableRange& model, std::map<const TableRange*, std::int32_t>& known) {
  const auto it = known.find(&model);
  if (it != known.end()) return it->second;
  const std::vector<double>& rho = model.ranges();
  const std::size_t last = rho.size() - 1;
  Table t{rho.data(), static_cast<double>(last) / kPi, static_cast<std::int32_t>(last), {}};
  // min and max of the piecewise-linear ρ over each widened bucket: its ends and the nodes inside.
  t.bounds.resize(2 * kBuckets);
  for (int j = 0; j < kBuckets; ++j) {
    const double a0 = std::max(0.0, bucketStart(j) - kBucketWidening);
    const double a1 = std::min(kPi, bucketStart(j + 1) + kBucketWidening);
    double lo = std::min(model.range(a0), model.range(a1)), hi = std::max(model.range(a0), model.range(a1));
    const std::size_t k0 = static_cast<std::size_t>(std::max(0.0, std::floor(a0 * t.inv_step)));
    for (std::size_t k = k0; k <= last && static_cast<double>(k) * kPi / static_cast<double>(last) <= a1 + 1e-12; ++k) {
      if (static_cast<double>(k) * kPi / static_cast<double>(last) < a0 - 1e-12) continue;
      lo = std::min(lo, rho[k]);
      hi = std::max(hi, rho[k]);
    }
    t.bounds[2 * static_cast<std::size_t>(j)] = lo;
    t.bounds[2 * static_cast<std::size_t>(j) + 1] = hi;
  }
  tables_.push_back(std::move(t));
  known.emplace(&model, static_cast<std::int32_t>(tables_.size() - 1));
  return static_cast<std::int32_t>(tables_.size() - 1);
}

__attribute__((always_inline)) inline int ZoneStateIndex::decide(const Entry& e, double dx, double dy, double d2, double c, double s) const {
  if (!(d2 >= kTinyD2)) return -1;
  switch (e.kind) {
    case Kind::kCardioid: {
      const double d = std::sqrt(d2);
      const double f = e.p0 * d - e.p1 * (c * dx + s * dy) - d2;  // d·(ρ − d)
      const double t = e.p2 * d;
      return f > t ? 1 : (f < -t ? 0 : -1);
    }
    case Kind::kBez: {
      const double f = e.p0 - d2 - e.p1 * (c * dx + s * dy);  // (ρ − d)(d − ρ₋)
      return f > e.p2 ? 1 : (f < -e.p2 ? 0 : -1);
    }
    case Kind::kTable: {
      // (W, Q) = d(cos α, |sin α|), α = ψ − λ folded into [0, π] (the table is even).
      const double w = c * dx + s * dy, q = std::abs(s * dx - c * dy);
      const double p = w / (std::abs(w) + q);  // in [−1, 1] (|w| ≤ |w| + q)
      const int j = std::min(static_cast<int>((1.0 - p) * (0.5 * kBuckets)), kBuckets - 1);
      const Table& tab = tables_[static_cast<std::size_t>(e.table)];
      // ρ over the bucket lies in [lo, hi]: most states are decided here.
      const double d = std::sqrt(d2);
      const double* lh = tab.bounds.data() + 2 * j;
      if (d < e.p0 * lh[0] - e.p1) return 1;
      if (d > e.p0 * lh[1] + e.p1) return 0;
      const double* b = buckets_.data() + 3 * j;  // β_j, cos β_j, sin β_j
      const double x = w * b[1] + q * b[2];  // d cos δ > 0
      const double y = q * b[1] - w * b[2];  // d sin δ
      const double t = y / x, t2 = t * t;
      const double delta = t + t * t2 * (-1.0 / 3 + t2 * (1.0 / 5 + t2 * (-1.0 / 7 + t2 * (1.0 / 9))));
      const double u = std::max(0.0, (b[0] + delta) * tab.inv_step);
      const int i = std::min(static_cast<int>(u), tab.last - 1);
      const double rho = e.p0 * (tab.rho[i] + (std::min(u, static_cast<double>(tab.last)) - i) * (tab.rho[i + 1] - tab.rho[i]));
      const double g = rho - d;
      return g > e.p1 ? 1 : (g < -e.p1 ? 0 : -1);
    }
    case Kind::kContains:
      break;
  }
  return -1;
}

int ZoneStateIndex::fastTest(int zone, double dx, double dy, double c, double s) const {
  return decide(by_zone_[static_cast<std::size_t>(zone)], dx, dy, dx * dx + dy * dy, c, s);
}

int ZoneStateIndex::firstContainingSlow(const LiftedState& state, std::size_t cell) const {
  for (const Entry* it = cells_.begin(cell); it != cells_.end(cell); ++it) {
    const Entry& e = *it;
    const double dx = state.x - e.cx, dy = state.y - e.cy;
    if (dx * dx + dy * dy > e.r2) continue;
    if (zones_[static_cast<std::size_t>(e.zone)].contains(state)) return e.zone;
  }
  return -1;
}

int ZoneStateIndex::firstContaining(const LiftedState& state) const {
  const double x = state.x, y = state.y;
  const PlanarBox& all = grid_.bounds();
  if (!(x >= all.x0 && x <= all.x1 && y >= all.y0 && y <= all.y1)) return -1;  // in no box (or NaN)
  const std::size_t cell = grid_.cellOfInBounds(x, y);
  if (!(std::abs(state.psi) < detail::kFastTrigMaxArg)) return firstContainingSlow(state, cell);
  // The disc test of every entry first, as a bit mask (no branch per entry: which entries pass
  // is unpredictable), then the fast tests of the passing ones in zone order.
  const Entry* chunk = cells_.begin(cell);
  const Entry* const end = cells_.end(cell);
  // cos ψ and sin ψ before the grid's loads: their latency overlaps the disc tests.
  double sin_psi, cos_psi;
  detail::sinCos(state.psi, sin_psi, cos_psi);
  for (; chunk < end; chunk += 64) {
    const int n = static_cast<int>(std::min<std::ptrdiff_t>(end - chunk, 64));
    std::uint64_t mask = 0;
    for (int k = 0; k < n; ++k) {
      const double dx = x - chunk[k].cx, dy = y - chunk[k].cy;
      mask |= static_cast<std::uint64_t>(dx * dx + dy * dy <= chunk[k].r2) << k;
    }
    while (mask != 0) {
      const Entry& e = chunk[__builtin_ctzll(mask)];
      mask &= mask - 1;
      const double dx = x - e.cx, dy = y - e.cy;
      const int r = decide(e, dx, dy, dx * dx + dy * dy, cos_psi, sin_psi);
      if (r > 0) return e.zone;
      if (r < 0 && zones_[static_cast<std::size_t>(e.zone)].contains(state)) return e.zone;
    }
  }
  return -1;
}

}  // namespace ezlift::geometry
