#pragma once
// Points binned into cubic cells of a given size (at least the reach of a source), so that a
// query visits only the 3×3×3 cells around it. Points of an axisymmetric problem are binned as
// (ρ, 0, z): the y direction then has a single cell.
#include <cmath>
#include <cstddef>
#include <vector>

#include "gdrag/core/vec.hpp"

namespace gdrag::cg {

class CellList {
 public:
  CellList(const std::vector<Vec3>& points, double cell_size);

  // Calls visit(index) for every point in the cells next to (and at) x's cell; a superset of the
  // points within cell_size of x.
  template <class Visit>
  void for_each_near(const Vec3& x, Visit&& visit) const {
    long lo[3], hi[3];
    for (int c = 0; c < 3; ++c) {
      const long cell = static_cast<long>(std::floor((x[c] - lower_[c]) / cell_size_));
      lo[c] = std::max(cell - 1, 0L);
      hi[c] = std::min(cell + 1, counts_[c] - 1);
      if (lo[c] > hi[c]) return;
    }
    for (long k = lo[2]; k <= hi[2]; ++k)
      for (long j = lo[1]; j <= hi[1]; ++j) {
        const long row = counts_[0] * (j + counts_[1] * k);
        for (std::size_t n = starts_[row + lo[0]]; n < starts_[row + hi[0] + 1]; ++n)
          visit(order_[n]);
      }
  }

 private:
  Vec3 lower_ = Vec3::Zero();
  double cell_size_;
  long counts_[3] = {1, 1, 1};
  std::vector<std::size_t>
      starts_;  // CSR: the points of cell c are order_[starts_[c] .. starts_[c+1])
  std::vector<std::size_t> order_;
};

}  // namespace gdrag::cg
