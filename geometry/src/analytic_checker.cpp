#include "ezlift/geometry/analytic_checker.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "ezlift/geometry/angle.h"
#include "zone_state_index.h"

namespace ezlift::geometry {
namespace {

constexpr int kMaxGridCellsPerAxis = 512;

}  // namespace

AnalyticChecker::AnalyticChecker(std::vector<EngagementZone> zones, Domain domain,
                                 AnalyticCheckOptions options)
    : zones_(std::move(zones)), domain_(domain), options_(options) {
  state_index_ = std::make_shared<const ZoneStateIndex>(zones_);
  if (zones_.empty()) return;
  double x0 = zones_[0].center().x(), x1 = x0, y0 = zones_[0].center().y(), y1 = y0;
  double max_r = 0.0;
  for (const auto& z : zones_) {
    const double r = z.maxRange();
    max_r = std::max(max_r, r);
    x0 = std::min(x0, z.center().x() - r);
    x1 = std::max(x1, z.center().x() + r);
    y0 = std::min(y0, z.center().y() - r);
    y1 = std::max(y1, z.center().y() + r);
  }
  const double extent = std::max({x1 - x0, y1 - y0, 1e-12});
  cell_ = std::max({max_r, extent / kMaxGridCellsPerAxis, 1e-12});
  grid_x0_ = x0;
  grid_y0_ = y0;
  grid_nx_ = std::clamp(static_cast<int>(std::ceil((x1 - x0) / cell_)), 1, kMaxGridCellsPerAxis);
  grid_ny_ = std::clamp(static_cast<int>(std::ceil((y1 - y0) / cell_)), 1, kMaxGridCellsPerAxis);
  cells_.assign(static_cast<std::size_t>(grid_nx_) * grid_ny_, {});
  const auto cellOf = [this](double v, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((v - origin) / cell_)), 0, n - 1);
  };
  for (int i = 0; i < static_cast<int>(zones_.size()); ++i) {
    const auto& z = zones_[i];
    const double r = z.maxRange();
    const int cx0 = cellOf(z.center().x() - r, grid_x0_, grid_nx_);
    const int cx1 = cellOf(z.center().x() + r, grid_x0_, grid_nx_);
    const int cy0 = cellOf(z.center().y() - r, grid_y0_, grid_ny_);
    const int cy1 = cellOf(z.center().y() + r, grid_y0_, grid_ny_);
    for (int cy = cy0; cy <= cy1; ++cy) {
      for (int cx = cx0; cx <= cx1; ++cx) cells_[static_cast<std::size_t>(cy) * grid_nx_ + cx].push_back(i);
    }
  }
}

template <typename Visitor>
void AnalyticChecker::forCandidates(double x_min, double x_max, double y_min, double y_max,
                                    Visitor&& visit) const {
  if (zones_.empty()) return;
  if (x_max < grid_x0_ || y_max < grid_y0_ || x_min > grid_x0_ + grid_nx_ * cell_ ||
      y_min > grid_y0_ + grid_ny_ * cell_) {
    return;
  }
  const auto cellOf = [this](double v, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((v - origin) / cell_)), 0, n - 1);
  };
  const int qx0 = cellOf(x_min, grid_x0_, grid_nx_), qx1 = cellOf(x_max, grid_x0_, grid_nx_);
  const int qy0 = cellOf(y_min, grid_y0_, grid_ny_), qy1 = cellOf(y_max, grid_y0_, grid_ny_);
  for (int cy = qy0; cy <= qy1; ++cy) {
    for (int cx = qx0; cx <= qx1; ++cx) {
      for (int i : cells_[static_cast<std::size_t>(cy) * grid_nx_ + cx]) {
        // Visit each zone once: only in the first query cell that its box overlaps.
        const auto& z = zones_[i];
        const double r = z.maxRange();
        const int zx0 = std::max(cellOf(z.center().x() - r, grid_x0_, grid_nx_), qx0);
        const int zy0 = std::max(cellOf(z.center().y() - r, grid_y0_, grid_ny_), qy0);
        if (zx0 == cx && zy0 == cy) visit(i);
      }
    }
  }
}

std::vector<int> AnalyticChecker::zonesNearPiece(const MotionPiece& piece, double margin) const {
  double x0, x1, y0, y1;
  if (piece.turn == Turn::Straight) {
    const LiftedState e = piece.end();
    x0 = std::min(piece.start.x, e.x);
    x1 = std::max(piece.start.x, e.x);
    y0 = std::min(piece.start.y, e.y);
    y1 = std::max(piece.start.y, e.y);
  } else {
    // The arc's own box: its ends and the circle's extreme points it sweeps (the whole circle
    // for a sweep of 2π or more).
    const Eigen::Vector2d c = piece.turnCenter();
    const double r = piece.turn_radius;
    const double sweep = piece.length / r;
    if (!(sweep < 2.0 * kPi - 1e-9)) {
      x0 = c.x() - r;
      x1 = c.x() + r;
      y0 = c.y() - r;
      y1 = c.y() + r;
    } else {
      const LiftedState e = piece.end();
      x0 = std::min(piece.start.x, e.x);
      x1 = std::max(piece.start.x, e.x);
      y0 = std::min(piece.start.y, e.y);
      y1 = std::max(piece.start.y, e.y);
      // Angle of the start about the centre, then counter-clockwise (left) or clockwise (right).
      const double a0 = std::atan2(piece.start.y - c.y(), piece.start.x - c.x());
      const double dir = piece.turn == Turn::Left ? 1.0 : -1.0;
      for (int k = 0; k < 4; ++k) {
        const double axis = k * kPi / 2.0;  // +x, +y, -x, -y
        // How far along the sweep the axis direction comes (in [0, 2π)).
        const double along = wrapToTwoPi(dir * (axis - a0));
        if (along > sweep + 1e-12) continue;
        if (k == 0) x1 = c.x() + r;
        if (k == 1) y1 = c.y() + r;
        if (k == 2) x0 = c.x() - r;
        if (k == 3) y0 = c.y() - r;
      }
    }
  }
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
  forCandidates(x0, x1, y0, y1, [&](int i) {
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

}  // namespace ezlift::geometry
