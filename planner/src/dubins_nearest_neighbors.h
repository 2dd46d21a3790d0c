#pragma once
/// \file dubins_nearest_neighbors.h
/// Private to ezlift::planner (not installed): the neighbour structures of ezlift's tree planners
/// (OMPL's RRT* family as makePlanner makes them, DubinsRRTConnect, ConnectThenRRTstar).
/// Neighbour queries under the (asymmetric, non-metric) Dubins distance for OMPL's tree planners.

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/datastructures/NearestNeighborsSqrtApprox.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"
#include "ezlift/geometry/planar_grid.h"
#include "ezlift/planner/robust_dubins_state_space.h"

namespace ezlift::planner {

/// Planar layout of a structure's grid, given to its constructor.
struct NearestNeighborGrid {
  double x_min = 0.0, y_min = 0.0, x_max = 1.0, y_max = 1.0;
  double cell = 0.05;         ///< LU
  double turn_radius = 0.0;  ///< LU; > 0 enables the heading lower bound R·|Δψ|
};

/// The grid of a planning problem on `si`: the bounds of its RobustDubinsStateSpace (the
/// scenario's domain, see ProblemSetup), cells of 1/24 of the longer side, the heading bound
/// with R·(1 − 1e-9). A function of the space alone, so every planner built on `si` (by
/// planPath, a ProblemSetup or makePlanner directly) gets the grid of its own problem. nullopt
/// for another state space (the planners then keep OMPL's default structure).
inline std::optional<NearestNeighborGrid> neighborGridFor(const ompl::base::SpaceInformation& si) {
  const auto* space = dynamic_cast<const RobustDubinsStateSpace*>(si.getStateSpace().get());
  if (space == nullptr) return std::nullopt;
  const ompl::base::RealVectorBounds& b = space->getBounds();
  const double width = b.high[0] - b.low[0], height = b.high[1] - b.low[1];
  return NearestNeighborGrid{b.low[0], b.low[1], b.high[0], b.high[1], std::max(width, height) / 24.0,
                             space->turnRadius() * (1.0 - 1e-9)};
}

/// OMPL's choice for non-metric spaces (NearestNeighborsSqrtApprox) with exact, pruned k- and
/// r-neighbour queries under the two-way distance min(d(e → q), d(q → e)): RRT* takes both its
/// candidate parents (e → q) and its rewiring targets (q → e) from one neighbour set, and with
/// the one-way distance a node that is only reachable *from* the new one (such as a goal at the
/// domain's corner) is never rewired. OMPL's versions sort the whole set with a comparator that recomputes two
/// distances per comparison (O(n log k) Dubins solves per query); here each candidate's distance
/// is computed once, and candidates are visited ring by ring on a planar grid, stopping once the
/// ring's Euclidean distance — a lower bound of the Dubins length — exceeds the k-th (or r)
/// best; a candidate whose lower bound max(Euclidean, R·|Δψ|) (a heading change of |Δψ| needs
/// that much turning) cannot beat the current bound is not solved at all. Results equal an
/// exhaustive scan except in near-ties: where R is far larger than the distance between states,
/// the solver's computed length can sit below that lower bound by ~1e-5 relative (session 17's
/// attack; not yet covered by a margin). nearest() stays OMPL's approximate one: its
/// randomness keeps RRT*'s goal samples from retrying one blocked connection forever (an exact
/// nearest() did exactly that at the paper's corner goal). `T` is an OMPL motion pointer (has
/// a `state` member holding an SE(2) state); distFun_(element, query) is the element → query
/// Dubins length. With `kExactNearest`, nearest() is exact too (one-way, element → query): RRT-
/// Connect needs it to ever reach the other tree. Not thread-safe: one query or modification at
/// a time (queries share a scratch buffer, as OMPL's nearest() shares its offset).
template <typename T, bool kExactNearest>
class DubinsNearestNeighborsImpl : public ompl::NearestNeighborsSqrtApprox<T> {
  using Base = ompl::NearestNeighborsSqrtApprox<T>;

 public:
  // The layout is the shared planar grid's (fitted cells of about grid.cell, at most 512 per
  // axis, clamped); the storage is not its CSR lists: elements come and go during planning, so
  // each cell keeps a vector.
  explicit DubinsNearestNeighborsImpl(const NearestNeighborGrid& grid)
      : grid_(grid),
        layout_(geometry::PlanarGridLayout::fitted({grid.x_min, grid.y_min, grid.x_max, grid.y_max}, grid.cell, 512)),
        cells_(layout_.cellCount()) {}

  /// Solve the candidates' distances with geometry::shortestDubinsDistanceBelow, cut off at
  /// the query's current bound (the k-th best, the radius): a candidate that cannot win costs
  /// the solver's lower bounds, not a path. Precondition: the distance function is the Dubins
  /// length element → query (`reversed`: query → element) on this turn radius (LU), bitwise as
  /// RobustDubinsStateSpace::distance computes it: the results stay an exhaustive scan's, up to
  /// near-ties (see the class comment).
  void setDubinsDistance(double turn_radius, bool reversed) {
    dubins_radius_ = turn_radius;
    reversed_ = reversed;
  }

  void clear() override {
    Base::clear();
    for (auto& c : cells_) c.clear();
  }
  void add(const T& data) override {
    Base::add(data);
    cells_[cellIndex(data)].push_back(data);
  }
  void add(const std::vector<T>& data) override {
    Base::add(data);
    for (const auto& d : data) cells_[cellIndex(d)].push_back(d);
  }
  bool remove(const T& data) override {
    if (!Base::remove(data)) return false;
    auto& c = cells_[cellIndex(data)];
    const auto it = std::find(c.begin(), c.end(), data);
    if (it != c.end()) c.erase(it);
    return true;
  }

  T nearest(const T& data) const override {
    if (!kExactNearest) return Base::nearest(data);
    T best{};
    double best_d = INFINITY;
    search(data, /*two_way=*/false, [&] { return best_d; },
           [&](double dist, const T& e) {
             if (dist < best_d) {
               best_d = dist;
               best = e;
             }
           });
    if (!std::isfinite(best_d)) return Base::nearest(data);  // empty: let OMPL raise its error
    return best;
  }

  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    nbh.clear();
    if (k == 0) return;
    std::vector<std::pair<double, T>>& best = scratch();
    best.clear();
    search(data, /*two_way=*/true, [&] { return best.size() < k ? INFINITY : best.back().first; },
           [&](double dist, const T& e) {
             if (best.size() == k && !(dist < best.back().first)) return;
             const auto pos = std::upper_bound(best.begin(), best.end(), dist,
                                               [](double v, const std::pair<double, T>& p) { return v < p.first; });
             best.insert(pos, {dist, e});
             if (best.size() > k) best.pop_back();
           });
    for (const auto& p : best) nbh.push_back(p.second);
  }

  void nearestR(const T& data, double radius, std::vector<T>& nbh) const override {
    nbh.clear();
    std::vector<std::pair<double, T>>& found = scratch();
    found.clear();
    search(data, /*two_way=*/true, [&] { return radius; },
           [&](double dist, const T& e) {
             if (dist <= radius) found.emplace_back(dist, e);
           });
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& p : found) nbh.push_back(p.second);
  }

 private:
  std::vector<std::pair<double, T>>& scratch() const { return scratch_; }
  static const ompl::base::SE2StateSpace::StateType& se2(const T& t) {
    return *t->state->template as<ompl::base::SE2StateSpace::StateType>();
  }
  /// A lower bound (LU) of the Dubins length between the states, either way: max(Euclidean,
  /// R·|Δψ|), less 1e-12 relative for its rounding. Squares instead of std::hypot and a fold of
  /// the yaw difference instead of std::remainder (OMPL keeps yaws in [−π, π]): the two library
  /// calls were an eighth of RRT-Connect's time.
  double lowerBound(const ompl::base::SE2StateSpace::StateType& q, const ompl::base::SE2StateSpace::StateType& e) const {
    const double dx = e.getX() - q.getX(), dy = e.getY() - q.getY();
    constexpr double kSquareSafe = 1e150;
    const double euclid = (std::abs(dx) < kSquareSafe && std::abs(dy) < kSquareSafe) ? std::sqrt(dx * dx + dy * dy)
                                                                                        : std::hypot(dx, dy);
    double dpsi = std::abs(q.getYaw() - e.getYaw());
    if (!(dpsi <= geometry::kTwoPi)) dpsi = std::abs(std::remainder(dpsi, geometry::kTwoPi));  // yaws out of range
    dpsi = std::min(dpsi, geometry::kTwoPi - dpsi);
    return std::max(euclid, grid_.turn_radius * dpsi) * (1.0 - 1e-12);
  }
  /// distFun_(a, b) when that is at most `cutoff`; otherwise it or any value above the cutoff.
  double distance(const T& a, const T& b, double cutoff) const {
    if (!(dubins_radius_ > 0.0)) return this->distFun_(a, b);
    const T& from = reversed_ ? b : a;
    const T& to = reversed_ ? a : b;
    return geometry::shortestDubinsDistanceBelow(RobustDubinsStateSpace::toLifted(from->state),
                                                 RobustDubinsStateSpace::toLifted(to->state), dubins_radius_, cutoff);
  }
  std::size_t cellIndex(const T& t) const {
    const auto& s = se2(t);
    return layout_.cellOf(s.getX(), s.getY());
  }

  // Visits elements ring by ring (Chebyshev rings of cells) around the query's cell. Every
  // point of ring r ≥ 1 is at least (r − 1)·cell from the query, wherever it sits in its cell;
  // rings beyond bound() are skipped, and so is everything after them.
  template <typename Bound, typename Visit>
  void search(const T& query, bool two_way, Bound&& bound, Visit&& visit) const {
    const auto& q = se2(query);
    const int nx = layout_.nx(), ny = layout_.ny();
    const int qx = layout_.cellX(q.getX()), qy = layout_.cellY(q.getY());
    const int max_ring = std::max({qx, nx - 1 - qx, qy, ny - 1 - qy});
    // (+∞ on an axis of one cell, where no ring reaches; less 10⁻¹² relative for the rounding of
    // the cell map.)
    const double cell_min = std::min(layout_.cellWidth(), layout_.cellHeight()) * (1.0 - 1e-12);
    for (int r = 0; r <= max_ring; ++r) {
      const double lower = r <= 1 ? 0.0 : (r - 1) * cell_min;
      if (lower > bound()) break;
      for (int y = qy - r; y <= qy + r; ++y) {
        if (y < 0 || y >= ny) continue;
        const bool full_row = (y == qy - r || y == qy + r);
        const int step = (full_row || r == 0) ? 1 : 2 * r;
        for (int x = qx - r; x <= qx + r; x += step) {
          if (x < 0 || x >= nx) continue;
          for (const T& e : cells_[layout_.cellIndex(x, y)]) {
            const double lb = lowerBound(q, se2(e));
            const double cutoff = bound();
            if (lb > cutoff) continue;
            // Neighbours in either direction: RRT* picks parents (e → query) and rewires
            // (query → e) from the same set. The reverse one matters only below the forward one.
            const double forward = distance(e, query, cutoff);
            visit(two_way ? std::min(forward, distance(query, e, std::min(cutoff, forward))) : forward, e);
          }
        }
      }
    }
  }

  NearestNeighborGrid grid_;
  double dubins_radius_ = 0.0;  // > 0: distances through shortestDubinsDistanceBelow
  bool reversed_ = false;
  geometry::PlanarGridLayout layout_;
  std::vector<std::vector<T>> cells_;
  mutable std::vector<std::pair<double, T>> scratch_;  // candidates of one query
};

/// RRT*'s structure: exact two-way k/r-neighbours, OMPL's approximate nearest().
template <typename T>
using DubinsNearestNeighbors = DubinsNearestNeighborsImpl<T, false>;
/// RRT-Connect's structure: exact nearest() as well.
template <typename T>
using ExactDubinsNearestNeighbors = DubinsNearestNeighborsImpl<T, true>;

}  // namespace ezlift::planner
