#pragma once
/// \file lifted_cost_to_go.h
/// Private to ezlift::planner (not installed): an obstacle-aware cost-to-go estimate over the
/// lifted space (x, y, ψ) for hybrid A*'s heuristic (DubinsHybridAStar, `obstacle_heuristic`).
///
/// Hybrid A*'s own heuristic, the obstacle-free Dubins distance to the goal, knows nothing of the
/// zones: where a cluster of zones stands between the start and the goal, the search fills the
/// whole "depression" in front of it before it looks for the way round, and in a narrow passage
/// that is most of the budget. Dolgov et al. pair it with a holonomic distance that does see the
/// obstacles (a 2-D Dijkstra over the free cells). An engagement zone blocks a place only for
/// some headings (a cardioid's range is 0 flying straight away from its centre), so that 2-D
/// distance would see no obstacle at all: this one is a Dijkstra over a 3-D grid of the lifted
/// space instead, with a relaxation of the Dubins car that keeps the heading: from a cell it flies
/// to the neighbouring cell nearest to its heading bin's direction (one or two cells away, at
/// the distance between the cells' centres), or it turns in place by one bin at kTurnWeight
/// times the arc length R · 2π / headings that a turn at the minimum radius flies for it (a real
/// turn also moves the car on: the full arc length would count its length twice). A cell is free when the state
/// at its centre (clamped into the domain; the bin's middle heading) is valid; a blocked cell is still passable at
/// kBlockedFactor times its length, so a passage narrower than a cell is found late rather than
/// never. It guides a search and proves nothing: no path is accepted on its word.
///
/// Cost (measured in docs/benchmarks.md): one validity check per cell and one Dijkstra over them;
/// the grid is capped at kMaxCells cells (coarser cells in a large theatre).

#include <cstddef>
#include <cstdint>
#include <vector>

#include <ompl/base/SpaceInformation.h>

#include "ezlift/geometry/lifted_state.h"

namespace ezlift::planner {

class LiftedCostToGo {
 public:
  /// Most cells of the grid (positions × heading bins); beyond, the cells grow.
  static constexpr std::size_t kMaxCells = std::size_t{1} << 16;
  /// A blocked cell's moves cost this many times their length (of 2, 3, 4, 5, 6 and 8, 4 gave
  /// hybrid A* its first path soonest on 41 slow scenarios of the Monte Carlo study: see
  /// docs/benchmarks.md).
  static constexpr double kBlockedFactor = 4.0;
  /// The share of a turn's arc length that turning in place costs (0 and 1 were slower).
  static constexpr double kTurnWeight = 0.5;
  /// The fewest heading bins accepted.
  static constexpr unsigned int kMinHeadings = 4;

  /// Builds the field for the goal states `goals` (cost 0 in their cells) on the bounds of
  /// `si`'s RobustDubinsStateSpace, with cells of at least `cell` LU and `headings` bins (≥ kMinHeadings).
  /// Preconditions: `si` is set up, its space is a RobustDubinsStateSpace, `goals` is not empty,
  /// `cell` > 0. Throws std::invalid_argument otherwise.
  LiftedCostToGo(const ompl::base::SpaceInformation& si, const std::vector<const ompl::base::State*>& goals,
                 double cell, unsigned int headings);

  /// The estimate at `state` (LU): the value of the cell holding it (nearest cell for a state
  /// outside the bounds); +infinity where no goal cell can be reached.
  double at(const geometry::LiftedState& state) const;

  double cell() const { return cell_; }
  unsigned int headings() const { return headings_; }
  /// Cells whose centre state is invalid.
  std::size_t blockedCells() const { return blocked_; }

 private:
  std::size_t index(std::int64_t ix, std::int64_t iy, std::int64_t ih) const;
  std::int64_t column(double x) const;
  std::int64_t row(double y) const;
  std::int64_t bin(double psi) const;

  double x0_ = 0.0, y0_ = 0.0, cell_ = 0.0;
  std::int64_t nx_ = 0, ny_ = 0;
  unsigned int headings_ = 0;
  std::size_t blocked_ = 0;
  std::vector<double> cost_;  // by index(ix, iy, ih)
};

}  // namespace ezlift::planner
