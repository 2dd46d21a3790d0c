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
  grid_ = geometry::PlanarGridLayout::fitted({x0, y0, x1, y1}, w, 1024);
  // Boxes beyond the union cannot exist; a query box reaching beyond it lands in the border
  // cells (the layout clamps), and the exact overlap test of query() decides.
  geometry::PlanarCellLists<std::uint32_t>::Builder cells(grid_);
  for (std::uint32_t i = 0; i < boxes_.size(); ++i) {  // in index order: every list is sorted
    cells.add(grid_, grid_.cellsOf(boxes_[i]), i);
  }
  cells_ = std::move(cells).finish();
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
