#pragma once
// Small helpers on uniformly sampled signals, shared by the clock, the phase detector, the
// strapdown and the alignment.
#include <cstddef>
#include <vector>

#include "gdrag/core/vec.hpp"

namespace gdrag::imu {

struct MeanAndSpread {
  double mean = 0.0;
  double standard_deviation = 0.0;
};

// Over values[begin, end); end > begin.
MeanAndSpread mean_and_spread(const std::vector<double>& values, std::size_t begin,
                              std::size_t end);
Vec3 mean_vector(const std::vector<Vec3>& values, std::size_t begin, std::size_t end);

// Centred moving average over 2 * half_width + 1 samples (shorter at the ends).
std::vector<double> moving_average(const std::vector<double>& values, std::size_t half_width);
// Centred running median over 2 * half_width + 1 samples (shorter at the ends).
std::vector<double> running_median(const std::vector<double>& values, std::size_t half_width);

std::vector<double> norms(const std::vector<Vec3>& values);

// Linear interpolation of samples (times increasing) at `time`, clamped to the ends.
double interpolate(const std::vector<double>& times, const std::vector<double>& values,
                   double time);
Vec3 interpolate(const std::vector<double>& times, const std::vector<Vec3>& values, double time);

// Central differences (one-sided at the ends) of samples spaced by `step`.
std::vector<Vec3> differentiate(const std::vector<Vec3>& values, double step);

// The offset of the parabola's vertex through (-1, left), (0, centre), (1, right), in [-1, 1].
double parabolic_peak_offset(double left, double centre, double right);

}  // namespace gdrag::imu
