#include "gdrag/io/config_override.hpp"

#include <cctype>

#include <fmt/format.h>

#include "gdrag/core/error.hpp"

namespace gdrag::io {
namespace {

std::string_view trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

bool is_bare_key_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
}

// KEY := PART ('.' PART)*;  PART := (bare | "quoted") ('[' digits ']')*
std::vector<ConfigKeyPart> parse_key(std::string_view key) {
  const auto bad = [&](const std::string& why) -> std::vector<ConfigKeyPart> {
    fail(
        "--set: '{}' is not a config key: {} (expected a dotted key such as projectile.v0 or "
        "materials[0].preset)",
        key, why);
  };
  std::vector<ConfigKeyPart> parts;
  std::size_t i = 0;
  if (key.empty()) return bad("it is empty");
  while (true) {
    ConfigKeyPart part;
    if (i < key.size() && key[i] == '"') {
      const auto close = key.find('"', i + 1);
      if (close == std::string_view::npos) return bad("a quote is not closed");
      part.name = std::string(key.substr(i + 1, close - i - 1));
      i = close + 1;
    } else {
      const std::size_t begin = i;
      while (i < key.size() && is_bare_key_char(key[i])) ++i;
      if (i == begin)
        return bad(fmt::format("a key part is empty or has an odd character at {}", i + 1));
      part.name = std::string(key.substr(begin, i - begin));
    }
    while (i < key.size() && key[i] == '[') {
      const auto close = key.find(']', i);
      const std::string_view digits =
          close == std::string_view::npos ? std::string_view{} : key.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string_view::npos)
        return bad("an index must be [N] with N a whole number from 0");
      part.indices.push_back(std::stoul(std::string(digits)));
      i = close + 1;
    }
    parts.push_back(std::move(part));
    if (i == key.size()) return parts;
    if (key[i] != '.') return bad(fmt::format("unexpected '{}' at {}", key[i], i + 1));
    ++i;
  }
}

// The value as a node, parsed on its own line so that it can hold nothing but one value.
toml::table parse_value(std::string_view key, std::string_view value) {
  const auto bad = [&](const std::string& why) -> toml::table {
    fail(
        "--set {}={}: the value is not one TOML value ({}); write numbers as 1.5, strings in "
        "quotes (\"epp-p9270\"), arrays as [0, 0, -9.81]",
        key, value, why);
  };
  if (value.empty()) return bad("it is empty");
  toml::table holder;
  try {
    holder = toml::parse(fmt::format("value = {}\n", value));
  } catch (const toml::parse_error& error) {
    return bad(std::string(error.description()));
  }
  if (holder.size() != 1 || !holder.contains("value")) return bad("it holds more than a value");
  return holder;
}

const char* type_name(const toml::node& node) {
  if (node.is_table()) return "a table";
  if (node.is_array_of_tables()) return "an array of tables";
  if (node.is_array()) return "an array";
  if (node.is_string()) return "a string";
  if (node.is_number()) return "a number";
  if (node.is_boolean()) return "a boolean";
  return "a date or time";
}

std::string prefix_of(const std::vector<ConfigKeyPart>& path, std::size_t part, std::size_t index) {
  std::string out;
  for (std::size_t p = 0; p <= part; ++p) {
    if (p > 0) out += '.';
    out += path[p].name;
    const std::size_t shown = p < part ? path[p].indices.size() : index;
    for (std::size_t k = 0; k < shown; ++k) out += fmt::format("[{}]", path[p].indices[k]);
  }
  return out;
}

// A table or array element may be replaced only by the same kind of thing: setting a whole
// section to a number is always a mistake.
void check_replacement(const toml::node& old_value, const toml::node& new_value,
                       const std::string& where, const std::string& source) {
  const bool old_is_section = old_value.is_table() || old_value.is_array_of_tables();
  if (old_is_section && old_value.type() != new_value.type())
    fail("{}: --set {}: '{}' is {} and cannot become {}; set its keys one by one", source, where,
         where, type_name(old_value), type_name(new_value));
}

}  // namespace

ConfigOverride make_override(std::string_view key, std::string_view value) {
  key = trimmed(key);
  value = trimmed(value);
  ConfigOverride change{std::string(key), std::string(value), parse_key(key)};
  parse_value(key, value);
  return change;
}

ConfigOverride parse_override(std::string_view assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string_view::npos)
    fail("--set '{}': expected KEY=VALUE, e.g. projectile.v0=1.5", assignment);
  return make_override(assignment.substr(0, equals), assignment.substr(equals + 1));
}

void apply_override(toml::table& config, const ConfigOverride& change, const std::string& source) {
  toml::table holder = parse_value(change.key, change.value);
  toml::node& value = *holder.get("value");
  toml::table* table = &config;
  for (std::size_t p = 0; p < change.path.size(); ++p) {
    const ConfigKeyPart& part = change.path[p];
    const bool last = p + 1 == change.path.size();
    if (last && part.indices.empty()) {
      if (const toml::node* old = table->get(part.name))
        check_replacement(*old, value, change.key, source);
      table->insert_or_assign(part.name, std::move(value));
      return;
    }
    toml::node* node = table->get(part.name);
    if (node == nullptr) {
      if (!part.indices.empty())
        fail("{}: --set {}: '{}' does not exist, so it has no element [{}]", source, change.key,
             prefix_of(change.path, p, 0), part.indices.front());
      node = &table->insert_or_assign(part.name, toml::table{}).first->second;
    }
    for (std::size_t k = 0; k < part.indices.size(); ++k) {
      toml::array* array = node->as_array();
      const std::string where = prefix_of(change.path, p, k);
      if (array == nullptr)
        fail("{}: --set {}: '{}' is {}, not an array", source, change.key, where, type_name(*node));
      const std::size_t index = part.indices[k];
      if (index >= array->size())
        fail("{}: --set {}: '{}' has {} elements, so [{}] does not exist", source, change.key,
             where, array->size(), index);
      if (last && k + 1 == part.indices.size()) {
        check_replacement((*array)[index], value, change.key, source);
        array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(index), std::move(value));
        return;
      }
      node = array->get(index);
    }
    table = node->as_table();
    if (table == nullptr)
      fail("{}: --set {}: '{}' is {}, not a table", source, change.key,
           prefix_of(change.path, p, part.indices.size()), type_name(*node));
  }
}

void apply_overrides(toml::table& config, const std::vector<ConfigOverride>& changes,
                     const std::string& source) {
  for (const ConfigOverride& change : changes) apply_override(config, change, source);
}

std::string to_assignment(const ConfigOverride& change) {
  return change.key + "=" + change.value;
}

}  // namespace gdrag::io
