#include "gdrag/dem/split_study.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gdrag/dem/cell_grid.hpp"
#include "gdrag/dem/decomposition.hpp"

namespace gdrag::dem {

CellCounts count_cells(const std::vector<Vec3>& positions, double largest_grain_radius,
                       double skin) {
  CellGrid grid;
  grid.bin(positions, static_cast<std::uint32_t>(positions.size()), largest_grain_radius, skin);
  CellCounts counts;
  for (int a = 0; a < 3; ++a) counts.cells[a] = grid.count(a);
  counts.grains = grid.grains_per_cell(0, grid.planes());
  counts.total = positions.size();
  counts.cell_size = grid.cell_size();
  return counts;
}

const char* layout_name(SplitLayout layout) {
  switch (layout) {
    case SplitLayout::slabs:
      return "slabs";
    case SplitLayout::columns:
      return "columns";
    case SplitLayout::blocks:
      return "blocks";
  }
  return "?";
}

namespace {

using Box = std::array<std::array<std::int64_t, 2>, 3>;  // [lo, hi) along each grid axis

// Sums of grains over boxes of cells, from inclusive prefix sums.
class BoxSums {
 public:
  explicit BoxSums(const CellCounts& c)
      : n_(c.cells), sums_((n_[0] + 1) * (n_[1] + 1) * (n_[2] + 1), 0) {
    for (std::int64_t z = 0; z < n_[2]; ++z)
      for (std::int64_t y = 0; y < n_[1]; ++y)
        for (std::int64_t x = 0; x < n_[0]; ++x)
          at(x + 1, y + 1, z + 1) = c.grains[x + n_[0] * (y + n_[1] * z)] + at(x, y + 1, z + 1) +
                                    at(x + 1, y, z + 1) + at(x + 1, y + 1, z) - at(x, y, z + 1) -
                                    at(x, y + 1, z) - at(x + 1, y, z) + at(x, y, z);
  }
  std::uint64_t sum(const Box& b) const {
    const auto [x0, x1] = b[0];
    const auto [y0, y1] = b[1];
    const auto [z0, z1] = b[2];
    if (x0 >= x1 || y0 >= y1 || z0 >= z1) return 0;
    return at(x1, y1, z1) - at(x0, y1, z1) - at(x1, y0, z1) - at(x1, y1, z0) + at(x0, y0, z1) +
           at(x0, y1, z0) + at(x1, y0, z0) - at(x0, y0, z0);
  }
  // The grains of each layer across `axis` inside `box`.
  std::vector<std::uint64_t> layers(const Box& box, int axis) const {
    std::vector<std::uint64_t> out;
    for (std::int64_t l = 0; l < n_[axis]; ++l) {
      Box layer = box;
      layer[axis] = {l, l + 1};
      out.push_back(sum(layer));
    }
    return out;
  }
  const std::array<std::int64_t, 3>& cells() const { return n_; }

 private:
  std::array<std::int64_t, 3> n_;
  std::vector<std::uint64_t> sums_;
  std::uint64_t& at(std::int64_t x, std::int64_t y, std::int64_t z) {
    return sums_[x + (n_[0] + 1) * (y + (n_[1] + 1) * z)];
  }
  std::uint64_t at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return sums_[x + (n_[0] + 1) * (y + (n_[1] + 1) * z)];
  }
};

// The parts' boxes: the slowest axis cut into parts[2] by its layers' grains, each piece cut
// across the next axis by its own layers, then across the fastest.
std::vector<Box> cut_boxes(const BoxSums& sums, const std::array<int, 3>& parts) {
  std::vector<Box> boxes;
  Box whole;
  for (int a = 0; a < 3; ++a) whole[a] = {0, sums.cells()[a]};
  boxes.push_back(whole);
  for (int axis = 2; axis >= 0; --axis) {
    std::vector<Box> finer;
    for (const Box& box : boxes) {
      const std::vector<std::int64_t> first = cut_planes(sums.layers(box, axis), parts[axis]);
      for (int p = 0; p < parts[axis]; ++p) {
        Box piece = box;
        piece[axis] = {first[p], first[p + 1]};
        finer.push_back(piece);
      }
    }
    boxes = std::move(finer);
  }
  return boxes;
}

SplitStudy evaluate(const BoxSums& sums, SplitLayout layout, const std::array<int, 3>& parts) {
  const std::vector<Box> boxes = cut_boxes(sums, parts);
  const auto ranks = static_cast<int>(boxes.size());
  SplitStudy s;
  s.layout = layout;
  s.ranks = ranks;
  s.parts = parts;
  s.fewest_owned = std::numeric_limits<std::uint64_t>::max();
  std::vector<std::uint64_t> owned(ranks);
  std::vector<Box> reach(ranks);  // a part and the cell layer around it
  std::uint64_t total = 0;
  for (int r = 0; r < ranks; ++r) {
    owned[r] = sums.sum(boxes[r]);
    total += owned[r];
    for (int a = 0; a < 3; ++a)
      reach[r][a] = {std::max<std::int64_t>(boxes[r][a][0] - 1, 0),
                     std::min(boxes[r][a][1] + 1, sums.cells()[a])};
  }
  s.mean_owned = static_cast<double>(total) / ranks;
  auto overlaps = [](const Box& a, const Box& b) {
    for (int axis = 0; axis < 3; ++axis)
      if (a[axis][1] <= b[axis][0] || b[axis][1] <= a[axis][0]) return false;
    return true;
  };
  for (int r = 0; r < ranks; ++r) {
    s.most_owned = std::max(s.most_owned, owned[r]);
    s.fewest_owned = std::min(s.fewest_owned, owned[r]);
    if (owned[r] == 0) {  // an empty part holds nothing
      ++s.empty_ranks;
      continue;
    }
    const std::uint64_t ghosts = sums.sum(reach[r]) - owned[r];
    s.total_ghosts += ghosts;
    s.most_ghosts = std::max(s.most_ghosts, ghosts);
    s.most_ghosts_per_owned =
        std::max(s.most_ghosts_per_owned, static_cast<double>(ghosts) / owned[r]);
    s.most_work = std::max(s.most_work, owned[r] + kGhostWork * ghosts);
    int neighbors = 0;
    for (int q = 0; q < ranks; ++q)
      neighbors += q != r && owned[q] > 0 && overlaps(reach[r], boxes[q]);
    s.most_neighbors = std::max(s.most_neighbors, neighbors);
    s.most_bytes = std::max(s.most_bytes, kGhostBytes * ghosts);
  }
  return s;
}

// The split of `sums` over `ranks` with the fewest ghosts in all (see study_split()).
SplitStudy best_split(const BoxSums& sums, SplitLayout layout, int ranks) {
  std::vector<std::array<int, 3>> candidates;
  for (int p2 = 1; p2 <= ranks; ++p2) {
    if (ranks % p2 != 0) continue;
    if (layout == SplitLayout::slabs && p2 != ranks) continue;
    for (int p1 = 1; p1 <= ranks / p2; ++p1) {
      if ((ranks / p2) % p1 != 0) continue;
      const int p0 = ranks / p2 / p1;
      if (layout == SplitLayout::columns && p0 != 1) continue;
      candidates.push_back({p0, p1, p2});
    }
  }
  SplitStudy best;
  bool first = true;
  for (const std::array<int, 3>& parts : candidates) {
    const SplitStudy s = evaluate(sums, layout, parts);
    if (first || s.total_ghosts < best.total_ghosts ||
        (s.total_ghosts == best.total_ghosts && s.most_work < best.most_work))
      best = s;
    first = false;
  }
  return best;
}

}  // namespace

SplitStudy study_split(const CellCounts& counts, SplitLayout layout, int ranks) {
  return best_split(BoxSums(counts), layout, ranks);
}

std::vector<SplitStudy> study_splits(const CellCounts& counts, SplitLayout layout,
                                     const std::vector<int>& ranks) {
  const BoxSums sums(counts);
  std::vector<SplitStudy> studies;
  for (const int r : ranks) studies.push_back(best_split(sums, layout, r));
  return studies;
}

StepCost step_cost(const SplitStudy& split, const Network& network) {
  StepCost cost;
  cost.compute = split.most_work / network.rate_per_core;
  const double tree = split.ranks > 1 ? std::ceil(std::log2(split.ranks)) : 0.0;
  cost.communication = split.most_neighbors * network.latency +
                       split.most_bytes / network.bandwidth + 2 * tree * network.latency;
  return cost;
}

}  // namespace gdrag::dem
