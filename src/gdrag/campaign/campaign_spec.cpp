#include "gdrag/campaign/campaign_spec.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "gdrag/core/error.hpp"
#include "gdrag/io/config.hpp"

namespace gdrag::campaign {
namespace {

// A value of a campaign's override table as the TOML text that --set takes.
std::string toml_text(const toml::node& node, const io::ConfigTable& table,
                      const std::string& key) {
  if (node.is_table())
    table.fail_at(key,
                  "a whole table cannot be set: quote dotted keys and set them one by one "
                  "(\"bed.count\" = 3)");
  if (const auto* text = node.as_string()) {  // a basic "string", easier to read in a shell
    std::string out = "\"";
    for (const char c : text->get()) {
      if (c == '"' || c == '\\')
        out += {'\\', c};
      else if (static_cast<unsigned char>(c) < 0x20)
        out += fmt::format("\\u{:04X}", static_cast<int>(c));
      else
        out += c;
    }
    return out + "\"";
  }
  if (const auto* number = node.as_floating_point()) {
    // The shortest text that reads back exactly (0.3, where toml++ writes 0.29999999999999999),
    // with a point or an exponent so that it stays a float ('n' covers inf and nan).
    std::string out = fmt::format("{}", number->get());
    if (out.find_first_of(".en") == std::string::npos) out += ".0";
    return out;
  }
  if (const auto* array = node.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < array->size(); ++i)
      out += (i == 0 ? "" : ", ") + toml_text(*array->get(i), table, key);
    return out + "]";
  }
  std::ostringstream out;
  node.visit([&](const auto& value) { out << value; });
  return out.str();
}

}  // namespace

std::vector<io::ConfigOverride> read_override_table(const io::ConfigTable* parent,
                                                    const std::string& key) {
  std::vector<io::ConfigOverride> out;
  if (parent == nullptr) return out;
  const toml::node* node = parent->node(key);
  if (node == nullptr) return out;
  const toml::table* table = node->as_table();
  if (table == nullptr)
    parent->fail_at(key, "expected a table of \"dotted.key\" = value overrides");
  const io::ConfigTable& reader = parent->table(key);
  for (const auto& [name, value] : *table) {
    const std::string dotted(name.str());
    (void)reader.node(dotted);  // marks it read
    try {
      out.push_back(io::make_override(dotted, toml_text(value, reader, dotted)));
    } catch (const UserError& error) {
      reader.fail_at(dotted, error.what());
    }
  }
  return out;
}

namespace {

void require_positive(const std::vector<double>& values, const io::ConfigTable& table,
                      const std::string& key, bool zero_allowed) {
  if (values.empty()) table.fail_at(key, "expected at least one value");
  for (double v : values)
    if (!(zero_allowed ? v >= 0.0 : v > 0.0))
      table.fail_at(key,
                    fmt::format("expected values {} 0, found {}", zero_allowed ? ">=" : ">", v));
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    table.fail_at(key, "a value is listed twice");
}

void read_gravity(const io::ConfigTable& sweep, CampaignSpec& spec) {
  spec.earth_gravity = sweep.number_or("earth_gravity", spec.earth_gravity);
  if (!(spec.earth_gravity > 0.0)) sweep.fail_at("earth_gravity", "expected a positive number");
  const bool tilde = sweep.has("g_tilde");
  if (tilde == sweep.has("gravity"))
    sweep.fail_at("g_tilde",
                  "give exactly one of g_tilde = [...] (in units of earth_gravity) or "
                  "gravity = [...] (m/s²)");
  const std::string key = tilde ? "g_tilde" : "gravity";
  spec.gravity = sweep.numbers(key);
  require_positive(spec.gravity, sweep, key, true);
  if (tilde)
    for (double& g : spec.gravity) g *= spec.earth_gravity;
}

void read_beds(const io::ConfigTable& root, CampaignSpec& spec) {
  std::set<std::string> names;
  for (const io::ConfigTable* bed : root.tables("beds")) {
    BedVariant variant;
    variant.name = bed->string("name");
    if (variant.name.empty() ||
        variant.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789-.") != std::string::npos)
      bed->fail_at("name", "expected letters, digits, '-' and '.' only (it names folders)");
    if (!names.insert(variant.name).second)
      bed->fail_at("name", fmt::format("the bed '{}' is defined twice", variant.name));
    variant.material = bed->string_or("material", variant.name);
    variant.overrides = read_override_table(bed, "set");
    spec.beds.push_back(std::move(variant));
  }
  if (spec.beds.empty()) spec.beds.push_back({"bed", "", {}});  // the base config's own bed
}

}  // namespace

CampaignSpec parse_campaign(const std::string& text, const std::filesystem::path& file) {
  const io::ConfigDocument document = io::ConfigDocument::parse(text, file);
  const io::ConfigTable& root = document.root();
  CampaignSpec spec;
  spec.file = file;

  const io::ConfigTable& campaign = root.table("campaign");
  // Absolute, so that the folders' recorded settings do not depend on the working directory.
  spec.base_config = std::filesystem::weakly_canonical(
      std::filesystem::absolute(document.resolve(campaign.string("base"))));
  spec.out_dir = std::filesystem::weakly_canonical(
      std::filesystem::absolute(document.resolve(campaign.string("out"))));
  spec.jobs = static_cast<int>(campaign.integer_or("jobs", spec.jobs));
  spec.threads = static_cast<int>(campaign.integer_or("threads", spec.threads));
  if (spec.jobs < 1) campaign.fail_at("jobs", "expected a whole number >= 1");
  if (spec.threads < 0) campaign.fail_at("threads", "expected a whole number >= 0 (0: all cores)");

  const io::ConfigTable& sweep = root.table("sweep");
  spec.v0 = sweep.numbers("v0");
  require_positive(spec.v0, sweep, "v0", false);
  read_gravity(sweep, spec);

  if (const io::ConfigTable* keys = root.optional_table("keys")) {
    spec.v0_key = keys->string_or("v0", spec.v0_key);
    spec.gravity_key = keys->string_or("gravity", spec.gravity_key);
  }
  for (const std::string& key : {spec.v0_key, spec.gravity_key}) {
    try {
      (void)io::make_override(key, "0");
    } catch (const UserError& error) {
      root.fail_at("keys", error.what());
    }
  }
  spec.common_overrides = read_override_table(&root, "set");
  read_beds(root, spec);

  if (const io::ConfigTable* summary = root.optional_table("summary")) {
    spec.summary.restitution = summary->number_or("restitution", spec.summary.restitution);
    spec.summary.scaling.peak_reference_speed =
        summary->number_or("reference_speed", spec.summary.scaling.peak_reference_speed);
    spec.summary.analysis.stress_delay =
        summary->number_or("delay", spec.summary.analysis.stress_delay);
    spec.summary.figures = summary->boolean_or("figures", spec.summary.figures);
  }
  spec.summary.earth_gravity = spec.earth_gravity;
  root.reject_unknown_keys();
  return spec;
}

CampaignSpec read_campaign(const std::filesystem::path& file) {
  const io::ConfigDocument document = io::ConfigDocument::load(file);
  return parse_campaign(document.text(), file);
}

}  // namespace gdrag::campaign
