#include "ezlift/geometry/lifted_state.h"

#include <cmath>

namespace ezlift::geometry {

Eigen::Vector2d LiftedState::headingVector() const { return {std::cos(psi), std::sin(psi)}; }

bool isFinite(const LiftedState& state) {
  return std::isfinite(state.x) && std::isfinite(state.y) && std::isfinite(state.psi);
}

}  // namespace ezlift::geometry
