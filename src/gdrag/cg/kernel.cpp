#include "gdrag/cg/kernel.hpp"

#include <cmath>
#include <numbers>

#include "gdrag/core/error.hpp"

namespace gdrag::cg {
namespace {
constexpr double kCutoffInWidths = 3.0;
}

double GaussianKernel::kept_fraction() {
  // Probability that a 3D standard normal vector is shorter than k: erf(k/√2) − k √(2/π) e^(−k²/2).
  const double k = kCutoffInWidths;
  return std::erf(k / std::numbers::sqrt2) -
         k * std::sqrt(2.0 / std::numbers::pi) * std::exp(-0.5 * k * k);
}

GaussianKernel::GaussianKernel(double width)
    : width_(width),
      cutoff_(kCutoffInWidths * width),
      cutoff2_(cutoff_ * cutoff_),
      inverse_two_width2_(0.5 / (width * width)) {
  if (!(width > 0.0) || !std::isfinite(width))
    fail("the kernel width must be positive, got {}", width);
  prefactor_ = 1.0 / (std::pow(2.0 * std::numbers::pi * width * width, 1.5) * kept_fraction());
}

double GaussianKernel::line_average(const Vec3& x, const Vec3& a, const Vec3& b) const {
  const Vec3 branch = b - a;
  const Vec3 offset = x - a;
  const double length = branch.norm();
  if (length < 1e-9 * width_) return value(offset.squaredNorm());
  // Along the line u ∈ [0, L] the squared distance is p² + (u − t)²; the cut keeps
  // |u − t| < h = √(c² − p²).
  const double t = offset.dot(branch) / length;
  const double perpendicular2 = std::max(0.0, offset.squaredNorm() - t * t);
  if (perpendicular2 >= cutoff2_) return 0.0;
  const double half_chord = std::sqrt(cutoff2_ - perpendicular2);
  const double lower = std::max(0.0, t - half_chord);
  const double upper = std::min(length, t + half_chord);
  if (upper <= lower) return 0.0;
  const double scale = std::numbers::sqrt2 * width_;
  const double along = width_ * std::sqrt(0.5 * std::numbers::pi) *
                       (std::erf((upper - t) / scale) - std::erf((lower - t) / scale));
  return prefactor_ * std::exp(-perpendicular2 * inverse_two_width2_) * along / length;
}

}  // namespace gdrag::cg
