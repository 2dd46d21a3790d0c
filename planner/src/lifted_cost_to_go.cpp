#include "lifted_cost_to_go.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "ezlift/geometry/angle.h"
#include "ezlift/planner/robust_dubins_state_space.h"

namespace ezlift::planner {

namespace ob = ompl::base;

namespace {

/// floor(t) clamped to [0, n - 1]; NaN gives 0 (an index into a grid axis of n > 0 cells).
std::int64_t clampedIndex(double t, std::int64_t n) {
  const double c = std::floor(t);
  return static_cast<std::int64_t>(std::clamp(std::isnan(c) ? 0.0 : c, 0.0, static_cast<double>(n - 1)));
}

/// The neighbour offset (cells) whose direction is nearest to `theta` among the 24 cells within
/// two of the centre; ties go to the shorter offset.
std::array<int, 2> offsetNearest(double theta) {
  std::array<int, 2> best{1, 0};
  double best_error = std::numeric_limits<double>::infinity();
  double best_length = 0.0;
  for (int dy = -2; dy <= 2; ++dy) {
    for (int dx = -2; dx <= 2; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const double error = std::abs(geometry::wrapToPi(std::atan2(dy, dx) - theta));
      const double length = std::hypot(dx, dy);
      if (error < best_error - 1e-12 || (error < best_error + 1e-12 && length < best_length)) {
        best = {dx, dy};
        best_error = error;
        best_length = length;
      }
    }
  }
  return best;
}

}  // namespace

LiftedCostToGo::LiftedCostToGo(const ob::SpaceInformation& si, const std::vector<const ob::State*>& goals,
                               double cell, unsigned int headings) {
  const auto* space = dynamic_cast<const RobustDubinsStateSpace*>(si.getStateSpace().get());
  if (space == nullptr) throw std::invalid_argument("LiftedCostToGo needs a RobustDubinsStateSpace");
  if (goals.empty()) throw std::invalid_argument("LiftedCostToGo needs a goal state");
  if (!(std::isfinite(cell) && cell > 0.0)) throw std::invalid_argument("LiftedCostToGo: cell must be a finite length > 0");
  if (headings < kMinHeadings) {
    throw std::invalid_argument("LiftedCostToGo: headings must be at least " + std::to_string(kMinHeadings));
  }
  const ob::RealVectorBounds& b = space->getBounds();
  const double width = std::max(b.high[0] - b.low[0], 0.0), height = std::max(b.high[1] - b.low[1], 0.0);
  headings_ = static_cast<unsigned int>(std::min<std::size_t>(headings, kMaxCells));
  // Cells grow until the grid fits kMaxCells (square roots first: the area may overflow).
  const double fit = std::sqrt(width) * std::sqrt(height) * std::sqrt(static_cast<double>(headings_) / kMaxCells);
  cell_ = std::max(cell, fit * (1.0 + 1e-9));
  const auto count = [&](double extent) {
    const double n = std::ceil(extent / cell_);
    return static_cast<std::int64_t>(std::clamp(n, 1.0, static_cast<double>(kMaxCells)));
  };
  x0_ = b.low[0];
  y0_ = b.low[1];
  nx_ = count(width);
  ny_ = count(height);
  while (static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) * headings_ > kMaxCells) {
    cell_ *= 1.01;  // rounding of the fit above; a few steps at most
    nx_ = count(width);
    ny_ = count(height);
  }
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) * headings_;

  // Which cells are blocked: the state at the centre (clamped into the bounds), with the bin's
  // middle heading.
  const double per_bin = geometry::kTwoPi / headings_;
  std::vector<unsigned char> blocked(n, 0);
  ob::State* probe = si.allocState();
  for (std::int64_t ih = 0; ih < static_cast<std::int64_t>(headings_); ++ih) {
    const double psi = (static_cast<double>(ih) + 0.5) * per_bin;
    for (std::int64_t iy = 0; iy < ny_; ++iy) {
      for (std::int64_t ix = 0; ix < nx_; ++ix) {
        // The centre, clamped into the bounds (the last column and row stick out of them).
        const geometry::LiftedState s{std::min(x0_ + (static_cast<double>(ix) + 0.5) * cell_, b.high[0]),
                                      std::min(y0_ + (static_cast<double>(iy) + 0.5) * cell_, b.high[1]), psi};
        RobustDubinsStateSpace::fromLifted(s, probe);
        if (!si.isValid(probe)) {
          blocked[index(ix, iy, ih)] = 1;
          ++blocked_;
        }
      }
    }
  }
  si.freeState(probe);

  // Each bin's move and its length; the turn by one bin at the minimum radius.
  std::vector<std::array<int, 2>> offset(headings_);
  std::vector<double> fly(headings_);
  for (unsigned int h = 0; h < headings_; ++h) {
    offset[h] = offsetNearest((h + 0.5) * per_bin);
    fly[h] = std::hypot(offset[h][0], offset[h][1]) * cell_;
  }
  const double turn = kTurnWeight * space->turnRadius() * per_bin;

  // Dijkstra backward from the goal cells: a cell's cost is the cheapest relaxed flight from it
  // to a goal cell.
  cost_.assign(n, std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  for (const ob::State* g : goals) {
    const geometry::LiftedState s = RobustDubinsStateSpace::toLifted(g);
    const std::size_t i = index(column(s.x), row(s.y), bin(s.psi));
    if (cost_[i] > 0.0) {
      cost_[i] = 0.0;
      open.emplace(0.0, i);
    }
  }
  const auto relax = [&](std::size_t from, std::size_t to, double length, double to_cost) {
    // `from` → `to` is a forward move of `length`; `to` is settled at `to_cost`.
    const double factor = (blocked[from] != 0 || blocked[to] != 0) ? kBlockedFactor : 1.0;
    const double c = to_cost + factor * length;
    if (c < cost_[from]) {
      cost_[from] = c;
      open.emplace(c, from);
    }
  };
  const std::int64_t plane = nx_ * ny_;
  while (!open.empty()) {
    const auto [c, i] = open.top();
    open.pop();
    if (c > cost_[i]) continue;
    const auto ih = static_cast<std::int64_t>(i / static_cast<std::size_t>(plane));
    const std::int64_t rest = static_cast<std::int64_t>(i) - ih * plane;
    const std::int64_t iy = rest / nx_, ix = rest - iy * nx_;
    // Flown into (ix, iy) along bin ih from the cell one move behind.
    const std::int64_t px = ix - offset[static_cast<std::size_t>(ih)][0];
    const std::int64_t py = iy - offset[static_cast<std::size_t>(ih)][1];
    if (px >= 0 && px < nx_ && py >= 0 && py < ny_) relax(index(px, py, ih), i, fly[static_cast<std::size_t>(ih)], c);
    // Turned into bin ih from a neighbouring bin, in place.
    const auto h = static_cast<std::int64_t>(headings_);
    relax(index(ix, iy, (ih + 1) % h), i, turn, c);
    relax(index(ix, iy, (ih + h - 1) % h), i, turn, c);
  }
}

std::size_t LiftedCostToGo::index(std::int64_t ix, std::int64_t iy, std::int64_t ih) const {
  return static_cast<std::size_t>((ih * ny_ + iy) * nx_ + ix);
}

std::int64_t LiftedCostToGo::column(double x) const { return clampedIndex((x - x0_) / cell_, nx_); }

std::int64_t LiftedCostToGo::row(double y) const { return clampedIndex((y - y0_) / cell_, ny_); }

std::int64_t LiftedCostToGo::bin(double psi) const {
  return clampedIndex(geometry::wrapToTwoPi(psi) / (geometry::kTwoPi / headings_), static_cast<std::int64_t>(headings_));
}

double LiftedCostToGo::at(const geometry::LiftedState& state) const {
  return cost_[index(column(state.x), row(state.y), bin(state.psi))];
}

}  // namespace ezlift::planner
