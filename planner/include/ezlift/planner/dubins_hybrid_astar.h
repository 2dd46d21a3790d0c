#pragma once
/// \file dubins_hybrid_astar.h
/// Hybrid A* (Dolgov, Thrun, Montemerlo, Diebel 2008) on the forward-only Dubins space, the
/// planner `hybrid-astar`. Why and how: docs/planners.md, "hybrid-astar".

#include <cstdint>
#include <memory>
#include <functional>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>

#include "ezlift/geometry/lifted_state.h"

namespace ezlift::planner {

class LiftedCostToGo;

/// Weighted hybrid A* on a RobustDubinsStateSpace. Expands a node (a continuous state) by a
/// left turn, a straight and a right turn at the maximum rate, each of arc length `step`; keeps a
/// child when the motion validator accepts its motion (in its flying direction) and it is the
/// cheapest state of its grid cell (`cell` LU in x and y, 2π / `headings` in ψ). Orders nodes by
/// g + weight · h (g: LU flown, h: obstacle-free Dubins distance to the nearest goal state) and
/// (with `obstacle_heuristic`: the larger of h and an obstacle-aware cost-to-go over the lifted
/// space, planner/src/lifted_cost_to_go.h) and
/// ends with the first free exact Dubins *shot* to a goal state, so every edge is a checked
/// forward Dubins motion and the path ends exactly at a goal state. Deterministic (draws no
/// random numbers). Resolution complete only: an exhausted grid is refined up to `refinements`
/// times, then searched again on up to `shifted_grids` shifted grids, then solve() returns ABORT. Stops at the first solution (not anytime). Not
/// thread-safe (one solve at a time).
class DubinsHybridAStar : public ompl::base::Planner {
 public:
  /// The state space must be a RobustDubinsStateSpace (throws std::invalid_argument otherwise at
  /// setup()). Declares the parameters `step`, `cell`, `headings`, `weight`, `shot_every`,
  /// `refinements`, `near_obstacle_states`, `shifted_grids` and `obstacle_heuristic`.
  explicit DubinsHybridAStar(const ompl::base::SpaceInformationPtr& si);
  ~DubinsHybridAStar() override;

  /// Searches until a shot reaches a goal state (EXACT_SOLUTION; the path is added to the
  /// problem definition and reported to its intermediate-solution callback), `ptc` holds
  /// (TIMEOUT; the next call resumes the search where it stopped) or every reachable cell is
  /// expanded (ABORT). After EXACT_SOLUTION or ABORT the next call searches afresh from the
  /// first start state. INVALID_START / INVALID_GOAL without a valid start / goal state;
  /// UNRECOGNIZED_GOAL_TYPE unless the goal is a GoalSampleableRegion.
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// Drops the search and the input states taken so far.
  void clear() override;
  /// Checks the state space (throws std::invalid_argument unless RobustDubinsStateSpace).
  void setup() override;
  /// The search tree: the start as start vertex, every kept node with the edge from its parent.
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// The path of the last solve() that found one (null before); clear() keeps it.
  const std::shared_ptr<ompl::geometric::PathGeometric>& lastSolutionPath() const { return last_path_; }
  /// Nodes expanded by the current (or last) search, over all its solve() calls and grids.
  std::uint64_t expandedNodes() const { return expanded_; }

  /// Arc length of one motion primitive (LU, default 0.02). Throws std::invalid_argument unless
  /// finite and > 0.
  void setStep(double step);
  /// See setStep.
  double getStep() const { return step_; }
  /// Side of a grid cell in x and y (LU, default 0.015). Throws std::invalid_argument unless
  /// finite and > 0.
  void setCell(double cell);
  /// See setCell.
  double getCell() const { return cell_; }
  /// Heading cells per turn (default 32). Throws std::invalid_argument outside [1, kMaxHeadings].
  void setHeadings(unsigned int headings);
  /// See setHeadings.
  unsigned int getHeadings() const { return headings_; }
  /// Weight of the heuristic (default 1.5). Throws std::invalid_argument unless finite and in
  /// [1, kMaxWeight].
  void setWeight(double weight);
  /// See setWeight.
  double getWeight() const { return weight_; }
  /// A shot to the goal every this many expansions (default 16; nodes near the goal always try
  /// one). Throws std::invalid_argument outside [1, kMaxShotEvery].
  void setShotEvery(unsigned int every);
  /// See setShotEvery.
  unsigned int getShotEvery() const { return shot_every_; }
  /// Orders nodes by the larger of the Dubins distance and an obstacle-aware cost-to-go (a
  /// Dijkstra over a grid of the lifted space with cells twice `cell`, built once per goal set
  /// when a search begins and kept until clear(); default false). Changing it drops a search
  /// under way: the next solve() starts afresh.
  void setObstacleHeuristic(bool on);
  /// See setObstacleHeuristic.
  bool getObstacleHeuristic() const { return obstacle_heuristic_; }

  /// How many times an exhausted search starts over on a finer grid (default 4; see the class
  /// comment). Throws std::invalid_argument above kMaxRefinements.
  void setRefinements(unsigned int refinements);
  /// See setRefinements.
  unsigned int getRefinements() const { return refinements_; }
  /// Most states per cell near obstacles at refined levels (default 4). Throws
  /// std::invalid_argument outside [1, kMaxNearObstacleStates].
  void setNearObstacleStates(unsigned int states);
  /// See setNearObstacleStates.
  unsigned int getNearObstacleStates() const { return near_obstacle_states_; }
  /// How many times a search whose finest grid is exhausted starts over, at the first level, on
  /// a shifted grid (default 0): its cells moved by fractions of a cell in x, y and ψ, and its
  /// primitives and cells scaled by a factor in [2^−1/2, 2^1/2], each grid refined as the first.
  /// Which states one state per cell prunes depends on where the cell borders fall, so a narrow
  /// passage that one grid cuts off is often open on another (why: docs/design_notes.md,
  /// "shifted grids"). The shifts and factors are the points k = 1, 2, … of an additive
  /// recurrence in four dimensions (Roberts' R4 sequence): deterministic, well spread, no random
  /// numbers. Throws std::invalid_argument above kMaxShiftedGrids.
  void setShiftedGrids(unsigned int grids);
  /// See setShiftedGrids.
  unsigned int getShiftedGrids() const { return shifted_grids_; }
  /// The largest accepted shifted_grids.
  static constexpr unsigned int kMaxShiftedGrids = 1000000;
  /// Shifted grids searched by the current (or last) search (0 … shifted_grids).
  unsigned int shiftedGridsSearched() const { return grid_; }
  /// The largest accepted near_obstacle_states.
  static constexpr unsigned int kMaxNearObstacleStates = 16;
  /// Refinement levels of the current (or last) search beyond the first grid (0 … refinements).
  unsigned int refinementLevel() const { return level_; }
  /// The largest accepted number of refinements.
  static constexpr unsigned int kMaxRefinements = 8;
  /// The factor of the primitive length, the cell and the heading bin at each refinement.
  static constexpr double kRefinementFactor = 2.0 / 3.0;
  /// The largest accepted number of heading cells.
  static constexpr unsigned int kMaxHeadings = 4096;
  /// The largest accepted heuristic weight.
  static constexpr double kMaxWeight = 100.0;
  /// The largest accepted shot_every.
  static constexpr unsigned int kMaxShotEvery = 1000000;

 private:
  /// A search node. Its state is held by value, as OMPL stores it (ψ in [−π, π)): an OMPL state
  /// per node cost several allocations, and the same searches run 6–12 % faster without them
  /// (five tail scenarios, docs/benchmarks.md, session 17).
  struct Node {
    geometry::LiftedState state;
    std::size_t parent = 0;  // index into nodes_ (the start is its own parent)
    double g = 0.0;          // LU flown from the start (primitive lengths)
    std::size_t goal = 0;    // index into goals_ of the goal state nearest to it
    double to_goal = 0.0;    // Dubins distance to that goal (LU)
    bool alive = true;       // still kept by its cell (false: superseded, skipped when popped)
  };
  using Entry = std::pair<double, std::size_t>;  // (g + weight · h, node index); ties: lower index first

  /// Takes the start and goal states (once) and opens a search at the start. False without them.
  bool beginSearch(const ompl::base::PlannerTerminationCondition& ptc);
  /// A grid cell: position indices from the domain's low corner (in cells of `cell`, clamped to
  /// ±2^62) and the heading bin; exact, so no two cells share a key (why 64 bits:
  /// docs/design_notes.md, "dubins_hybrid_astar.h").
  struct CellKey {
    std::int64_t ix = 0, iy = 0;
    std::uint32_t ih = 0;
    bool operator==(const CellKey& o) const { return ix == o.ix && iy == o.iy && ih == o.ih; }
  };
  struct CellKeyHash {
    std::size_t operator()(const CellKey& k) const {
      std::uint64_t h = static_cast<std::uint64_t>(k.ix) * 0x9E3779B97F4A7C15ull;
      h ^= static_cast<std::uint64_t>(k.iy) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
      h ^= static_cast<std::uint64_t>(k.ih) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
      return static_cast<std::size_t>(h);
    }
  };
  /// The states a cell keeps: the cheapest, and near obstacles up to capacity − 1 more.
  struct Cell {
    std::size_t best = 0;
    std::vector<std::size_t> extra;
  };
  /// Would a child of cost `g` be kept in cell `key` holding at most `capacity` states?
  bool admits(const CellKey& key, double g, unsigned int capacity) const;
  /// Adds a node (owning `state`) as the best of its cell and opens it.
  void push(const geometry::LiftedState& state, std::size_t parent, double g, const CellKey& key, unsigned int capacity);
  /// Starts the search over at refinement level `level` (keeps the expansion count).
  void restartAt(unsigned int level);
  /// Moves to shifted grid `grid` (0: the unshifted one) at the first level.
  void shiftTo(unsigned int grid);
  void freeNodes();
  /// The primitive length at the current refinement level (LU).
  double currentStep() const;
  CellKey cellKey(const geometry::LiftedState& state) const;
  /// The heuristic at `state`: at least the Dubins distance to the nearest goal state (LU),
  /// which goes to `*to_goal`, that goal's index to `*goal_index`.
  double heuristic(const geometry::LiftedState& state, std::size_t* goal_index, double* to_goal) const;
  /// Is the Dubins path between two node states free? (The space information's motion check.)
  bool checkMotion(const geometry::LiftedState& from, const geometry::LiftedState& to);

  std::vector<Node> nodes_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
  bool searching_ = false;
  ompl::base::State* start_ = nullptr;
  std::unordered_map<CellKey, Cell, CellKeyHash> cells_;
  std::vector<ompl::base::State*> goals_;
  std::vector<geometry::LiftedState> goal_states_;  // goals_, lifted
  double turn_radius_ = 0.0;                        // the state space's, when a search begins
  ompl::base::State* from_ = nullptr;  // scratch states for checkMotion
  ompl::base::State* to_ = nullptr;
  // getPlannerData's states, freed with the nodes; written by it (as OMPL planners, it is not to
  // run concurrently with solve() or itself).
  mutable std::vector<ompl::base::State*> data_states_;
  double step_ = 0.02;
  double cell_ = 0.015;
  unsigned int headings_ = 32;
  double weight_ = 1.5;
  unsigned int shot_every_ = 16;
  unsigned int refinements_ = 4;
  unsigned int near_obstacle_states_ = 4;
  unsigned int shifted_grids_ = 0;
  unsigned int grid_ = 0;          // shifted grid of the current search (0: unshifted)
  double grid_scale_ = 1.0;        // its factor of step_ and cell_
  double shift_x_ = 0.0;           // its shifts, as fractions of a cell
  double shift_y_ = 0.0;
  double shift_psi_ = 0.0;
  unsigned int level_ = 0;  // refinements done in the current search
  double level_cell_ = 0.015;        // cell_ at the current level
  unsigned int level_headings_ = 32;  // headings_ at the current level
  unsigned int level_capacity_ = 1;   // states per cell near obstacles at the current level
  std::uint64_t expanded_ = 0;
  std::shared_ptr<ompl::geometric::PathGeometric> last_path_;
  bool obstacle_heuristic_ = false;
  std::shared_ptr<const LiftedCostToGo> cost_to_go_;  // built for goals_ (obstacle_heuristic)
};

}  // namespace ezlift::planner
