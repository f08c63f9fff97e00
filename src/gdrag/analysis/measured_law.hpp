#pragma once
// A drag law that gdrag measured over a range of gravities, read from the summary.json of
// `gdrag summarize` (a campaign's table), and its value at a gravity between the measured ones:
// gdrag's own DEM result for one bed, not the paper's law.
//   microgravity group:  C'_gd = C_gd (k = 0, C∞ = its mean C_gd), κ = 0;
//   group with gravity:  its fit C'_gd = k/v0 + C∞, and κ = the mean of its runs' fitted κ.
// Between two measured gravities k, C∞ and κ are interpolated linearly in g̃; outside the
// measured range nothing is extrapolated.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gdrag::analysis {

struct MeasuredPoint {
  double g_tilde = 0.0, bulk_density = 0.0;  // kg/m³ at launch
  double k = 0.0, c_inf = 0.0;               // C'_gd = k/v0 + C∞
  double kappa = 0.0;                        // N/m
  std::size_t runs = 0;
};

struct MeasuredLaw {
  std::filesystem::path source;
  std::string bed;                    // the runs' material label
  std::vector<MeasuredPoint> points;  // by g̃
  std::vector<std::string> unfitted;  // gravity groups left out: no k/v0 + C∞ fit (< 3 runs)
};

// The bed's points of a summary.json; `bed` may be empty when the table holds one bed only.
// Fails, naming the file, when it is not a summary or the bed is absent or ambiguous; a gravity
// group without a k/v0 + C∞ fit (fewer than three runs) is left out and listed in `unfitted`.
MeasuredLaw read_measured_law(const std::filesystem::path& summary_json, const std::string& bed);

struct InterpolatedLaw {
  double k = 0.0, c_inf = 0.0, kappa = 0.0;
  double bulk_density = 0.0;  // of the bed the law was measured on, interpolated likewise
  std::string description;    // where the numbers come from, for the user
};

// The law at g̃; fails outside the measured range.
InterpolatedLaw interpolate_measured_law(const MeasuredLaw& law, double g_tilde);

}  // namespace gdrag::analysis
