#include "gdrag/imu/samples_output.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "gdrag/imu/units.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"
#include "gdrag/io/gnuplot.hpp"

namespace gdrag::imu {

void write_samples(const std::filesystem::path& file, const ImuRecord& record) {
  io::write_file_atomically(file, [&](std::ostream& out) {
    io::CsvWriter csv(out, {"time", "ax", "ay", "az", "wx", "wy", "wz", "bridged"});
    for (std::size_t i = 0; i < record.time.size(); ++i) {
      const Vec3& a = record.specific_force[i];
      const Vec3& w = record.angular_velocity[i];
      const bool bridged = i < record.bridged.size() && record.bridged[i];
      csv.row(record.time[i], a.x(), a.y(), a.z(), w.x(), w.y(), w.z(), bridged ? 1 : 0);
    }
  });
}

void plot_samples(const std::filesystem::path& file, const ImuRecord& record,
                  const Phases* phases) {
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < record.time.size(); ++i)
    rows.push_back({record.time[i], record.specific_force[i].norm() / kStandardGravity,
                    record.angular_velocity[i].norm()});
  // A figure needs no more points than pixels; the events are kept by taking every n-th row
  // only beyond 20,000 rows (12 s at 1600 Hz).
  std::string script = io::gnuplot_datablock("samples", io::thin_rows(rows, 20000));
  std::string marks;
  if (phases != nullptr) {
    const std::pair<const char*, const std::optional<PhaseTime>*> events[] = {
        {"release", &phases->release},
        {"launch", &phases->launch},
        {"impact", &phases->impact},
        {"stop", &phases->stop},
        {"landing", &phases->landing}};
    int k = 0;
    for (const auto& [name, phase] : events) {
      if (!*phase) continue;
      ++k;
      marks += fmt::format(
          "set arrow {0} from {1},graph 0 to {1},graph 1 nohead dt 2 lc rgb '#404040' front\n"
          "set label {0} {2} at {1},graph 0.97 rotate by 90 right offset -0.8,0 front\n",
          k, (*phase)->time, io::gnuplot_quote(name));
    }
  }
  script += fmt::format(
      "set multiplot layout 2,1 title {}\nset grid\nunset key\nset lmargin 10\n{}"
      "set ylabel '|a| (g)'\nset format x ''\n"
      "plot $samples using 1:2 with lines lw 1 lc rgb '#0072b2'\nunset label\n"
      "set xlabel 't (s)'\nset format x '%g'\nset ylabel '|ω| (rad/s)'\n"
      "plot $samples using 1:3 with lines lw 1 lc rgb '#d55e00'\nunset multiplot\n",
      io::gnuplot_quote(phases != nullptr ? "IMU samples and the phases found"
                                          : "IMU samples (no phases found)"),
      marks);
  io::render_gnuplot(script, {file}, 1100, 650);
}

}  // namespace gdrag::imu
