#include "footprint_grid.h"

#include <algorithm>
#include <cmath>

namespace ezlift::meshes::detail {

FootprintGrid::FootprintGrid(std::vector<PlanarBox> boxes) : boxes_(std::move(boxes)) {
  if (boxes_.empty()) return;
  double x0 = boxes_[0].x0, y0 = boxes_[0].y0, x1 = boxes_[0].x1, y1 = boxes_[0].y1;
  std::vector<double> widths;
  widths.reserve(boxes_.size());
  for (const PlanarBox& b : boxes_) {
    x0 = std::min(x0, b.x0), y0 = std::min(y0, b.y0), x1 = std::max(x1, b.x1), y1 = std::max(y1, b.y1);
    widths.push_back(std::max(b.x1 - b.x0, b.y1 - b.y0));
  }
  // Cells about the median box size: a box then lies in at most four cells, a cell holds about
  // as many boxes as overlap a point. At most 1024 cells per axis.
  std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
  const double w = widths[widths.size() / 2];
  const double wx = x1 - x0, wy = y1 - y0;
  nx_ = (w > 0.0 && wx > 0.0) ? static_cast<int>(std::clamp(std::ceil(wx / w), 1.0, 1024.0)) : 1;
  ny_ = (w > 0.0 && wy > 0.0) ? static_cast<int>(std::clamp(std::ceil(wy / w), 1.0, 1024.0)) : 1;
  ox_ = x0, oy_ = y0;
  sx_ = wx > 0.0 ? nx_ / wx : 1.0;
  sy_ = wy > 0.0 ? ny_ / wy : 1.0;
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  std::vector<std::uint32_t> count(cells + 1, 0);
  const auto each_cell = [&](const PlanarBox& b, auto&& f) {
    for (int j = cellY(b.y0); j <= cellY(b.y1); ++j) {
      for (int i = cellX(b.x0); i <= cellX(b.x1); ++i) f(static_cast<std::size_t>(j) * nx_ + i);
    }
  };
  for (const PlanarBox& b : boxes_) each_cell(b, [&](std::size_t c) { ++count[c + 1]; });
  start_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] = start_[c] + count[c + 1];
  items_.resize(start_[cells]);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::uint32_t i = 0; i < boxes_.size(); ++i) {  // in index order: every list is sorted
    each_cell(boxes_[i], [&](std::size_t c) { items_[fill[c]++] = i; });
  }
}

// Cells of a coordinate, clamped into the grid: a box reaching beyond the union of the boxes
// lands in the border cells, and the exact overlap test at the end decides.
int FootprintGrid::cellX(double x) const {
  const double t = (x - ox_) * sx_;
  return t > 0.0 ? std::min(static_cast<int>(std::min(t, 1e9)), nx_ - 1) : 0;
}
int FootprintGrid::cellY(double y) const {
  const double t = (y - oy_) * sy_;
  return t > 0.0 ? std::min(static_cast<int>(std::min(t, 1e9)), ny_ - 1) : 0;
}

std::vector<std::uint32_t>& FootprintGrid::scratch() {
  thread_local std::vector<std::uint32_t> v;
  return v;
}

void FootprintGrid::sortUnique(std::vector<std::uint32_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace ezlift::meshes::detail
