#include "gdrag/analysis/scaling_laws.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace gdrag::analysis {
namespace {

// Labels that differ by less than this are the same condition.
double rounded(double value, double step) {
  return std::round(value / step) * step;
}

// A law against v0 needs three runs whose speeds span at least this ratio: the runs of one
// launch speed scatter by a few per cent in their fitted v0, and a line through that scatter
// is noise (a power law through 19 runs at 1.44–1.47 m/s came out as β = 26 ± 15).
constexpr double kSpeedSpan = 1.2;

bool spans_speeds(const std::vector<double>& v0) {
  if (v0.size() < 3) return false;
  const auto [slowest, fastest] = std::minmax_element(v0.begin(), v0.end());
  return *fastest >= kSpeedSpan * *slowest;
}

PeakLaw fit_peak_law(double g_tilde, const std::vector<double>& v0,
                     const std::vector<double>& peak_per_density, double reference_speed) {
  // ln(F_p/ρ_b) = ln w + β ln(v0/v_b): a power law as a line in log–log.
  std::vector<double> x, y;
  for (std::size_t i = 0; i < v0.size(); ++i) {
    x.push_back(std::log(v0[i] / reference_speed));
    y.push_back(std::log(peak_per_density[i]));
  }
  const Line line = fit_line(x, y);
  const double w = std::exp(line.intercept);
  return {g_tilde, line.slope, line.slope_err, w, w * line.intercept_err, x.size()};
}

}  // namespace

bool is_microgravity(double g_tilde, const ScalingOptions& options) {
  return g_tilde < options.microgravity_g_tilde;
}

ScalingLaws fit_scaling_laws(const std::vector<RunRecord>& runs, const ScalingOptions& options) {
  ScalingLaws laws;
  laws.peak_reference_speed = options.peak_reference_speed;
  std::map<std::pair<double, double>, std::vector<std::size_t>> members;
  std::map<double, std::vector<std::size_t>> by_gravity;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!runs[i].analysis) continue;
    const double g = rounded(runs[i].g_tilde, 1e-3);
    members[{g, rounded(runs[i].analysis->bulk_density, 0.1)}].push_back(i);
    by_gravity[g].push_back(i);
  }
  std::vector<double> ks, c_infs, k_errs, c_inf_errs;
  std::vector<double> energy, stress;
  for (const auto& [key, indices] : members) {
    DragGroup group{key.first, key.second, indices, {}, {}, {}, {}};
    std::vector<double> cgd, cgd_err, v0, inverse_v0, kappa, kappa_err, kappa_scaled;
    for (std::size_t i : indices) {
      const TrajectoryAnalysis& a = *runs[i].analysis;
      cgd.push_back(a.cgd);
      cgd_err.push_back(a.cgd_err);
      v0.push_back(a.fit.v0);
      inverse_v0.push_back(1.0 / a.fit.v0);
      if (a.fit.kappa_fitted && a.gravity > 0.0) {
        kappa.push_back(a.fit.kappa);
        kappa_err.push_back(a.fit.kappa_err);
        kappa_scaled.push_back(a.fit.kappa / (a.bulk_density * a.gravity * a.area));
      }
      if (!is_microgravity(key.first, options)) continue;
      energy.insert(energy.end(), a.stress.energy_density.begin(), a.stress.energy_density.end());
      stress.insert(stress.end(), a.stress.stress.begin(), a.stress.stress.end());
    }
    group.cgd = weighted_mean(cgd, cgd_err);
    if (!is_microgravity(key.first, options) && !kappa.empty()) {
      // Plain means: the fits' κ errors (a few mN/m) are far below their spread over v0.
      group.kappa = weighted_mean(kappa);
      group.kappa_scaled = weighted_mean(kappa_scaled);
    }
    if (!is_microgravity(key.first, options) && spans_speeds(v0)) {
      std::vector<double> weights;
      for (double e : cgd_err) weights.push_back(1.0 / (e * e));
      group.inverse_speed = fit_line(inverse_v0, cgd, weights);
      ks.push_back(group.inverse_speed->slope);
      k_errs.push_back(group.inverse_speed->slope_err);
      c_infs.push_back(group.inverse_speed->intercept);
      c_inf_errs.push_back(group.inverse_speed->intercept_err);
    }
    laws.groups.push_back(group);
  }
  if (!ks.empty()) {
    // The paper averages the fits; so do we, with the scatter between them or their errors.
    laws.k = weighted_mean(ks);
    laws.c_inf = weighted_mean(c_infs);
    if (ks.size() == 1) {
      laws.k->error = k_errs[0];
      laws.c_inf->error = c_inf_errs[0];
    }
  }
  laws.stress_points = stress.size();
  if (stress.size() >= 3) {
    laws.stress_through_zero = fit_line_through_zero(energy, stress);
    laws.stress_free = fit_line(energy, stress);
  }
  std::map<std::string, KappaLaw> kappa_by_bed;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!runs[i].analysis || is_microgravity(runs[i].g_tilde, options)) continue;
    const TrajectoryAnalysis& a = *runs[i].analysis;
    if (!a.fit.kappa_fitted) continue;
    KappaLaw& law = kappa_by_bed[runs[i].material];
    law.material = runs[i].material;
    law.g_tilde.push_back(runs[i].g_tilde);
    law.kappa.push_back(a.fit.kappa);
    law.kappa_err.push_back(a.fit.kappa_err);
  }
  for (auto& [material, law] : kappa_by_bed) {
    const std::set<double> gravities(law.g_tilde.begin(), law.g_tilde.end());
    if (gravities.size() < 2) continue;
    law.line = fit_line_through_zero(law.g_tilde, law.kappa);
    laws.kappa_laws.push_back(law);
  }
  for (const auto& [g, indices] : by_gravity) {
    std::vector<double> v0, peak;
    for (std::size_t i : indices) {
      const TrajectoryAnalysis& a = *runs[i].analysis;
      if (!(a.peak.force > 0.0)) continue;
      v0.push_back(a.fit.v0);
      peak.push_back(a.peak.force / a.bulk_density);
    }
    if (spans_speeds(v0))
      laws.peaks.push_back(fit_peak_law(g, v0, peak, options.peak_reference_speed));
  }
  return laws;
}

}  // namespace gdrag::analysis
