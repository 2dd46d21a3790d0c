#pragma once
/// \file domain.h
/// The closed rectangular operating domain.

#include <Eigen/Core>

namespace ezlift::geometry {

/// Closed rectangle [x_min, x_max] × [y_min, y_max] (LU) in the plane of the lifted frame; the
/// domain of the lifted space is this rectangle × S¹ (every heading). Boundary points are inside.
/// Valid scenarios have x_min < x_max and y_min < y_max. A plain value (thread-safe reads).
struct Domain {
  double x_min = 0.0;  ///< LU
  double x_max = 1.0;  ///< LU
  double y_min = 0.0;  ///< LU
  double y_max = 1.0;  ///< LU

  /// True iff (x, y) (LU) lies in the closed rectangle (no tolerance; NaN is outside).
  bool contains(double x, double y) const {
    return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
  }
  /// contains(p.x(), p.y()).
  bool contains(const Eigen::Vector2d& p) const { return contains(p.x(), p.y()); }
  /// x_max − x_min (LU).
  double width() const { return x_max - x_min; }
  /// y_max − y_min (LU).
  double height() const { return y_max - y_min; }
  /// The centre of the rectangle (LU).
  Eigen::Vector2d center() const { return {0.5 * (x_min + x_max), 0.5 * (y_min + y_max)}; }
};

}  // namespace ezlift::geometry
