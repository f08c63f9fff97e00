#pragma once
// The cell grid over the grains, from which every neighbor list is built. Cells are as wide as
// the largest grain's diameter plus the skin, so that a grain's partners within reach lie in
// its own cell and the 26 around it. The grains are binned at each rebuild by a stable counting
// sort (reproducible), and the axis with most cells varies slowest (see bin()).
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "gdrag/core/bytes.hpp"
#include "gdrag/core/vec.hpp"

namespace gdrag::dem {

class CellGrid {
 public:
  // A cell's position along the grid's axes, fastest-varying first.
  using Cell = std::array<std::int64_t, 3>;

  // Bins the grains, positions [0, grains); returns the order of all `particles` by cell: the
  // grains by cell (in their index order within a cell), then the others in place.
  std::vector<std::uint32_t> bin(const std::vector<Vec3>& position, std::uint32_t grains,
                                 double largest_grain_radius, double skin);
  // bin() in its two halves, for grains spread over processes: the grid over the box [lo, hi]
  // of all `grain_total` grains, then the binning of the ones here.
  void shape(const Vec3& lo, const Vec3& hi, std::uint64_t grain_total, double largest_grain_radius,
             double skin);
  std::vector<std::uint32_t> bin_shaped(const std::vector<Vec3>& position, std::uint32_t grains);
  // From the next bin_shaped() on, the grid holds the planes [first, end) of its slowest axis
  // only (a process's slab and the planes beside it), each cell where the whole grid has it.
  void keep_planes(std::int64_t first, std::int64_t end);
  // Planes along the slowest axis of the whole grid, and the plane of a point in it.
  std::int64_t planes() const { return planes_; }
  std::int64_t plane_of(const Vec3& x) const;
  std::int64_t first_plane() const { return first_plane_; }
  // The first grain binned in a plane of the whole grid or after it (the grains are sorted): 0
  // before the planes held here, all of them past them.
  std::uint32_t first_grain_of_plane(std::int64_t plane) const {
    const std::int64_t z = std::clamp<std::int64_t>(plane - first_plane_, 0, count_[2]);
    return z == count_[2] ? cell_start_.back() : cell_start_[z * count_[0] * count_[1]];
  }
  // Grains in each cell of the planes [first, end) held here (fastest axis first).
  std::vector<std::uint32_t> grains_per_cell(std::int64_t first, std::int64_t end) const;
  // The whole grid, sorted, from the grains in every cell of it: what one process holds.
  CellGrid whole(const std::vector<std::uint32_t>& grains_per_cell) const;
  // The planes [first, end) of this sorted grid, their grains renumbered from 0.
  CellGrid planes_between(std::int64_t first, std::int64_t end) const;
  // The order in which the cells hold the grains: bin()'s, or the identity once the grains
  // have been sorted by it.
  void set_order(std::vector<std::uint32_t> grain_order) { order_ = std::move(grain_order); }

  // The cell of a point (points outside the grid go to its outer cells).
  Cell cell_of(const Vec3& x) const;
  std::int64_t index(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return x + count_[0] * (y + count_[1] * z);
  }
  std::int64_t index(const Cell& c) const { return index(c[0], c[1], c[2]); }
  // Cell c holds the grains grain(m) for m in [start(c), start(c + 1)).
  std::uint32_t start(std::int64_t cell) const { return cell_start_[cell]; }
  std::uint32_t grain(std::uint32_t m) const { return order_[m]; }
  // Cells along the grid's axis a (0 fastest).
  std::int64_t count(int a) const { return count_[a]; }
  double cell_size() const { return cell_size_; }
  bool built() const { return !cell_start_.empty(); }  // false until the first bin()

  // visit(grain) for every grain binned in the cells that the box x ± reach touches (a box
  // beyond the grid's edge: its outer cells, which hold the grains beyond it).
  template <class Visit>
  void for_each_grain_near(const Vec3& x, double reach, Visit&& visit) const;

  void save(ByteWriter& out) const;
  // Reads what save() wrote (layout versions before 4 had z slowest and no axes); checks it
  // against the number of grains.
  void load(ByteReader& in, std::uint32_t layout_version, std::uint32_t grains);

 private:
  Vec3 origin_ = Vec3::Zero();
  double cell_size_ = 0.0;
  std::array<int, 3> axes_ = {0, 1, 2};            // the box's axis along each grid axis
  std::array<std::int64_t, 3> count_ = {1, 1, 1};  // held here (count_[2]: planes kept)
  std::int64_t planes_ = 1;                        // along the slowest axis, in the whole grid
  std::int64_t first_plane_ = 0;                   // the first plane held here
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> order_;
};

template <class Visit>
void CellGrid::for_each_grain_near(const Vec3& x, double reach, Visit&& visit) const {
  if (order_.empty()) return;
  const double inv = 1.0 / cell_size_;
  std::int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const int axis = axes_[a];
    // In the whole grid's cells, then those held here (planes along the slowest axis).
    const std::int64_t whole = a == 2 ? planes_ : count_[a];
    const std::int64_t shift = a == 2 ? first_plane_ : 0;
    lo[a] = static_cast<std::int64_t>(std::floor((x[axis] - reach - origin_[axis]) * inv));
    hi[a] = static_cast<std::int64_t>(std::floor((x[axis] + reach - origin_[axis]) * inv));
    if (hi[a] < 0 || lo[a] > whole - 1) {
      lo[a] = std::clamp<std::int64_t>(lo[a], 0, whole - 1);
      hi[a] = std::clamp<std::int64_t>(hi[a], 0, whole - 1);
    } else {
      lo[a] = std::max<std::int64_t>(lo[a], 0);
      hi[a] = std::min(hi[a], whole - 1);
    }
    lo[a] = std::max<std::int64_t>(lo[a] - shift, 0);
    hi[a] = std::min(hi[a] - shift, count_[a] - 1);
    if (lo[a] > hi[a]) return;  // beyond the planes held here
  }
  for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
      for (std::int64_t c = index(lo[0], y, z); c <= index(hi[0], y, z); ++c)
        for (std::uint32_t m = cell_start_[c]; m < cell_start_[c + 1]; ++m) visit(order_[m]);
}

}  // namespace gdrag::dem
