#pragma once
// What `gdrag run`, `gdrag prepare` and `gdrag bench` share: config loading with `--set`
// overrides, and running an impact config with its printed report.
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gdrag/io/config.hpp"
#include "gdrag/scenario/impact_run.hpp"

namespace gdrag::cli {

// Adds `--set KEY=VALUE` (repeatable): a TOML dotted key and a TOML value that replace the
// config's before it is read, e.g. `--set projectile.v0=1.5`.
void add_override_option(CLI::App& command, std::vector<std::string>& overrides);
io::ConfigDocument load_config(const std::string& file, const std::vector<std::string>& overrides);

scenario::ImpactRunOptions impact_options(const std::filesystem::path& out_dir, int threads,
                                          const std::string& from, bool quiet, bool resume = false);

enum class ImpactStages { all, bed_only };
// Runs an impact config (or only its bed preparation and relaxation) and prints the report.
void run_impact_and_report(const io::ConfigDocument& document,
                           const scenario::ImpactRunOptions& options, ImpactStages stages);

}  // namespace gdrag::cli
