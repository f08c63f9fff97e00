#pragma once
// A small campaign file for the tests: two beds (P9230, P9270) × g̃ = 0, 1 × three v0.
#include <string>

#include "gdrag/campaign/campaign_spec.hpp"
#include "support/test_support.hpp"

namespace gdrag::campaign::test_support {

inline constexpr const char* kCampaign = R"(
[campaign]
base = "impact.toml"
out = "out"
jobs = 1
threads = 2

[sweep]
v0 = [0.8, 1.2, 1.6]
g_tilde = [0, 1]

[set]
"output.trajectory_rate" = 2000

[[beds]]
name = "P9230"
set = { "materials[0].preset" = "epp-p9230", "bed.count" = 4000 }

[[beds]]
name = "P9270"
material = "P9270"
set = { "materials[0].preset" = "epp-p9270", "bed.count" = 4000 }

[summary]
figures = false
)";

// Writes the campaign (with `text` in place of the default) and a base config beside it.
inline CampaignSpec write_campaign(const test::TempDir& dir, const std::string& text = kCampaign) {
  test::write_text(dir / "impact.toml", "# the base impact config\n");
  test::write_text(dir / "campaign.toml", text);
  return read_campaign(dir / "campaign.toml");
}

}  // namespace gdrag::campaign::test_support
