#include "gdrag/io/json_file.hpp"

#include <fstream>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"

namespace gdrag::io {

void write_json(const std::filesystem::path& file, const Json& value) {
  write_file_atomically(file, [&](std::ostream& out) { out << value.dump(2) << '\n'; });
}

Json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) fail("cannot open '{}': no such file or not readable", file.string());
  try {
    return Json::parse(in);
  } catch (const nlohmann::json::exception& error) {
    // parse_error, and out_of_range for a number too large for a double (found by fuzzing).
    fail("{}: not valid JSON ({})", file.string(), error.what());
  }
}

}  // namespace gdrag::io
