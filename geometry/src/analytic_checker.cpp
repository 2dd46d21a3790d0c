#include "ezlift/geometry/analytic_checker.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "ezlift/geometry/angle.h"
#include "zone_state_index.h"

namespace ezlift::geometry {
namespace {

constexpr int kMaxGridCellsPerAxis = 512;

/// The planar bounding box of a piece: of a segment's ends, or of an arc's ends and the extreme
/// points of its circle that it sweeps (the whole circle for a sweep of 2π or more).
PlanarBox pieceBox(const MotionPiece& piece) {
  const LiftedState e = piece.end();
  PlanarBox box{std::min(piece.start.x, e.x), std::min(piece.start.y, e.y), std::max(piece.start.x, e.x),
                std::max(piece.start.y, e.y)};
  if (piece.turn == Turn::Straight) return box;
  const Eigen::Vector2d c = piece.turnCenter();
  const double r = piece.turn_radius;
  const double sweep = piece.length / r;
  if (!(sweep < 2.0 * kPi - 1e-9)) return {c.x() - r, c.y() - r, c.x() + r, c.y() + r};
  // Angle of the start about the centre, then counter-clockwise (left) or clockwise (right).
  const double a0 = std::atan2(piece.start.y - c.y(), piece.start.x - c.x());
  const double dir = piece.turn == Turn::Left ? 1.0 : -1.0;
  for (int k = 0; k < 4; ++k) {
    const double axis = k * kPi / 2.0;  // +x, +y, -x, -y
    // How far along the sweep the axis direction comes (in [0, 2π)).
    const double along = wrapToTwoPi(dir * (axis - a0));
    if (along > sweep + 1e-12) continue;
    if (k == 0) box.x1 = c.x() + r;
    if (k == 1) box.y1 = c.y() + r;
    if (k == 2) box.x0 = c.x() - r;
    if (k == 3) box.y0 = c.y() - r;
  }
  return box;
}

}  // namespace

AnalyticChecker::AnalyticChecker(std::vector<EngagementZone> zones, Domain domain,
                                 AnalyticCheckOptions options)
    : zones_(std::move(zones)), domain_(domain), options_(options) {
  state_index_ = std::make_shared<const ZoneStateIndex>(zones_);
  if (zones_.empty()) return;
  std::vector<PlanarBox> boxes;
  boxes.reserve(zones_.size());
  double max_r = 0.0;
  for (const auto& z : zones_) {
    max_r = std::max(max_r, z.maxRange());
    boxes.push_back(PlanarGridLayout::discBox(z.center().x(), z.center().y(), z.maxRange()));
  }
  PlanarBox all = boxes[0];
  for (const PlanarBox& b : boxes) {
    all = {std::min(all.x0, b.x0), std::min(all.y0, b.y0), std::max(all.x1, b.x1), std::max(all.y1, b.y1)};
  }
  const double extent = std::max({all.x1 - all.x0, all.y1 - all.y0, 1e-12});
  grid_ = PlanarGridLayout::square(all, std::max({max_r, extent / kMaxGridCellsPerAxis, 1e-12}), kMaxGridCellsPerAxis);
  PlanarCellLists<int>::Builder cells(grid_);
  zone_cells_.reserve(zones_.size());
  for (int i = 0; i < static_cast<int>(zones_.size()); ++i) {
    zone_cells_.push_back(grid_.cellsOf(boxes[static_cast<std::size_t>(i)]));
    cells.add(grid_, zone_cells_.back(), i);
  }
  cells_ = std::move(cells).finish();
}

template <typename Visitor>
void AnalyticChecker::forCandidates(double x_min, double x_max, double y_min, double y_max,
                                    Visitor&& visit) const {
  if (zones_.empty()) return;
  // Widened far beyond the rounding of the piece's computed box.
  const double slack = 0x1p-40 * (std::abs(x_min) + std::abs(x_max) + std::abs(y_min) + std::abs(y_max));
  const PlanarBox q{x_min - slack, y_min - slack, x_max + slack, y_max + slack};
  const PlanarBox& all = grid_.bounds();
  if (q.x1 < all.x0 || q.y1 < all.y0 || q.x0 > all.x1 || q.y0 > all.y1) return;
  const PlanarCellRange r = grid_.cellsOf(q);
  for (int cy = r.iy0; cy <= r.iy1; ++cy) {
    for (int cx = r.ix0; cx <= r.ix1; ++cx) {
      const std::size_t c = grid_.cellIndex(cx, cy);
      for (const int* it = cells_.begin(c); it != cells_.end(c); ++it) {
        // Visit each zone once: only in the first query cell that its cells share.
        const PlanarCellRange& z = zone_cells_[static_cast<std::size_t>(*it)];
        if (std::max(z.ix0, r.ix0) != cx || std::max(z.iy0, r.iy0) != cy) continue;
        if constexpr (std::is_same_v<decltype(visit(0)), bool>) {
          if (!visit(*it)) return;
        } else {
          visit(*it);
        }
      }
    }
  }
}

std::vector<int> AnalyticChecker::zonesNearPiece(const MotionPiece& piece, double margin) const {
  const PlanarBox box = pieceBox(piece);
  const double x0 = box.x0, x1 = box.x1, y0 = box.y0, y1 = box.y1;
  std::vector<int> out;
  forCandidates(x0 - margin, x1 + margin, y0 - margin, y1 + margin, [&](int i) {
    const auto& z = zones_[i];
    const double r = z.maxRange() + margin;
    // The exact box test (the grid's cells are coarser).
    if (z.center().x() + r < x0 || z.center().x() - r > x1 || z.center().y() + r < y0 || z.center().y() - r > y1) return;
    out.push_back(i);
  });
  std::sort(out.begin(), out.end());
  return out;
}

int AnalyticChecker::zoneContaining(const LiftedState& state) const {
  return state_index_->firstContaining(state);
}

CollisionResult AnalyticChecker::checkState(const LiftedState& state) const {
  if (!(std::isfinite(state.x) && std::isfinite(state.y) && std::isfinite(state.psi))) {
    return CollisionResult::invalidInput();
  }
  if (!domain_.contains(state.x, state.y)) return CollisionResult::domainExit(0.0);
  const int zone = state_index_->firstContaining(state);
  if (zone >= 0) return CollisionResult::zoneHit(zone, 0.0);
  return CollisionResult::clear();
}

CollisionResult AnalyticChecker::checkPiece(const MotionPiece& piece) const {
  if (!isFinite(piece.start) || !std::isfinite(piece.length) || piece.length < 0.0 ||
      (piece.turn != Turn::Straight && !(piece.turn_radius > 0.0 && std::isfinite(piece.turn_radius)))) {
    return CollisionResult::invalidInput();
  }
  CollisionResult result = CollisionResult::clear();
  const double exit_s = firstDomainExitArcLength(piece, domain_);
  MotionPiece truncated = piece;
  if (exit_s >= 0.0) {
    result = CollisionResult::domainExit(exit_s);
    truncated.length = exit_s;
  }
  // Planar bounding box of the piece (the whole turning circle for turns: a superset).
  double x0, x1, y0, y1;
  if (piece.turn == Turn::Straight) {
    const LiftedState e = truncated.end();
    x0 = std::min(piece.start.x, e.x);
    x1 = std::max(piece.start.x, e.x);
    y0 = std::min(piece.start.y, e.y);
    y1 = std::max(piece.start.y, e.y);
  } else {
    const Eigen::Vector2d c = piece.turnCenter();
    x0 = c.x() - piece.turn_radius;
    x1 = c.x() + piece.turn_radius;
    y0 = c.y() - piece.turn_radius;
    y1 = c.y() + piece.turn_radius;
  }
  // Widened by the tolerance: a piece within it of a zone's disc may be reported hit, so that
  // zone must be asked (and isPieceFree asks the same zones' verdicts).
  const double t = options_.tolerance > 0.0 ? options_.tolerance : 0.0;
  forCandidates(x0 - t, x1 + t, y0 - t, y1 + t, [&](int i) {
    const double s = firstThreatArcLength(truncated, zones_[i], options_);
    if (s < 0.0) return;
    const bool earlier = result.free || s < result.arc_length ||
                         (s == result.arc_length && result.reason == CollisionResult::Reason::kZone && i < result.zone);
    if (earlier) {
      result = CollisionResult::zoneHit(i, s);
      truncated.length = s;
    }
  });
  return result;
}

bool AnalyticChecker::isPieceFree(const MotionPiece& piece) const {
  if (!isFinite(piece.start) || !std::isfinite(piece.length) || piece.length < 0.0 ||
      (piece.turn != Turn::Straight && !(piece.turn_radius > 0.0 && std::isfinite(piece.turn_radius)))) {
    return false;
  }
  if (firstDomainExitArcLength(piece, domain_) >= 0.0) return false;
  const PlanarBox box = pieceBox(piece);
  const double t = options_.tolerance > 0.0 ? options_.tolerance : 0.0;  // as in checkPiece
  bool free = true;
  forCandidates(box.x0 - t, box.x1 + t, box.y0 - t, box.y1 + t, [&](int i) {
    free = pieceAvoidsZone(piece, zones_[static_cast<std::size_t>(i)], options_);
    return free;
  });
  return free;
}

}  // namespace ezlift::geometry
