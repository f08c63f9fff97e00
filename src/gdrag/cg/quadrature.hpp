#pragma once
// Gauss–Legendre nodes and weights on [−1, 1] (Newton on the Legendre recurrence).
#include <cstddef>
#include <vector>

namespace gdrag::cg {

struct QuadratureRule {
  std::vector<double> nodes;
  std::vector<double> weights;
};

QuadratureRule gauss_legendre(std::size_t order);

}  // namespace gdrag::cg
