#pragma once
/// \file domain.h
/// The closed rectangular operating domain.

#include <Eigen/Core>

namespace ezlift::geometry {

/// Closed rectangle [x_min, x_max] × [y_min, y_max] (LU). Boundary points are inside.
struct Domain {
  double x_min = 0.0;
  double x_max = 1.0;
  double y_min = 0.0;
  double y_max = 1.0;

  bool contains(double x, double y) const {
    return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
  }
  bool contains(const Eigen::Vector2d& p) const { return contains(p.x(), p.y()); }
  double width() const { return x_max - x_min; }
  double height() const { return y_max - y_min; }
  Eigen::Vector2d center() const { return {0.5 * (x_min + x_max), 0.5 * (y_min + y_max)}; }
};

}  // namespace ezlift::geometry
