#include "gdrag/imu/metawear_file.hpp"

#include <charconv>
#include <cmath>
#include <ctime>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/units.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"

namespace gdrag::imu {
namespace {

// Full-scale ranges of the MetaWear C's BMI160 at its widest settings.
constexpr double kAccelerometerRange = 16.0;  // g
constexpr double kGyroscopeRange = 2000.0;    // deg/s
// Printed values may exceed the range by rounding and calibration; more than this is not data.
constexpr double kRangeSlack = 1.05;

double to_si(SensorKind kind) {
  return kind == SensorKind::accelerometer ? kStandardGravity : kRadiansPerDegree;
}

double range_of(SensorKind kind) {
  return kind == SensorKind::accelerometer ? kAccelerometerRange : kGyroscopeRange;
}

std::string_view sensor_name(SensorKind kind) {
  return kind == SensorKind::accelerometer ? "accelerometer" : "gyroscope";
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\r' || s.front() == '\t'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\t'))
    s.remove_suffix(1);
  return s;
}

bool is_number(std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && error == std::errc() && ptr == text.data() + text.size();
}

std::size_t cell_count(std::string_view line) {
  std::size_t commas = 0;
  for (char c : line) commas += c == ',' ? 1 : 0;
  return commas + 1;
}

struct Lines {
  std::string_view first;
  std::size_t last_begin = 0;  // offset of the last non-empty line in the text
  std::string_view last;
};

Lines outer_lines(std::string_view text) {
  Lines lines;
  std::size_t pos = 0;
  bool seen_first = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = trim(text.substr(pos, end - pos));
    if (!line.empty()) {
      if (!seen_first) lines.first = line;
      seen_first = true;
      lines.last = line;
      lines.last_begin = pos;
    }
    pos = end + 1;
  }
  return lines;
}

// The text inside the parentheses of "x-axis (g)", or nothing.
std::optional<std::string> unit_in(std::string_view column) {
  const std::size_t open = column.find('(');
  const std::size_t close = column.rfind(')');
  if (open == std::string_view::npos || close == std::string_view::npos || close < open)
    return std::nullopt;
  return std::string(trim(column.substr(open + 1, close - open - 1)));
}

std::size_t column_starting_with(const io::CsvTable& table, std::string_view prefix) {
  for (std::size_t i = 0; i < table.columns(); ++i)
    if (table.header()[i].starts_with(prefix)) return i;
  fail("{}: no column named '{}…' (columns present: {}); expected a MetaWear {} file",
       table.source().string(), prefix, fmt::join(table.header(), ","), "sensor");
}

void check_unit(const io::CsvTable& table, std::size_t column, SensorKind kind) {
  const auto unit = unit_in(table.header()[column]);
  if (!unit || *unit == unit_of(kind)) return;
  const SensorKind other =
      kind == SensorKind::accelerometer ? SensorKind::gyroscope : SensorKind::accelerometer;
  if (*unit == unit_of(other))
    fail(
        "{}: column '{}' is in {}, so this is a {} file; expected the {} in {} (are the "
        "accelerometer and gyroscope files swapped?)",
        table.source().string(), table.header()[column], *unit, sensor_name(other),
        sensor_name(kind), unit_of(kind));
  fail("{}: column '{}' is in '{}'; the {} file must be in {} as MetaWear writes it",
       table.source().string(), table.header()[column], *unit, sensor_name(kind), unit_of(kind));
}

MetaWearLayout layout_from_epoch_column(std::string_view name) {
  if (name.starts_with("epoc (")) return MetaWearLayout::metabase_ios;
  if (name.starts_with("epoch (")) return MetaWearLayout::metabase_android;
  return MetaWearLayout::sdk;
}

// "2024-05-04T10:15:30.123" for an epoch in ms, shifted by the zone offset.
std::string local_time_text(double epoch_ms, int utc_offset_hours) {
  const double shifted_ms = epoch_ms + utc_offset_hours * 3.6e6;
  const auto seconds = static_cast<std::time_t>(std::floor(shifted_ms / 1000.0));
  const auto millis = static_cast<int>(std::llround(shifted_ms - 1000.0 * seconds));
  std::tm parts{};
  gmtime_r(&seconds, &parts);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}", parts.tm_year + 1900,
                     parts.tm_mon + 1, parts.tm_mday, parts.tm_hour, parts.tm_min, parts.tm_sec,
                     std::min(millis, 999));
}

}  // namespace

double sensor_range(SensorKind kind) {
  return range_of(kind) * to_si(kind);
}

std::string_view unit_of(SensorKind kind) {
  return kind == SensorKind::accelerometer ? "g" : "deg/s";
}

std::string_view layout_name(MetaWearLayout layout) {
  switch (layout) {
    case MetaWearLayout::metabase_ios:
      return "metabase-ios";
    case MetaWearLayout::metabase_android:
      return "metabase-android";
    case MetaWearLayout::sdk:
      return "sdk";
  }
  return "sdk";
}

MetaWearLayout parse_layout(std::string_view name) {
  for (auto layout :
       {MetaWearLayout::metabase_ios, MetaWearLayout::metabase_android, MetaWearLayout::sdk})
    if (layout_name(layout) == name) return layout;
  fail("unknown MetaWear file layout '{}' (expected metabase-ios, metabase-android or sdk)", name);
}

MetaWearRecord read_metawear(const std::filesystem::path& file, SensorKind kind) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("cannot open '{}': no such file or not readable", file.string());
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();

  MetaWearRecord record;
  record.source = file;
  record.kind = kind;
  const Lines lines = outer_lines(text);
  if (lines.first.empty()) fail("{}: the file is empty", file.string());
  const bool has_header = !is_number(lines.first.substr(0, lines.first.find(',')));
  if (lines.last.data() != lines.first.data() && cell_count(lines.last) < cell_count(lines.first)) {
    text.resize(lines.last_begin);  // a record cut off mid-row: keep what is whole
    record.truncated_last_row_dropped = true;
  }
  const io::CsvTable table = io::CsvTable::parse(text, file.string(), has_header);
  if (table.rows() < 2)
    fail("{}: {} samples; a record needs at least 2", file.string(), table.rows());

  std::size_t epoch_column = 0;
  std::size_t axis_columns[3] = {2, 3, 4};
  if (has_header) {
    epoch_column = column_starting_with(table, "epoc");
    record.layout = layout_from_epoch_column(table.header()[epoch_column]);
    const char* axes[3] = {"x-axis", "y-axis", "z-axis"};
    for (int a = 0; a < 3; ++a) {
      axis_columns[a] = column_starting_with(table, axes[a]);
      check_unit(table, axis_columns[a], kind);
    }
  } else if (table.columns() != 5) {
    fail(
        "{}: {} columns without a header; the MetaWear SDK writes 5 (epoch ms, elapsed ms, x, "
        "y, z in {})",
        file.string(), table.columns(), unit_of(kind));
  }

  record.epoch_ms = table.numbers(epoch_column);
  const std::vector<double> x = table.numbers(axis_columns[0]);
  const std::vector<double> y = table.numbers(axis_columns[1]);
  const std::vector<double> z = table.numbers(axis_columns[2]);
  const double limit = range_of(kind) * kRangeSlack;
  record.values.resize(table.rows());
  record.lines.resize(table.rows());
  record.bridged.assign(table.rows(), false);
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const Vec3 value(x[r], y[r], z[r]);
    if (value.cwiseAbs().maxCoeff() > limit)
      fail("{}: line {}: {} beyond the {}'s ±{} {} range (is the file in other units{}?)",
           file.string(), table.line_of(r), value.cwiseAbs().maxCoeff(), sensor_name(kind),
           range_of(kind), unit_of(kind), kind == SensorKind::accelerometer ? ", m/s²" : "");
    record.values[r] = value * to_si(kind);
    record.lines[r] = table.line_of(r);
  }
  return record;
}

void write_metawear(const std::filesystem::path& file, SensorKind kind, MetaWearLayout layout,
                    const std::vector<double>& epoch_ms, const std::vector<Vec3>& values) {
  const std::string unit(unit_of(kind));
  const double scale = 1.0 / to_si(kind);
  io::write_file_atomically(file, [&](std::ostream& out) {
    // Zone offsets of the two MetaBase header variants, as in the files they name.
    const int offset_hours = layout == MetaWearLayout::metabase_ios ? -7 : 1;
    if (layout == MetaWearLayout::metabase_ios)
      out << fmt::format(
          "epoc (ms),timestamp (-0700),elapsed (s),x-axis ({0}),y-axis ({0}),"
          "z-axis ({0})\n",
          unit);
    if (layout == MetaWearLayout::metabase_android)
      out << fmt::format(
          "epoch (ms),time (+01:00),elapsed (s),x-axis ({0}),y-axis ({0}),"
          "z-axis ({0})\n",
          unit);
    for (std::size_t i = 0; i < values.size(); ++i) {
      const Vec3 v = values[i] * scale;
      const double elapsed_ms = epoch_ms[i] - epoch_ms.front();
      if (layout == MetaWearLayout::sdk)
        out << fmt::format("{:.0f},{:.0f},{:.3f},{:.3f},{:.3f}\n", epoch_ms[i], elapsed_ms, v.x(),
                           v.y(), v.z());
      else
        out << fmt::format("{:.0f},{},{:.3f},{:.3f},{:.3f},{:.3f}\n", epoch_ms[i],
                           local_time_text(epoch_ms[i], offset_hours), elapsed_ms / 1000.0, v.x(),
                           v.y(), v.z());
    }
  });
}

}  // namespace gdrag::imu
