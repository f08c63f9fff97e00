#pragma once
// JSON files (summaries, sidecars, fit results) through nlohmann::json, written atomically.
#include <filesystem>

#include <nlohmann/json.hpp>

namespace gdrag::io {

using Json = nlohmann::ordered_json;

void write_json(const std::filesystem::path& file, const Json& value);
// Parses `file`, or a UserError naming the file and the position of the syntax error.
Json read_json(const std::filesystem::path& file);

}  // namespace gdrag::io
