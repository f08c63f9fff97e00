#include "gdrag/cg/cell_list.hpp"

namespace gdrag::cg {

CellList::CellList(const std::vector<Vec3>& points, double cell_size) : cell_size_(cell_size) {
  Vec3 upper = Vec3::Zero();
  if (!points.empty()) {
    lower_ = points.front();
    upper = points.front();
    for (const Vec3& p : points) {
      lower_ = lower_.cwiseMin(p);
      upper = upper.cwiseMax(p);
    }
  }
  for (int c = 0; c < 3; ++c)
    counts_[c] = static_cast<long>(std::floor((upper[c] - lower_[c]) / cell_size_)) + 1;
  const auto cell_of = [&](const Vec3& p) {
    long flat = 0;
    for (int c = 2; c >= 0; --c) {
      const long cell =
          std::min(static_cast<long>(std::floor((p[c] - lower_[c]) / cell_size_)), counts_[c] - 1);
      flat = flat * counts_[c] + cell;
    }
    return static_cast<std::size_t>(flat);
  };
  // Counting sort by cell.
  starts_.assign(static_cast<std::size_t>(counts_[0] * counts_[1] * counts_[2]) + 1, 0);
  std::vector<std::size_t> cells(points.size());
  for (std::size_t n = 0; n < points.size(); ++n) ++starts_[(cells[n] = cell_of(points[n])) + 1];
  for (std::size_t c = 1; c < starts_.size(); ++c) starts_[c] += starts_[c - 1];
  order_.resize(points.size());
  std::vector<std::size_t> next(starts_.begin(), starts_.end() - 1);
  for (std::size_t n = 0; n < points.size(); ++n) order_[next[cells[n]]++] = n;
}

}  // namespace gdrag::cg
