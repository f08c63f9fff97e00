#pragma once
// Reading and writing the comma-separated tables that gdrag exchanges (trajectories, particles,
// sensor records). The reader keeps cells as text and converts on request, so that every error
// names the file, the column and the row.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

namespace gdrag::io {

class CsvTable {
 public:
  // Reads `file`. With `has_header`, the first non-empty line names the columns; without it the
  // columns are named "0", "1", .... Rows with a different number of cells than the header are
  // an error that names the line.
  static CsvTable read(const std::filesystem::path& file, bool has_header = true);
  static CsvTable parse(std::string_view text, std::string source_name, bool has_header = true);

  const std::filesystem::path& source() const { return source_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t rows() const { return cells_.size(); }
  std::size_t columns() const { return header_.size(); }

  std::optional<std::size_t> find_column(std::string_view name) const;
  bool has_column(std::string_view name) const { return find_column(name).has_value(); }
  // The column's index, or a UserError naming the file and the columns it does have.
  std::size_t column_index(std::string_view name) const;

  const std::string& cell(std::size_t row, std::size_t column) const { return cells_[row][column]; }
  // The cell as a finite number, or a UserError naming file, line and column.
  double number(std::size_t row, std::size_t column) const;
  std::vector<double> numbers(std::string_view column) const;
  std::vector<double> numbers(std::size_t column) const;
  // The 1-based line of the file that holds `row` (for messages).
  std::size_t line_of(std::size_t row) const { return lines_[row]; }

 private:
  std::filesystem::path source_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<std::size_t> lines_;
};

// Writes one CSV row; doubles print in the shortest form that reads back to the same value.
class CsvWriter {
 public:
  CsvWriter(std::ostream& out, const std::vector<std::string>& header);
  template <class... Values>
  void row(const Values&... values) {
    std::size_t index = 0;
    ((write_cell(values, index++)), ...);
    out_ << '\n';
  }
  void row(const std::vector<double>& values);

 private:
  template <class T>
  void write_cell(const T& value, std::size_t index) {
    if (index > 0) out_ << ',';
    out_ << fmt::format("{}", value);
  }
  std::ostream& out_;
};

}  // namespace gdrag::io
