#include "gdrag/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "gdrag/core/error.hpp"

namespace gdrag::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.emplace_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& file, bool has_header) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("cannot open '{}': no such file or not readable", file.string());
  std::ostringstream text;
  text << in.rdbuf();
  CsvTable table = parse(text.str(), file.string(), has_header);
  table.source_ = file;
  return table;
}

CsvTable CsvTable::parse(std::string_view text, std::string source_name, bool has_header) {
  CsvTable table;
  table.source_ = source_name;
  std::size_t line_number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = trim(text.substr(pos, end - pos));
    ++line_number;
    pos = end + 1;
    if (line.empty()) {
      if (end == text.size()) break;
      continue;
    }
    std::vector<std::string> cells = split(line);
    if (table.header_.empty() && table.cells_.empty()) {
      if (has_header) {
        table.header_ = std::move(cells);
        continue;
      }
      for (std::size_t i = 0; i < cells.size(); ++i) table.header_.push_back(std::to_string(i));
    }
    if (cells.size() != table.header_.size())
      fail("{}: line {} has {} cells, the header has {} (a truncated or damaged row?)", source_name,
           line_number, cells.size(), table.header_.size());
    table.cells_.push_back(std::move(cells));
    table.lines_.push_back(line_number);
    if (end == text.size()) break;
  }
  if (table.header_.empty()) fail("{}: the file is empty", source_name);
  return table;
}

std::optional<std::size_t> CsvTable::find_column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  return std::nullopt;
}

std::size_t CsvTable::column_index(std::string_view name) const {
  if (auto index = find_column(name)) return *index;
  fail("{}: missing column '{}' (columns present: {})", source_.string(), name,
       fmt::join(header_, ","));
}

double CsvTable::number(std::size_t row, std::size_t column) const {
  const std::string& text = cells_[row][column];
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (!text.empty() && *first == '+') ++first;
  const auto [ptr, error] = std::from_chars(first, last, value);
  if (error != std::errc() || ptr != last || text.empty())
    fail("{}: line {}, column '{}': expected a number, found '{}'", source_.string(), lines_[row],
         header_[column], text);
  if (!std::isfinite(value))
    fail("{}: line {}, column '{}': the value '{}' is not finite", source_.string(), lines_[row],
         header_[column], text);
  return value;
}

std::vector<double> CsvTable::numbers(std::size_t column) const {
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) out[r] = number(r, column);
  return out;
}

std::vector<double> CsvTable::numbers(std::string_view column) const {
  return numbers(column_index(column));
}

CsvWriter::CsvWriter(std::ostream& out, const std::vector<std::string>& header) : out_(out) {
  out_ << fmt::format("{}\n", fmt::join(header, ","));
}

void CsvWriter::row(const std::vector<double>& values) {
  out_ << fmt::format("{}\n", fmt::join(values, ","));
}

}  // namespace gdrag::io
