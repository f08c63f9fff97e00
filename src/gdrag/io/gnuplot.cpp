#include "gdrag/io/gnuplot.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"

namespace gdrag::io {

bool gnuplot_available() {
  return std::system("gnuplot --version >/dev/null 2>&1") == 0;
}

std::string gnuplot_datablock(const std::string& name,
                              const std::vector<std::vector<double>>& rows) {
  std::string block = fmt::format("${} << EOD\n", name);
  for (const auto& row : rows) block += fmt::format("{}\n", fmt::join(row, " "));
  block += "EOD\n";
  return block;
}

void render_gnuplot(const std::string& commands, const std::vector<std::filesystem::path>& outputs,
                    int width, int height) {
  if (!gnuplot_available())
    fail(
        "gnuplot is needed for figures and was not found: install it with "
        "`sudo apt-get install gnuplot-nox`");
  for (const auto& output : outputs) {
    const std::string extension = output.extension().string();
    std::string terminal;
    if (extension == ".png") {
      terminal =
          fmt::format("set terminal pngcairo size {},{} enhanced font 'Sans,11'", width, height);
    } else if (extension == ".svg") {
      terminal = fmt::format("set terminal svg size {},{} enhanced font 'Sans,11'", width, height);
    } else {
      fail("cannot render '{}': figures are .png or .svg", output.string());
    }
    std::filesystem::path image = output;
    image += fmt::format(".tmp{}", ::getpid());
    std::filesystem::path script = output;
    script += fmt::format(".gp.tmp{}", ::getpid());
    write_file_atomically(script, [&](std::ostream& out) {
      out << terminal << "\nset output '" << image.string() << "'\n"
          << commands << "\nunset output\n";
    });
    const std::string command = fmt::format("gnuplot '{}' 2>&1", script.string());
    FILE* pipe = popen(command.c_str(), "r");
    std::string messages;
    char buffer[512];
    while (pipe != nullptr && fgets(buffer, sizeof buffer, pipe) != nullptr) messages += buffer;
    const int status = pipe != nullptr ? pclose(pipe) : -1;
    std::filesystem::remove(script);
    std::error_code ignored;
    if (status != 0 || !std::filesystem::exists(image)) {
      std::filesystem::remove(image, ignored);
      fail("gnuplot failed to draw '{}': {}", output.string(), messages);
    }
    std::filesystem::rename(image, output);
  }
}

std::vector<std::vector<double>> thin_rows(const std::vector<std::vector<double>>& rows,
                                           std::size_t limit) {
  if (rows.size() <= limit || limit < 2) return rows;
  std::vector<std::vector<double>> thinned;
  for (std::size_t k = 0; k < limit; ++k)
    thinned.push_back(rows[k * (rows.size() - 1) / (limit - 1)]);
  return thinned;
}

std::string gnuplot_quote(const std::string& text) {
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

std::string gnuplot_plain(const std::string& text) {
  std::string escaped;
  for (char c : text) {
    // In a double-quoted string "\\_" reaches enhanced text as \_, a literal underscore.
    if (std::string_view("_^{}@&~").find(c) != std::string_view::npos) escaped += "\\";
    escaped += c;
  }
  return gnuplot_quote(escaped);
}

}  // namespace gdrag::io
