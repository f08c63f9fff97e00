#include "gdrag/imu/signal.hpp"

#include <algorithm>
#include <cmath>

namespace gdrag::imu {
namespace {

// Index of the first sample at or after `time` (at least 1, at most size - 1).
std::size_t bracket(const std::vector<double>& times, double time) {
  const auto it = std::lower_bound(times.begin(), times.end(), time);
  const auto index = static_cast<std::size_t>(it - times.begin());
  return std::clamp<std::size_t>(index, 1, times.size() - 1);
}

template <class T>
T interpolate_at(const std::vector<double>& times, const std::vector<T>& values, double time) {
  if (times.size() == 1 || time <= times.front()) return values.front();
  if (time >= times.back()) return values.back();
  const std::size_t i = bracket(times, time);
  const double w = (time - times[i - 1]) / (times[i] - times[i - 1]);
  return values[i - 1] * (1.0 - w) + values[i] * w;
}

}  // namespace

MeanAndSpread mean_and_spread(const std::vector<double>& values, std::size_t begin,
                              std::size_t end) {
  const double n = static_cast<double>(end - begin);
  double sum = 0.0;
  for (std::size_t i = begin; i < end; ++i) sum += values[i];
  const double mean = sum / n;
  double squares = 0.0;
  for (std::size_t i = begin; i < end; ++i) squares += (values[i] - mean) * (values[i] - mean);
  return {mean, n > 1 ? std::sqrt(squares / (n - 1)) : 0.0};
}

Vec3 mean_vector(const std::vector<Vec3>& values, std::size_t begin, std::size_t end) {
  Vec3 sum = Vec3::Zero();
  for (std::size_t i = begin; i < end; ++i) sum += values[i];
  return sum / static_cast<double>(end - begin);
}

std::vector<double> moving_average(const std::vector<double>& values, std::size_t half_width) {
  std::vector<double> prefix(values.size() + 1, 0.0);
  for (std::size_t i = 0; i < values.size(); ++i) prefix[i + 1] = prefix[i] + values[i];
  std::vector<double> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::size_t lo = i >= half_width ? i - half_width : 0;
    const std::size_t hi = std::min(values.size(), i + half_width + 1);
    out[i] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
  }
  return out;
}

std::vector<double> running_median(const std::vector<double>& values, std::size_t half_width) {
  std::vector<double> out(values.size());
  std::vector<double> window;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::size_t lo = i >= half_width ? i - half_width : 0;
    const std::size_t hi = std::min(values.size(), i + half_width + 1);
    window.assign(values.begin() + static_cast<std::ptrdiff_t>(lo),
                  values.begin() + static_cast<std::ptrdiff_t>(hi));
    auto middle = window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2);
    std::nth_element(window.begin(), middle, window.end());
    out[i] = *middle;
  }
  return out;
}

std::vector<double> norms(const std::vector<Vec3>& values) {
  std::vector<double> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) out[i] = values[i].norm();
  return out;
}

double interpolate(const std::vector<double>& times, const std::vector<double>& values,
                   double time) {
  return interpolate_at(times, values, time);
}

Vec3 interpolate(const std::vector<double>& times, const std::vector<Vec3>& values, double time) {
  return interpolate_at(times, values, time);
}

std::vector<Vec3> differentiate(const std::vector<Vec3>& values, double step) {
  const std::size_t n = values.size();
  std::vector<Vec3> out(n, Vec3::Zero());
  if (n < 2) return out;
  out.front() = (values[1] - values[0]) / step;
  out.back() = (values[n - 1] - values[n - 2]) / step;
  for (std::size_t i = 1; i + 1 < n; ++i) out[i] = (values[i + 1] - values[i - 1]) / (2.0 * step);
  return out;
}

double parabolic_peak_offset(double left, double centre, double right) {
  const double curvature = left - 2.0 * centre + right;
  if (curvature >= 0.0) return 0.0;  // not a maximum: keep the sample
  return std::clamp(0.5 * (left - right) / curvature, -1.0, 1.0);
}

}  // namespace gdrag::imu
