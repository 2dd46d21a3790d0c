#pragma once
// Internal to ezlift::meshes: the unit roundoff of IEEE double, the base of the mesher's and the
// mesh world's rounding allowances.

namespace ezlift::meshes {

/// u = 2^-53: |fl(x) − x| ≤ u·|x| for every rounded double operation.
inline constexpr double kUnitRoundoff = 0x1p-53;

}  // namespace ezlift::meshes
