#pragma once
// The campaign file: one base impact config, the sweep axes (v0 × gravity × bed) and where the
// results go. See docs/campaign.md for the format; every path in it is relative to its folder.
#include <filesystem>
#include <string>
#include <vector>

#include "gdrag/analysis/run_summary.hpp"
#include "gdrag/io/config.hpp"
#include "gdrag/io/config_override.hpp"

namespace gdrag::campaign {

// A named variant of the bed: overrides of the base config's [bed] / [[materials]] keys.
struct BedVariant {
  std::string name;
  std::string material;  // the label in run.json and the summary table (default: name)
  std::vector<io::ConfigOverride> overrides;
};

struct CampaignSpec {
  std::filesystem::path file;
  std::filesystem::path base_config;
  std::filesystem::path out_dir;
  std::vector<double> v0;       // m/s
  std::vector<double> gravity;  // m/s², magnitude
  double earth_gravity = 9.81;  // m/s² per g̃
  std::string v0_key = "projectile.v0";
  std::string gravity_key = "gravity.vector";        // receives [0, 0, −g]
  std::vector<io::ConfigOverride> common_overrides;  // [set]: every preparation and run
  std::vector<BedVariant> beds;
  int jobs = 1;
  int threads = 0;  // the whole thread budget; 0: all cores
  analysis::SummaryOptions summary;
};

// A table of "dotted.key" = value overrides (a campaign's [set], a bed's set = {...}) under
// `key` of `parent`, as --set takes them; empty when absent. `parent` may be null.
std::vector<io::ConfigOverride> read_override_table(const io::ConfigTable* parent,
                                                    const std::string& key);

CampaignSpec read_campaign(const std::filesystem::path& file);
CampaignSpec parse_campaign(const std::string& text, const std::filesystem::path& file);

}  // namespace gdrag::campaign
