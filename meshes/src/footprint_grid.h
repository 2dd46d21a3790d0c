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

namespace ezlift::meshes::detail {

/// An axis-aligned planar box [x0, x1] × [y0, y1] (LU), closed.
struct PlanarBox {
  double x0, y0, x1, y1;
  bool overlaps(double qx0, double qy0, double qx1, double qy1) const {
    return qx0 <= x1 && qx1 >= x0 && qy0 <= y1 && qy1 >= y0;
  }
};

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
    const int i0 = cellX(qx0), i1 = cellX(qx1), j0 = cellY(qy0), j1 = cellY(qy1);
    if (i0 == i1 && j0 == j1) {  // the common case: one cell, its list is already in order
      const std::size_t c = static_cast<std::size_t>(j0) * nx_ + i0;
      for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
        const std::uint32_t i = items_[k];
        if (boxes_[i].overlaps(qx0, qy0, qx1, qy1) && !visit(static_cast<int>(i))) return;
      }
      return;
    }
    std::vector<std::uint32_t>& found = scratch();
    found.clear();
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const std::size_t c = static_cast<std::size_t>(j) * nx_ + i;
        found.insert(found.end(), items_.begin() + start_[c], items_.begin() + start_[c + 1]);
      }
    }
    sortUnique(found);
    for (const std::uint32_t i : found) {
      if (boxes_[i].overlaps(qx0, qy0, qx1, qy1) && !visit(static_cast<int>(i))) return;
    }
  }

  std::size_t size() const { return boxes_.size(); }

 private:
  int cellX(double x) const;
  int cellY(double y) const;
  static std::vector<std::uint32_t>& scratch();
  static void sortUnique(std::vector<std::uint32_t>& v);

  std::vector<PlanarBox> boxes_;
  double ox_ = 0, oy_ = 0, sx_ = 1, sy_ = 1;  // origin (LU) and cells per LU
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> start_, items_;  // CSR: cell c holds items_[start_[c] .. start_[c+1])
};

}  // namespace ezlift::meshes::detail
