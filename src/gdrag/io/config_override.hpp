#pragma once
// `--set KEY=VALUE`: a change to a parsed config before anything reads it, so that a sweep can
// run one base config with other values (`--set projectile.v0=1.5 --set impact.gravity=0`).
//
// KEY is a dotted path of TOML keys: bare (letters, digits, _ and -) or "quoted", each part
// optionally followed by [N] to pick an element of an array (materials[0].preset). VALUE is one
// TOML value: 1.5, 3, true, "text", [0, 0, -9.81], { x = 1 }. Missing tables on the way are
// created; a key that does not exist yet is added (the config's own reader then rejects it if it
// is unknown), so a misspelt key still ends in a clear error.
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace gdrag::io {

struct ConfigKeyPart {
  std::string name;
  std::vector<std::size_t> indices;  // [N] after the name, outermost first
};

struct ConfigOverride {
  std::string key;    // as written, for messages
  std::string value;  // TOML text of the value
  std::vector<ConfigKeyPart> path;
};

// Parses "KEY=VALUE" (spaces around either side are allowed). UserError names the assignment
// and what is wrong with it; the value's TOML is checked here too.
ConfigOverride parse_override(std::string_view assignment);
// The same from a key and a value given apart (a campaign file's table of overrides).
ConfigOverride make_override(std::string_view key, std::string_view value);

// Sets the value in `config`. `source` names the config file in messages.
void apply_override(toml::table& config, const ConfigOverride& change, const std::string& source);
void apply_overrides(toml::table& config, const std::vector<ConfigOverride>& changes,
                     const std::string& source);

// "KEY=VALUE" as a shell-safe command-line argument would carry it (the key and value as
// parsed, without surrounding spaces).
std::string to_assignment(const ConfigOverride& change);

}  // namespace gdrag::io
