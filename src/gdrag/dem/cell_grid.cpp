#include "gdrag/dem/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace gdrag::dem {

CellGrid::Cell CellGrid::cell_of(const Vec3& x) const {
  const double inv = 1.0 / cell_size_;
  Cell c;
  for (int a = 0; a < 2; ++a) {
    const int axis = axes_[a];
    c[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>((x[axis] - origin_[axis]) * inv), 0,
                                    count_[a] - 1);
  }
  c[2] = std::clamp<std::int64_t>(plane_of(x) - first_plane_, 0, count_[2] - 1);
  return c;
}

std::int64_t CellGrid::plane_of(const Vec3& x) const {
  const int axis = axes_[2];
  return std::clamp<std::int64_t>(
      static_cast<std::int64_t>((x[axis] - origin_[axis]) * (1.0 / cell_size_)), 0, planes_ - 1);
}

std::vector<std::uint32_t> CellGrid::bin(const std::vector<Vec3>& position, std::uint32_t grains,
                                         double largest_grain_radius, double skin) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::uint32_t k = 0; k < grains; ++k) {
    lo = lo.cwiseMin(position[k]);
    hi = hi.cwiseMax(position[k]);
  }
  shape(lo, hi, grains, largest_grain_radius, skin);
  return bin_shaped(position, grains);
}

void CellGrid::shape(const Vec3& box_lo, const Vec3& box_hi, std::uint64_t grain_total,
                     double largest_grain_radius, double skin) {
  const Vec3 lo = grain_total == 0 ? Vec3::Zero() : box_lo;
  const Vec3 hi = grain_total == 0 ? Vec3::Zero() : box_hi;
  // A cell holds any grain pair within reach: the largest grain diameter plus the skin. In a
  // dilute state the box can be huge; the cells then grow so that there are at most ~2 per grain.
  cell_size_ = 2 * largest_grain_radius + skin;
  const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(1e-12));
  const double max_cells = 2.0 * static_cast<double>(grain_total) + 64.0;
  const double cells = (extent / cell_size_).array().floor().matrix().cwiseMax(Vec3::Zero()).prod();
  if (cells > max_cells) cell_size_ *= std::cbrt(cells / max_cells) * 1.01;
  origin_ = lo;
  std::int64_t count[3];
  for (int a = 0; a < 3; ++a) count[a] = static_cast<std::int64_t>(extent[a] / cell_size_) + 1;
  // The axis with most cells varies slowest. A pair then reaches at most one layer of the other
  // two axes ahead in the order, and a layer's grains are what the pair loop must keep in cache
  // (in the paper's cylinder, 0.31 m wide and 0.2 m deep, the layer is two thirds of a
  // horizontal one). Ties keep z slowest. Split over processes, the slabs are cut across it.
  int slowest = 2;
  for (int a : {1, 0})
    if (count[a] > count[slowest]) slowest = a;
  axes_ = slowest == 2   ? std::array{0, 1, 2}
          : slowest == 1 ? std::array{0, 2, 1}
                         : std::array{1, 2, 0};
  for (int a = 0; a < 3; ++a) count_[a] = count[axes_[a]];
  planes_ = count_[2];
  first_plane_ = 0;
}

void CellGrid::keep_planes(std::int64_t first, std::int64_t end) {
  first_plane_ = first;
  count_[2] = std::max<std::int64_t>(end - first, 1);
}

std::vector<std::uint32_t> CellGrid::bin_shaped(const std::vector<Vec3>& position,
                                                std::uint32_t grains) {
  const std::int64_t cell_count = count_[0] * count_[1] * count_[2];
  std::vector<std::uint32_t> cell_of_grain(grains);
  for (std::uint32_t k = 0; k < grains; ++k)
    cell_of_grain[k] = static_cast<std::uint32_t>(index(cell_of(position[k])));
  // Counting sort by cell: stable, so the order is reproducible.
  cell_start_.assign(cell_count + 1, 0);
  for (std::uint32_t k = 0; k < grains; ++k) ++cell_start_[cell_of_grain[k] + 1];
  for (std::int64_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  std::vector<std::uint32_t> order(position.size());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t k = 0; k < grains; ++k) order[fill[cell_of_grain[k]]++] = k;
  for (std::uint32_t k = grains; k < position.size(); ++k) order[k] = k;
  return order;
}

std::vector<std::uint32_t> CellGrid::grains_per_cell(std::int64_t first, std::int64_t end) const {
  const std::int64_t layer = count_[0] * count_[1];
  std::vector<std::uint32_t> counts;
  for (std::int64_t c = (first - first_plane_) * layer; c < (end - first_plane_) * layer; ++c)
    counts.push_back(cell_start_[c + 1] - cell_start_[c]);
  return counts;
}

CellGrid CellGrid::whole(const std::vector<std::uint32_t>& grains_per_cell) const {
  CellGrid grid = *this;
  grid.first_plane_ = 0;
  grid.count_[2] = planes_;
  grid.cell_start_.assign(grains_per_cell.size() + 1, 0);
  for (std::size_t c = 0; c < grains_per_cell.size(); ++c)
    grid.cell_start_[c + 1] = grid.cell_start_[c] + grains_per_cell[c];
  grid.order_.resize(grid.cell_start_.back());
  std::iota(grid.order_.begin(), grid.order_.end(), 0u);
  return grid;
}

CellGrid CellGrid::planes_between(std::int64_t first, std::int64_t end) const {
  CellGrid grid = *this;
  grid.keep_planes(first, end);
  const std::int64_t layer = count_[0] * count_[1];
  const std::int64_t from = (first - first_plane_) * layer;
  const std::int64_t cells = first < end ? (end - first) * layer : layer;
  grid.cell_start_.assign(cells + 1, 0);
  if (first < end) {
    const std::uint32_t base = cell_start_[from];
    for (std::int64_t c = 0; c <= cells; ++c) grid.cell_start_[c] = cell_start_[from + c] - base;
  }
  grid.order_.resize(grid.cell_start_.back());
  std::iota(grid.order_.begin(), grid.order_.end(), 0u);
  return grid;
}

void CellGrid::save(ByteWriter& out) const {
  out.value(origin_);
  out.value(cell_size_);
  out.value(axes_);
  for (std::int64_t n : count_) out.value(n);
  out.vector(cell_start_);
  out.vector(order_);
}

void CellGrid::load(ByteReader& in, std::uint32_t layout_version, std::uint32_t grains) {
  auto require = [&](bool ok) {
    if (!ok) fail("{} is inconsistent (cell grid)", in.subject());
  };
  origin_ = in.value<Vec3>();
  cell_size_ = in.value<double>();
  axes_ = layout_version >= 4 ? in.value<std::array<int, 3>>() : std::array{0, 1, 2};
  std::array<int, 3> axes = axes_;
  std::sort(axes.begin(), axes.end());
  require(axes == std::array{0, 1, 2});
  for (std::int64_t& n : count_) n = in.value<std::int64_t>();
  planes_ = count_[2];
  first_plane_ = 0;
  const std::uint64_t most = std::uint64_t{1} << 34;
  cell_start_ = in.vector<std::uint32_t>(most);
  order_ = in.vector<std::uint32_t>(most);
  // Not built yet (an engine saved before its first step): the default grid, nothing binned.
  if (cell_start_.empty() && order_.empty() && count_ == std::array<std::int64_t, 3>{1, 1, 1})
    return;
  require(count_[0] > 0 && count_[1] > 0 && count_[2] > 0 && count_[0] < (1 << 21) &&
          count_[1] < (1 << 21) && count_[2] < (1 << 21) &&
          cell_start_.size() == static_cast<std::size_t>(count_[0] * count_[1] * count_[2] + 1));
  require(order_.size() == grains);
  for (std::uint32_t c : cell_start_) require(c <= grains);
  for (std::uint32_t g : order_) require(g < grains);
}

}  // namespace gdrag::dem
