#pragma once
/// \file dubins.h
/// A robust solver for shortest forward Dubins paths (x' = cos ψ, y' = sin ψ, |ψ'| ≤ 1/R).
///
/// Units: positions and arc lengths in length units (LU), headings in radians (counter-clockwise
/// from +x, taken modulo 2π on input), turn radius R in LU.
///
/// Robustness contract: the solver never asserts or aborts. It throws std::invalid_argument for
/// non-finite input, an R outside [kMinDubinsTurnRadius, kMaxDubinsTurnRadius], a distance / R
/// that overflows a double, or a path that could leave the range of one (only when the
/// coordinates plus distance plus 6πR are near DBL_MAX). Every other input returns a valid path
/// whose integrated end state matches the target to about 1e-10·max(1, R) LU in position and
/// 1e-10 rad in heading (plus ~1e-15 relative to the coordinates' size). The start heading of a
/// returned path is wrapped to [0, 2π). Why these limits: docs/design_notes.md, "dubins.h".
///
/// Thread safety: all functions are pure and may be called concurrently; a DubinsPath is a
/// plain value.

#include <array>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/motion_piece.h"

namespace ezlift::geometry {

/// Smallest turn radius (LU) the solver accepts: DBL_MIN, so that 1/R is finite.
inline constexpr double kMinDubinsTurnRadius = std::numeric_limits<double>::min();
/// Largest turn radius (LU) the solver accepts: DBL_MAX / 16, so that a turn's length (< 2πR)
/// and every sum of three piece lengths stay finite.
inline constexpr double kMaxDubinsTurnRadius = std::numeric_limits<double>::max() / 16;

/// The six Dubins words: the turn sequence of a path (L = left, S = straight, R = right).
enum class DubinsWord { LSL, RSR, LSR, RSL, RLR, LRL };

/// "LSL", "RSR", "LSR", "RSL", "RLR" or "LRL".
std::string toString(DubinsWord word);

/// The three turns of a word, in order.
std::array<Turn, 3> turnsOf(DubinsWord word);

/// A forward Dubins path: three pieces of the turns of `word` with arc lengths `lengths`.
/// Invariants of solver output: lengths ≥ 0; turning lengths lie in [0, 2πR).
/// A path from the free-heading solver may have a zero third length (a CS or CC path).
struct DubinsPath {
  LiftedState start;                          ///< start state (solver output: ψ in [0, 2π))
  DubinsWord word = DubinsWord::LSL;          ///< turn sequence
  std::array<double, 3> lengths{{0.0, 0.0, 0.0}};  ///< arc lengths in LU (≥ 0)
  double turn_radius = 1.0;                   ///< LU, > 0

  /// Total arc length (LU): the sum of `lengths`.
  double length() const;
  /// The pieces in order, each starting where the previous ends (ψ continuous, not wrapped);
  /// pieces of zero length are omitted, so a zero-length path has no pieces.
  std::vector<MotionPiece> pieces() const;
  /// The state after arc length s (LU); s is clamped to [0, length()]. ψ is wrapped to [0, 2π).
  LiftedState stateAt(double s) const;
  /// stateAt(length()): the end state, ψ wrapped to [0, 2π).
  LiftedState end() const;
};

/// Shortest forward Dubins path from `from` to `to` with turn radius `turn_radius` (LU), the
/// minimum over all six words. Coincident states give a zero-length path. Ties are broken in
/// the enum order of DubinsWord (so flying straight ahead is LSL with zero-length turns).
/// The result is bitwise the shortest of allDubinsPaths(from, to, turn_radius) (lengths compared
/// in units of R). No heap allocation.
/// \throws std::invalid_argument if a state is not finite, turn_radius is outside
///         [kMinDubinsTurnRadius, kMaxDubinsTurnRadius], the distance divided by turn_radius
///         overflows, or the path could leave the range of a double.
DubinsPath shortestDubinsPath(const LiftedState& from, const LiftedState& to, double turn_radius);

/// Length (LU) of the shortest forward Dubins path, for hot paths such as a planner's distance
/// function: equals shortestDubinsPath(from, to, turn_radius).length() bitwise, without building
/// the DubinsPath. No heap allocation.
/// \throws std::invalid_argument as shortestDubinsPath.
double shortestDubinsDistance(const LiftedState& from, const LiftedState& to, double turn_radius);

/// shortestDubinsDistance(from, to, turn_radius) when that is at most `cutoff` (LU), bitwise;
/// +infinity when the solver's lower bounds on every word already exceed `cutoff` (the distance
/// is then above it), without building a path: for neighbour searches, where most candidates
/// lose to the best one found so far. A NaN cutoff prunes nothing.
/// \throws std::invalid_argument as shortestDubinsPath, except that a path that would leave
/// the range of a double is pruned (+infinity) rather than reported when it is above the cutoff.
double shortestDubinsDistanceBelow(const LiftedState& from, const LiftedState& to, double turn_radius, double cutoff);

/// Every feasible word's path from `from` to `to` (for tests and alternatives), at most one per
/// word (the shorter of the two CCC constructions), in the enum order of DubinsWord. LSL and RSR
/// are always present; LSR/RSL need the opposite circles not to overlap, RLR/LRL need the
/// same-side circle centres within 4R.
/// \throws std::invalid_argument as shortestDubinsPath.
std::vector<DubinsPath> allDubinsPaths(const LiftedState& from, const LiftedState& to,
                                       double turn_radius);

/// Shortest forward path from `from` to the position `to` (LU) with free terminal heading.
/// Computed exactly as the minimum over the CS paths (LS, RS: tangent from a start circle to the
/// point) and the CC paths (LR, RL: both intersections of the middle circle), which contain the
/// optimum (Bui, Souères, Boissonnat, Laumond 1994). The result is stored in the six-word form
/// with a zero third length: LS as LSL, RS as RSR, LR as LRL, RL as RLR. Its end() position is
/// `to`; its end heading is whatever the optimum arrives with.
/// \throws std::invalid_argument if `from` or `to` is not finite, turn_radius is outside
///         [kMinDubinsTurnRadius, kMaxDubinsTurnRadius], the distance divided by turn_radius
///         overflows, or the path could leave the range of a double.
DubinsPath shortestDubinsPathToPoint(const LiftedState& from, const Eigen::Vector2d& to,
                                     double turn_radius);

}  // namespace ezlift::geometry
