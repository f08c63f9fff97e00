#include "gdrag/calibration/calibration_spec.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "gdrag/campaign/campaign_plan.hpp"
#include "gdrag/campaign/campaign_spec.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/config.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/scenario/impact_spec.hpp"

namespace gdrag::calibration {
namespace {

// Below this gravity the g = 0 law applies and no κ can be fitted (the analysis' own
// threshold, AnalysisOptions::microgravity: 0.01 g̃).
constexpr double kMicrogravity = 0.01 * 9.81;

Quantity parse_quantity(const io::ConfigTable& table) {
  const std::string name = table.string("quantity");
  for (const Quantity q : {Quantity::cgd, Quantity::kappa, Quantity::stress_slope, Quantity::depth})
    if (name == quantity_name(q)) return q;
  table.fail_at("quantity", fmt::format("expected \"cgd\", \"kappa\", \"stress_slope\" or "
                                        "\"depth\" (the deepest point), found \"{}\"",
                                        name));
}

// The base config as one run would read it: the common overrides, then `extra`. Throws the
// config's own UserError (naming the key) for what it refuses.
scenario::ImpactSpec read_base(const CalibrationSpec& spec,
                               const std::vector<io::ConfigOverride>& extra) {
  std::vector<io::ConfigOverride> changes = spec.common_overrides;
  changes.insert(changes.end(), extra.begin(), extra.end());
  const io::ConfigDocument document = io::ConfigDocument::load(spec.base_config, changes);
  scenario::ImpactSpec impact = scenario::read_impact_spec(document);
  document.root().reject_unknown_keys();
  if (!impact.projectile)
    fail("{}: base {}: an impact config with a [projectile] is needed", spec.file.string(),
         spec.base_config.string());
  return impact;
}

void read_parameters(const io::ConfigTable& root, CalibrationSpec& spec) {
  std::set<std::string> keys;
  const std::vector<const io::ConfigTable*> tables = root.tables("parameter");
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const io::ConfigTable& t = *tables[i];
    Parameter p;
    p.key = t.string("key");
    try {
      (void)io::make_override(p.key, "0");
    } catch (const UserError& error) {
      t.fail_at("key", error.what());
    }
    if (!keys.insert(p.key).second)
      t.fail_at("key", fmt::format("'{}' is calibrated twice", p.key));
    const std::vector<double> range = t.numbers("range");
    if (range.size() != 2) t.fail_at("range", "expected [low, high]");
    p.low = range[0];
    p.high = range[1];
    if (!(std::isfinite(p.low) && std::isfinite(p.high) && p.low < p.high))
      t.fail_at("range",
                fmt::format("the range [{}, {}] is empty: expected low < high", p.low, p.high));
    const bool impact_only = p.key.starts_with("projectile.") || p.key.starts_with("output.");
    p.shapes_bed = t.boolean_or("shapes_bed", !impact_only);
    spec.parameters.push_back(p);
  }
  if (spec.parameters.empty()) root.fail_at("parameter", "expected at least one [[parameter]]");
}

// A FIT.json's value and error of the quantity, and its launch speed and gravity.
void read_fit_target(const io::ConfigTable& t, const std::filesystem::path& file, Target& target,
                     bool has_v0, bool has_gravity) {
  io::Json fit;
  try {
    fit = io::read_json(file);
  } catch (const UserError& error) {
    t.fail_at("fit", error.what());
  }
  const auto number = [&](const io::Json& node, const char* key) {
    if (!node.is_object() || !node.contains(key) || !node.at(key).is_number())
      t.fail_at("fit", fmt::format("{} has no number '{}' (is it a FIT.json of gdrag fit?)",
                                   file.string(), key));
    return node.at(key).get<double>();
  };
  switch (target.quantity) {
    case Quantity::cgd:
      target.value = number(fit, "cgd");
      target.error = number(fit, "cgd_err");
      break;
    case Quantity::kappa:
      if (!fit.value("kappa_fitted", false))
        t.fail_at("fit", fmt::format("{} holds no fitted κ (a fit at g = 0?)", file.string()));
      target.value = number(fit, "kappa");
      target.error = number(fit, "kappa_err");
      break;
    case Quantity::stress_slope: {
      const io::Json stress = fit.value("stress", io::Json::object());
      const io::Json line = stress.value("through_zero", io::Json());
      target.value = number(line, "slope");
      target.error = number(line, "slope_err");
      break;
    }
    case Quantity::depth:
      target.value = number(fit.value("window", io::Json::object()), "depth_max");
      if (!t.has("error"))
        t.fail_at("fit", "a FIT.json gives the deepest point without an error: give error too");
      break;
  }
  if (!has_v0) target.v0 = number(fit, "v0");
  if (!has_gravity) target.gravity = number(fit.value("inputs", io::Json::object()), "gravity");
}

void read_targets(const io::ConfigTable& root, const io::ConfigDocument& document,
                  const scenario::ImpactSpec& base, CalibrationSpec& spec) {
  const std::vector<const io::ConfigTable*> tables = root.tables("target");
  for (const io::ConfigTable* table : tables) {
    const io::ConfigTable& t = *table;
    Target target;
    target.quantity = parse_quantity(t);
    target.v0 = t.number_or("v0", base.projectile->v0);
    target.gravity = t.number_or("gravity", base.simulation.engine.gravity.norm());
    if (const auto fit = t.optional_string("fit")) {
      if (t.has("value")) t.fail_at("value", "give value and error, or fit, not both");
      target.fit = document.resolve(*fit);
      read_fit_target(t, target.fit, target, t.has("v0"), t.has("gravity"));
      target.error = t.number_or("error", target.error);
    } else {
      target.value = t.number("value");
      target.error = t.number("error");
    }
    if (!(target.error > 0.0))
      t.fail_at("error", fmt::format("expected an error > 0, found {}", target.error));
    if (!(target.v0 > 0.0)) t.fail_at("v0", fmt::format("expected v0 > 0, found {}", target.v0));
    if (!(target.gravity >= 0.0))
      t.fail_at("gravity",
                fmt::format("expected a magnitude >= 0 (m/s²), found {}", target.gravity));
    if (target.quantity == Quantity::kappa && target.gravity < kMicrogravity)
      t.fail_at("quantity",
                fmt::format("κ cannot be measured at g = {} m/s²: below {} m/s² the drag law has "
                            "no depth term (give gravity)",
                            target.gravity, kMicrogravity));
    target.name = fmt::format("{} at v0 = {} m/s, g = {} m/s²", quantity_name(target.quantity),
                              target.v0, target.gravity);
    target.column =
        fmt::format("{}_v{}_g{}", quantity_name(target.quantity), target.v0, target.gravity);
    spec.targets.push_back(target);
  }
  if (spec.targets.empty()) root.fail_at("target", "expected at least one [[target]]");
}

}  // namespace

const char* quantity_name(Quantity quantity) {
  switch (quantity) {
    case Quantity::cgd:
      return "cgd";
    case Quantity::kappa:
      return "kappa";
    case Quantity::stress_slope:
      return "stress_slope";
    case Quantity::depth:
      return "depth";
  }
  return "?";
}

std::vector<std::pair<double, double>> impacts_per_set(const CalibrationSpec& spec) {
  std::vector<std::pair<double, double>> impacts;
  for (const Target& t : spec.targets) impacts.emplace_back(t.v0, t.gravity);
  std::sort(impacts.begin(), impacts.end());
  impacts.erase(std::unique(impacts.begin(), impacts.end()), impacts.end());
  return impacts;
}

CalibrationSpec parse_calibration(const std::string& text, const std::filesystem::path& file) {
  const io::ConfigDocument document = io::ConfigDocument::parse(text, file);
  const io::ConfigTable& root = document.root();
  CalibrationSpec spec;
  spec.file = file;
  spec.base_config = std::filesystem::weakly_canonical(
      std::filesystem::absolute(document.resolve(root.string("base"))));
  if (!std::filesystem::is_regular_file(spec.base_config))
    root.fail_at("base",
                 fmt::format("the impact config {} does not exist", spec.base_config.string()));
  spec.runs = static_cast<int>(root.integer("runs"));
  spec.jobs = static_cast<int>(root.integer_or("jobs", spec.jobs));
  spec.threads = static_cast<int>(root.integer_or("threads", spec.threads));
  spec.earth_gravity = root.number_or("earth_gravity", spec.earth_gravity);
  if (spec.jobs < 1) root.fail_at("jobs", "expected a whole number >= 1");
  if (spec.threads < 0) root.fail_at("threads", "expected a whole number >= 0 (0: all cores)");
  if (!(spec.earth_gravity > 0.0)) root.fail_at("earth_gravity", "expected a positive number");
  spec.common_overrides = campaign::read_override_table(&root, "set");
  read_parameters(root, spec);

  // The base as every run reads it, with each parameter at both ends of its range.
  for (const Parameter& p : spec.parameters)
    for (const double value : {p.low, p.high}) {
      try {
        (void)read_base(spec, {io::make_override(p.key, campaign::toml_float(value))});
      } catch (const UserError& error) {
        fail("{}: [[parameter]] {} = {}: {}", file.string(), p.key, value, error.what());
      }
    }
  const scenario::ImpactSpec base = read_base(spec, {});
  read_targets(root, document, base, spec);

  const int per_set = static_cast<int>(impacts_per_set(spec).size());
  if (spec.runs < per_set)
    root.fail_at("runs", fmt::format("a budget of {} impacts is less than one parameter set "
                                     "needs ({}: one per launch speed and gravity of the targets)",
                                     spec.runs, per_set));
  const int dims = static_cast<int>(spec.parameters.size());
  spec.initial_sets = static_cast<int>(root.integer_or("initial_sets", std::max(3, dims + 2)));
  if (spec.initial_sets < 1) root.fail_at("initial_sets", "expected a whole number >= 1");
  root.reject_unknown_keys();
  return spec;
}

CalibrationSpec read_calibration(const std::filesystem::path& file) {
  const io::ConfigDocument document = io::ConfigDocument::load(file);
  return parse_calibration(document.text(), file);
}

}  // namespace gdrag::calibration
