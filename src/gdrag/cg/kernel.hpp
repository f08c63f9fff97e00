#pragma once
// The coarse-graining kernel: a Gaussian of standard deviation `width` (w), cut at 3w and
// renormalised so that the cut kernel integrates to exactly 1 over space. (The paper's
// "w = r̄/2" is read as this standard deviation: φ(r) ∝ exp(−r²/(2w²)).)
#include <cmath>

#include "gdrag/core/vec.hpp"

namespace gdrag::cg {

class GaussianKernel {
 public:
  explicit GaussianKernel(double width);

  double width() const { return width_; }
  double cutoff() const { return cutoff_; }
  // The fraction of an uncut Gaussian's integral inside the cutoff (0.9707 for 3w).
  static double kept_fraction();

  // φ at squared distance `distance2` from the source (0 beyond the cutoff).
  double value(double distance2) const {
    return distance2 < cutoff2_ ? prefactor_ * std::exp(-distance2 * inverse_two_width2_) : 0.0;
  }
  // ψ = ∫₀¹ φ(x − a − s (b − a)) ds: the kernel averaged along the segment from a to b, in closed
  // form (erf), cut like φ so that ∫ψ d³x = 1.
  double line_average(const Vec3& x, const Vec3& a, const Vec3& b) const;

 private:
  double width_;
  double cutoff_;
  double cutoff2_;
  double inverse_two_width2_;
  double prefactor_;
};

}  // namespace gdrag::cg
