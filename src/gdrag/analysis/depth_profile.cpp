#include "gdrag/analysis/depth_profile.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "gdrag/analysis/statistics.hpp"

namespace gdrag::analysis {
namespace {

constexpr std::size_t kMinBinPoints = 5;
constexpr double kChiSquaredLimit = 4.0;
constexpr double kRelativeLimit = 0.15;

// γ and its error from the samples `members` of one bin.
std::pair<double, double> bin_gamma(const ProfileInput& in,
                                    const std::vector<std::size_t>& members) {
  std::vector<double> x, y;
  if (!in.drag_force.empty()) {
    for (std::size_t i : members) {
      x.push_back(in.speed[i] * in.speed[i]);
      y.push_back(in.drag_force[i] - in.kappa * in.depth[i]);
    }
    const Line line = fit_line_through_zero(x, y);
    return {line.slope, line.slope_err};
  }
  double mean_u = 0.0, mean_z = 0.0;
  for (std::size_t i : members) {
    x.push_back(in.depth[i]);
    y.push_back(in.speed[i] * in.speed[i]);
    mean_u += y.back() / static_cast<double>(members.size());
    mean_z += x.back() / static_cast<double>(members.size());
  }
  const Line line = fit_line(x, y);
  const double gamma =
      (in.mass * in.gravity - in.kappa * mean_z - 0.5 * in.mass * line.slope) / mean_u;
  return {gamma, 0.5 * in.mass * line.slope_err / mean_u};
}

}  // namespace

DepthProfile local_drag_profile(const ProfileInput& input, std::size_t bins) {
  DepthProfile profile;
  profile.method = input.drag_force.empty() ? "slope of v^2" : "force";
  if (input.depth.empty() || bins == 0) return profile;
  const auto [lo, hi] = std::minmax_element(input.depth.begin(), input.depth.end());
  const double width = (*hi - *lo) / static_cast<double>(bins);
  std::vector<std::vector<std::size_t>> members(bins);
  for (std::size_t i = 0; i < input.depth.size(); ++i) {
    const double position = width > 0.0 ? (input.depth[i] - *lo) / width : 0.0;
    members[std::min(bins - 1, static_cast<std::size_t>(position))].push_back(i);
  }
  double chi_squared = 0.0, largest_deviation = 0.0;
  for (std::size_t b = 0; b < bins; ++b) {
    if (members[b].size() < kMinBinPoints) continue;
    const auto [gamma, gamma_err] = bin_gamma(input, members[b]);
    ProfileBin bin{*lo + width * b, *lo + width * (b + 1), members[b].size(),
                   gamma / input.drag_scale, gamma_err / input.drag_scale};
    profile.bins.push_back(bin);
    const double deviation = bin.cgd - input.global_cgd;
    if (bin.cgd_err > 0.0) chi_squared += deviation * deviation / (bin.cgd_err * bin.cgd_err);
    largest_deviation = std::max(largest_deviation, std::abs(deviation));
  }
  if (profile.bins.size() < 3) return profile;
  profile.chi_squared_per_dof = chi_squared / static_cast<double>(profile.bins.size() - 1);
  if (profile.chi_squared_per_dof > kChiSquaredLimit &&
      largest_deviation > kRelativeLimit * std::abs(input.global_cgd)) {
    std::string values;
    for (const ProfileBin& bin : profile.bins)
      values += fmt::format("{}{:.2f}", values.empty() ? "" : ", ", bin.cgd);
    profile.curvature_warning = fmt::format(
        "the local C_gd changes with depth ({} from entry to end; fitted {:.2f}): the drag law "
        "with one γ does not describe the whole window, consider --depth-range",
        values, input.global_cgd);
  }
  return profile;
}

}  // namespace gdrag::analysis
