#include "dubins_construction.h"

#include <cmath>
#include <stdexcept>

namespace ezlift::geometry::detail {

void checkInput(const LiftedState& from, double to_x, double to_y, double to_psi,
                double radius) {
  if (!isFinite(from)) throw std::invalid_argument("Dubins: start state is not finite");
  if (!std::isfinite(to_x) || !std::isfinite(to_y) || !std::isfinite(to_psi)) {
    throw std::invalid_argument("Dubins: goal is not finite");
  }
  // A subnormal radius would make the curvature 1/R infinite (found by fuzzing: NaN end states).
  if (!std::isfinite(radius) || !(radius >= kMinDubinsTurnRadius)) {
    throw std::invalid_argument("Dubins: turn radius must be finite and at least 2.2e-308 (1/R finite)");
  }
  // A huge radius made a turn's length 2πR overflow to inf (found by fuzzing: R = 1.7e308).
  if (radius > kMaxDubinsTurnRadius) {
    throw std::invalid_argument("Dubins: turn radius must be at most 1.1e307 (2πR finite)");
  }
}

// Not inlined so that the products are rounded to double before anyone sums them:
// shortestDubinsDistance must equal DubinsPath::length() bitwise even where the compiler could
// contract a*b + c into an FMA.
#if defined(__GNUC__)
__attribute__((noinline))
#endif
std::array<double, 3> worldLengths(const Candidate& c, double radius, const LiftedState& from) {
  const std::array<double, 3> l{{c.lengths[0] * radius, c.lengths[1] * radius, c.lengths[2] * radius}};
  const double reach = std::max(std::abs(from.x), std::abs(from.y)) + (l[0] + l[1] + l[2]);
  if (!std::isfinite(reach * (1.0 + 1e-9))) {
    throw std::invalid_argument("Dubins: the path would leave the range of a double (coordinates plus length overflow)");
  }
  return l;
}

}  // namespace ezlift::geometry::detail
