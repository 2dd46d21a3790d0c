#pragma once
/// \file planar_grid.h
/// Internal building block, installed only because ezlift::meshes and ezlift::planner include
/// it (not a stable API): the one uniform grid over the (x, y) plane that ezlift's planar
/// broadphases share (the analytic checker's state index and motion checks, the mesh world's
/// footprint grid, PointInMesh's (y, ψ) triangle grid, the tree planners' neighbour grid).
///
/// PlanarGridLayout is the cell layout: an origin, a cell width and height, nx × ny cells. Every
/// coordinate maps to a cell *clamped into the grid*: anything left of or below the box lands in
/// the first column or row, anything beyond it in the last, NaN in the first. The map is monotone
/// non-decreasing in each coordinate, so the cells of a box's corners bound the cells of every
/// point of the box: an item registered in cellsOf(its box) is found from any point of that box,
/// and any query box that meets it (the caller still runs its exact test). Units are those of the
/// coordinates (LU for the plane, rad for ψ). PlanarCellLists<T> is the storage: per cell, a
/// contiguous list of payloads (CSR offsets + items) in the order they were added.
///
/// Both are immutable after construction and thread-safe to query; copying is cheap for the
/// layout. Dynamic sets (the planners' neighbour grid) keep their own per-cell containers and use
/// only the layout.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace ezlift::geometry {

/// A closed axis-aligned box [x0, x1] × [y0, y1].
struct PlanarBox {
  double x0 = 0;  ///< lower x
  double y0 = 0;  ///< lower y
  double x1 = 0;  ///< upper x
  double y1 = 0;  ///< upper y
  /// True if the closed boxes share a point (false if either has a NaN).
  bool overlaps(const PlanarBox& o) const { return o.x0 <= x1 && o.x1 >= x0 && o.y0 <= y1 && o.y1 >= y0; }
};

/// An inclusive range of cells: columns ix0 … ix1, rows iy0 … iy1 (ix0 ≤ ix1, iy0 ≤ iy1).
struct PlanarCellRange {
  int ix0 = 0;  ///< first column
  int iy0 = 0;  ///< first row
  int ix1 = 0;  ///< last column
  int iy1 = 0;  ///< last row
  /// True if the range is one cell.
  bool single() const { return ix0 == ix1 && iy0 == iy1; }
};

/// The cell layout of a uniform planar grid: origin, cell width and height, nx × ny cells, every
/// coordinate clamped into them (see the file's description).
class PlanarGridLayout {
 public:
  /// One cell holding the whole plane.
  PlanarGridLayout() = default;

  /// nx × ny equal cells tiling `bounds` exactly. An axis whose width is zero, not finite, or
  /// whose count is 1 gets one cell holding the whole axis. Precondition: nx, ny ≥ 1 (throws
  /// std::invalid_argument otherwise), bounds.x0 ≤ bounds.x1, bounds.y0 ≤ bounds.y1.
  static PlanarGridLayout withCounts(const PlanarBox& bounds, int nx, int ny) {
    if (nx < 1 || ny < 1) throw std::invalid_argument("PlanarGridLayout: cell counts must be >= 1");
    PlanarGridLayout g;
    g.bounds_ = bounds;
    setAxis(bounds.x0, bounds.x1 - bounds.x0, nx, g.sx_, g.nx_);
    setAxis(bounds.y0, bounds.y1 - bounds.y0, ny, g.sy_, g.ny_);
    return g;
  }

  /// Cells of about `cell` (width and height): clamp(⌈w / cell⌉, 1, max_cells_per_axis) per axis,
  /// stretched to tile `bounds` exactly (so a cell is at most `cell` wide unless the count was
  /// clamped). `cell` not positive or not finite: one cell. Preconditions as withCounts.
  static PlanarGridLayout fitted(const PlanarBox& bounds, double cell, int max_cells_per_axis) {
    return withCounts(bounds, countFor(bounds.x1 - bounds.x0, cell, max_cells_per_axis),
                      countFor(bounds.y1 - bounds.y0, cell, max_cells_per_axis));
  }

  /// Square cells of side exactly `cell` from (bounds.x0, bounds.y0), clamp(⌈w / cell⌉, 1,
  /// max_cells_per_axis) per axis; the last column and row also hold everything beyond (they
  /// reach past `bounds` when w is not a multiple of `cell`). `cell` not positive, or a bound or
  /// `cell` not finite: one cell. Preconditions as withCounts.
  static PlanarGridLayout square(const PlanarBox& bounds, double cell, int max_cells_per_axis) {
    PlanarGridLayout g;
    g.bounds_ = bounds;
    const double wx = bounds.x1 - bounds.x0, wy = bounds.y1 - bounds.y0;
    if (!(cell > 0.0 && std::isfinite(cell) && std::isfinite(wx) && std::isfinite(wy))) return g;
    g.nx_ = countFor(wx, cell, max_cells_per_axis);
    g.ny_ = countFor(wy, cell, max_cells_per_axis);
    g.sx_ = g.nx_ > 1 ? 1.0 / cell : 0.0;
    g.sy_ = g.ny_ > 1 ? 1.0 / cell : 0.0;
    return g;
  }

  /// Number of columns (≥ 1).
  int nx() const { return nx_; }
  /// Number of rows (≥ 1).
  int ny() const { return ny_; }
  /// nx · ny.
  std::size_t cellCount() const { return static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_); }
  /// The box the layout was made from (the union of its cells for withCounts and fitted).
  const PlanarBox& bounds() const { return bounds_; }
  /// Cell width (+∞ with one column).
  double cellWidth() const { return sx_ > 0.0 ? 1.0 / sx_ : std::numeric_limits<double>::infinity(); }
  /// Cell height (+∞ with one row).
  double cellHeight() const { return sy_ > 0.0 ? 1.0 / sy_ : std::numeric_limits<double>::infinity(); }

  /// Column of x in [0, nx − 1], clamped (NaN: 0); monotone non-decreasing in x.
  int cellX(double x) const { return index((x - bounds_.x0) * sx_, nx_); }
  /// Row of y in [0, ny − 1], clamped (NaN: 0); monotone non-decreasing in y.
  int cellY(double y) const { return index((y - bounds_.y0) * sy_, ny_); }
  /// Index of cell (ix, iy), row-major: iy·nx + ix. Precondition: 0 ≤ ix < nx, 0 ≤ iy < ny.
  std::size_t cellIndex(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix);
  }
  /// Index of the cell of the point (x, y).
  std::size_t cellOf(double x, double y) const { return cellIndex(cellX(x), cellY(y)); }
  /// cellOf(x, y) for a point known not to lie left of or below the origin, without the lower
  /// clamp (for hot paths that test bounds() first). Precondition: x ≥ bounds().x0,
  /// y ≥ bounds().y0 (so neither is NaN).
  std::size_t cellOfInBounds(double x, double y) const {
    return cellIndex(indexAbove((x - bounds_.x0) * sx_, nx_), indexAbove((y - bounds_.y0) * sy_, ny_));
  }

  /// The cells of the closed box b's corners: they hold the cell of every point of b (NaN
  /// corners map to cell 0; precondition b.x0 ≤ b.x1, b.y0 ≤ b.y1).
  PlanarCellRange cellsOf(const PlanarBox& b) const { return {cellX(b.x0), cellY(b.y0), cellX(b.x1), cellY(b.y1)}; }
  /// The cells of the closed disc of centre (cx, cy) and radius r ≥ 0: cellsOf(discBox(…)).
  PlanarCellRange cellsOfDisc(double cx, double cy, double r) const { return cellsOf(discBox(cx, cy, r)); }
  /// The box [cx − r, cx + r] × [cy − r, cy + r], one ulp beyond the rounded c ± r. (Rounding
  /// to nearest is monotone, so the rounded c ± r already bound every double coordinate of the
  /// exact disc; the extra ulp is margin for a caller whose own distance test rounds.)
  static PlanarBox discBox(double cx, double cy, double r) {
    const double outward = std::numeric_limits<double>::infinity();
    return {std::nextafter(cx - r, -outward), std::nextafter(cy - r, -outward), std::nextafter(cx + r, outward),
            std::nextafter(cy + r, outward)};
  }

  /// Calls f(cell index) for every cell of r, row by row, each row in increasing ix.
  template <typename F>
  void forEachCell(const PlanarCellRange& r, F&& f) const {
    for (int iy = r.iy0; iy <= r.iy1; ++iy) {
      for (int ix = r.ix0; ix <= r.ix1; ++ix) f(cellIndex(ix, iy));
    }
  }

 private:
  // t = (v − origin)·scale; t < n guards the conversion (t < n ≤ INT_MAX), t > 0 the lower side
  // and NaN.
  static int index(double t, int n) { return t > 0.0 ? (t < n ? static_cast<int>(t) : n - 1) : 0; }
  static int indexAbove(double t, int n) { return t < n ? static_cast<int>(t) : n - 1; }  // t ≥ 0
  static int countFor(double w, double cell, int max_cells) {
    if (!(w > 0.0 && cell > 0.0) || max_cells < 1) return 1;
    const double n = std::ceil(w / cell);  // +∞ or NaN when w/cell overflows or w is ∞
    return n < max_cells ? std::max(1, static_cast<int>(n)) : max_cells;
  }
  static void setAxis(double lo, double w, int n, double& scale, int& count) {
    if (n > 1 && w > 0.0 && std::isfinite(w) && std::isfinite(lo)) {
      count = n;
      scale = n / w;
    } else {
      count = 1;
      scale = 0.0;  // every t is 0 or NaN: cell 0
    }
  }

  PlanarBox bounds_{};  // (x0, y0) is the origin (the same loads as a caller's bounds test)
  double sx_ = 0, sy_ = 0;  // cells per unit (0: one cell on that axis)
  int nx_ = 1, ny_ = 1;
};

/// Per-cell lists of payloads T over a PlanarGridLayout, stored CSR-style: cell c holds
/// items()[offset(c) … offset(c + 1)), in the order they were added. At most 2³² − 1 items in
/// all (Builder::finish throws std::length_error beyond).
template <typename T>
class PlanarCellLists {
 public:
  /// One empty cell.
  PlanarCellLists() : start_(2, 0) {}

  /// Collects (cell, payload) pairs, then sorts them by cell (stably) into the lists.
  class Builder {
   public:
    /// Empty lists for the cells of `layout`.
    explicit Builder(const PlanarGridLayout& layout) : cells_(layout.cellCount()), count_(cells_ + 1, 0) {}
    /// Adds `item` to cell `cell` (precondition: cell < the layout's cellCount()).
    void add(std::size_t cell, const T& item) {
      pairs_.emplace_back(static_cast<std::uint32_t>(cell), item);
      ++count_[cell + 1];
    }
    /// Adds `item` to every cell of r.
    void add(const PlanarGridLayout& layout, const PlanarCellRange& r, const T& item) {
      layout.forEachCell(r, [&](std::size_t c) { add(c, item); });
    }
    /// The lists (each cell's items in the order added); the builder is spent.
    PlanarCellLists finish() && {
      if (pairs_.size() > std::numeric_limits<std::uint32_t>::max()) {
        throw std::length_error("PlanarCellLists: more than 2^32 - 1 items");
      }
      PlanarCellLists out;
      for (std::size_t c = 0; c < cells_; ++c) count_[c + 1] += count_[c];
      out.start_.assign(count_.begin(), count_.end());
      std::vector<std::uint32_t>& fill = count_;  // reused: next free slot of each cell
      out.items_.resize(pairs_.size());
      for (auto& [cell, item] : pairs_) out.items_[fill[cell]++] = std::move(item);
      return out;
    }

   private:
    std::size_t cells_;
    std::vector<std::uint32_t> count_;
    std::vector<std::pair<std::uint32_t, T>> pairs_;
  };

  /// Number of cells (that of the builder's layout; 1 for a default-constructed one).
  std::size_t cellCount() const { return start_.size() - 1; }
  /// First item of cell c (precondition c < cellCount()).
  const T* begin(std::size_t c) const { return items_.data() + start_[c]; }
  /// One past the last item of cell c (precondition c < cellCount()).
  const T* end(std::size_t c) const { return items_.data() + start_[c + 1]; }
  /// Position of cell c's first item in items() (precondition c ≤ cellCount()).
  std::uint32_t offset(std::size_t c) const { return start_[c]; }
  /// Every cell's items, cell after cell.
  const std::vector<T>& items() const { return items_; }

 private:
  std::vector<std::uint32_t> start_;  // cellCount() + 1 offsets
  std::vector<T> items_;
};

}  // namespace ezlift::geometry
