#pragma once
// What the scenario tests share: small impact configs (support/small_impact.hpp) read into
// specs, and one shared bed that the slow settling makes once per test program.
#include <string>

#include "gdrag/io/config.hpp"
#include "gdrag/scenario/impact_run.hpp"
#include "gdrag/scenario/impact_spec.hpp"
#include "support/small_impact.hpp"
#include "support/test_support.hpp"

namespace gdrag::test {

inline scenario::ImpactSpec impact_spec_from(const std::string& toml) {
  const io::ConfigDocument document = io::ConfigDocument::parse(toml, "test.toml");
  scenario::ImpactSpec spec = scenario::read_impact_spec(document);
  document.root().reject_unknown_keys();
  return spec;
}

}  // namespace gdrag::test

namespace gdrag::test {

// One whole run of the default SmallImpact (600 grains deposited and settled at 1 g, relaxed for
// 10 ms at g = 0, 8 ms of impact), made once per test program: settling is the slow part (≈ 4 s),
// so the other tests start from its checkpoints.
struct SharedBed {
  TempDir dir;
  scenario::ImpactRunResult result;
  std::filesystem::path path(const std::string& name) const { return dir / name; }
};

inline SmallImpact shared_bed_config() {
  SmallImpact s;
  s.relax_duration = 0.01;
  s.duration = 0.008;
  return s;
}

inline const SharedBed& shared_bed() {
  static SharedBed* bed = [] {
    auto* b = new SharedBed;
    scenario::ImpactRunOptions options;
    options.out_dir = b->dir.path();
    options.threads = 2;
    b->result =
        scenario::run_impact(impact_spec_from(small_impact_toml(shared_bed_config())), options);
    return b;
  }();
  return *bed;
}

// Runs `config` from one of the shared bed's checkpoints into `out`.
inline scenario::ImpactRunResult run_from(const SmallImpact& config, const std::string& checkpoint,
                                          const std::filesystem::path& out) {
  scenario::ImpactRunOptions options;
  options.out_dir = out;
  options.threads = 2;
  options.from_checkpoint = shared_bed().path(checkpoint);
  return scenario::run_impact(impact_spec_from(small_impact_toml(config)), options);
}

}  // namespace gdrag::test
