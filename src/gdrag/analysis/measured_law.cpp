#include "gdrag/analysis/measured_law.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "gdrag/analysis/scaling_laws.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/json_file.hpp"

namespace gdrag::analysis {
namespace {

const io::Json& member(const io::Json& object, const char* key, const std::string& where,
                       const std::filesystem::path& file) {
  if (!object.is_object() || !object.contains(key))
    fail("{}: not a `gdrag summarize` summary.json: {} has no '{}'", file.string(), where, key);
  return object[key];
}

double number(const io::Json& object, const char* key, const std::string& where,
              const std::filesystem::path& file) {
  const io::Json& value = member(object, key, where, file);
  if (!value.is_number() || !std::isfinite(value.get<double>()))
    fail("{}: {}.{} must be a finite number", file.string(), where, key);
  return value.get<double>();
}

std::string unfitted_note(const MeasuredLaw& law) {
  if (law.unfitted.empty()) return "";
  return fmt::format(" (left out for want of a k/v0 + C∞ fit, which needs 3 runs: {})",
                     fmt::join(law.unfitted, ", "));
}

}  // namespace

MeasuredLaw read_measured_law(const std::filesystem::path& file, const std::string& bed) {
  const io::Json summary = io::read_json(file);
  const io::Json& runs = member(summary, "runs", "the file", file);
  const io::Json& groups =
      member(member(summary, "laws", "the file", file), "cgd_groups", "laws", file);
  if (!runs.is_array() || !groups.is_array())
    fail("{}: 'runs' and 'laws.cgd_groups' must be arrays", file.string());
  std::map<std::string, const io::Json*> run_by_name;
  std::vector<std::string> beds;
  for (const io::Json& run : runs) {
    const std::string name = member(run, "run", "a run", file).get<std::string>();
    run_by_name[name] = &run;
    const std::string material = run.value("material", "");
    if (std::find(beds.begin(), beds.end(), material) == beds.end()) beds.push_back(material);
  }
  MeasuredLaw law;
  law.source = file;
  law.bed = bed;
  if (bed.empty()) {
    if (beds.size() != 1)
      fail("{} holds the beds {}: say which one with --bed", file.string(), fmt::join(beds, ", "));
    law.bed = beds.front();
  } else if (std::find(beds.begin(), beds.end(), bed) == beds.end()) {
    fail("{} has no runs of the bed '{}' (it holds {})", file.string(), bed, fmt::join(beds, ", "));
  }
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const io::Json& group = groups[i];
    const std::string where = fmt::format("laws.cgd_groups[{}]", i);
    const io::Json& names = member(group, "runs", where, file);
    std::vector<const io::Json*> members;
    for (const io::Json& name : names) {
      const auto it = run_by_name.find(name.get<std::string>());
      if (it == run_by_name.end())
        fail("{}: {} names the run '{}', which is not in 'runs'", file.string(), where,
             name.get<std::string>());
      if (it->second->value("material", "") == law.bed) members.push_back(it->second);
    }
    if (members.empty()) continue;
    MeasuredPoint p;
    p.g_tilde = number(group, "g_tilde", where, file);
    p.bulk_density = number(group, "bulk_density", where, file);
    p.runs = members.size();
    if (is_microgravity(p.g_tilde, ScalingOptions{})) {
      p.c_inf = number(member(group, "cgd", where, file), "mean", where + ".cgd", file);
    } else {
      const io::Json& fit = member(group, "inverse_speed_fit", where, file);
      if (fit.is_null()) {
        law.unfitted.push_back(fmt::format("g̃ = {} ({} runs)", p.g_tilde, p.runs));
        continue;
      }
      p.k = number(fit, "slope", where + ".inverse_speed_fit", file);
      p.c_inf = number(fit, "intercept", where + ".inverse_speed_fit", file);
      double kappa = 0.0;
      for (const io::Json* run : members)
        kappa += number(member(*run, "fit", "a run", file), "kappa", "a run's fit", file);
      p.kappa = kappa / static_cast<double>(members.size());
    }
    law.points.push_back(p);
  }
  if (law.points.empty())
    fail("{}: no fitted group of the bed '{}'{}", file.string(), law.bed, unfitted_note(law));
  std::sort(law.points.begin(), law.points.end(),
            [](const MeasuredPoint& a, const MeasuredPoint& b) { return a.g_tilde < b.g_tilde; });
  for (std::size_t i = 1; i < law.points.size(); ++i)
    if (law.points[i].g_tilde == law.points[i - 1].g_tilde)
      fail(
          "{}: the bed '{}' has two groups at g̃ = {} (two bulk densities): give a table of one "
          "bed per gravity",
          file.string(), law.bed, law.points[i].g_tilde);
  return law;
}

InterpolatedLaw interpolate_measured_law(const MeasuredLaw& law, double g_tilde) {
  const std::vector<MeasuredPoint>& p = law.points;
  const double lo = p.front().g_tilde, hi = p.back().g_tilde;
  // A microgravity group stands for every g̃ below the microgravity limit.
  const double lowest = is_microgravity(lo, ScalingOptions{}) ? 0.0 : lo;
  if (!(g_tilde >= lowest - 1e-12 && g_tilde <= hi + 1e-12))
    fail(
        "{}: the bed '{}' was measured at g̃ from {} to {}; g̃ = {:.4g} lies outside and gdrag "
        "does not extrapolate its measurements{}",
        law.source.string(), law.bed, lowest, hi, g_tilde, unfitted_note(law));
  std::size_t upper = 0;
  while (upper + 1 < p.size() && p[upper].g_tilde < g_tilde) ++upper;
  const std::size_t lower = upper > 0 && p[upper].g_tilde > g_tilde ? upper - 1 : upper;
  const double span = p[upper].g_tilde - p[lower].g_tilde;
  const double f = span > 0 ? (g_tilde - p[lower].g_tilde) / span : 0.0;
  auto mix = [&](double MeasuredPoint::*field) {
    return (1 - f) * p[lower].*field + f * p[upper].*field;
  };
  InterpolatedLaw out;
  out.k = mix(&MeasuredPoint::k);
  out.c_inf = mix(&MeasuredPoint::c_inf);
  out.kappa = mix(&MeasuredPoint::kappa);
  out.bulk_density = mix(&MeasuredPoint::bulk_density);
  out.description =
      lower == upper
          ? fmt::format("gdrag's measured law for {} at g̃ = {} ({})", law.bed, p[lower].g_tilde,
                        law.source.string())
          : fmt::format(
                "gdrag's measured law for {}, linear in g̃ between its runs at g̃ = {} and {} ({})",
                law.bed, p[lower].g_tilde, p[upper].g_tilde, law.source.string());
  return out;
}

}  // namespace gdrag::analysis
