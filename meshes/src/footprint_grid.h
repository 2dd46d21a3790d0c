#pragma once
/// \file footprint_grid.h
/// Internal (not installed): the mesh world's broadphase. A uniform grid over the obstacles'
/// planar (x, y) bounding boxes answering "which boxes overlap this box?".
///
/// Every zone tube spans the whole heading period, so only the planar footprint separates
/// obstacles. FCL's DynamicAABBTree over those footprints grew with N (tree depth, cache
/// misses); this grid answers a point query with one cell's list, independent of N at a fixed
/// zone density (measured: docs/design_notes.md, "Mesh world broadphase").

#include <cstdint>
#include <vector>

#include "ezlift/geometry/planar_grid.h"

namespace ezlift::meshes::detail {

/// An axis-aligned planar box [x0, x1] × [y0, y1] (LU), closed.
using geometry::PlanarBox;

/// Immutable after construction; query() is const and thread-safe.
class FootprintGrid {
 public:
  FootprintGrid() = default;
  /// Box i is item i. Precondition: finite boxes with x0 ≤ x1, y0 ≤ y1.
  explicit FootprintGrid(std::vector<PlanarBox> boxes);

  /// Calls visit(i) once for every box i overlapping the closed query box, in increasing i,
  /// until visit returns false. A query box with NaN visits nothing. `visit` may not call
  /// query() on the same thread (the candidate buffer is per thread).
  template <typename Visit>
  void query(double qx0, double qy0, double qx1, double qy1, Visit&& visit) const {
    if (boxes_.empty() || !(qx0 <= qx1 && qy0 <= qy1)) return;
    const PlanarBox q{qx0, qy0, qx1, qy1};
    const geometry::PlanarCellRange r = grid_.cellsOf(q);
    if (r.single()) {  // the common case: one cell, its list is already in order
      const std::size_t c = grid_.cellIndex(r.ix0, r.iy0);
      for (const std::uint32_t* it = cells_.begin(c); it != cells_.end(c); ++it) {
        if (boxes_[*it].overlaps(q) && !visit(static_cast<int>(*it))) return;
      }
      return;
    }
    std::vector<std::uint32_t>& found = scratch();
    found.clear();
    grid_.forEachCell(r, [&](std::size_t c) { found.insert(found.end(), cells_.begin(c), cells_.end(c)); });
    sortUnique(found);
    for (const std::uint32_t i : found) {
      if (boxes_[i].overlaps(q) && !visit(static_cast<int>(i))) return;
    }
  }

  std::size_t size() const { return boxes_.size(); }

 private:
  static std::vector<std::uint32_t>& scratch();
  static void sortUnique(std::vector<std::uint32_t>& v);

  std::vector<PlanarBox> boxes_;
  geometry::PlanarGridLayout grid_;  // over the union of the boxes (clamped: see planar_grid.h)
  geometry::PlanarCellLists<std::uint32_t> cells_;  // box indices, increasing in every cell
};

}  // namespace ezlift::meshes::detail
