#pragma once
// Figures through gnuplot (Debian `gnuplot-nox`): a caller writes the plot commands (data inline
// as datablocks), render_gnuplot() adds the terminal for each output's extension (.png, .svg) and
// moves each finished file into place, so no figure is ever half-written.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace gdrag::io {

bool gnuplot_available();

// Inline data for a script: "$name << EOD\n<rows>\nEOD\n", each row's values space-separated.
std::string gnuplot_datablock(const std::string& name,
                              const std::vector<std::vector<double>>& rows);

// Renders `commands` into every file of `outputs` (.png: pngcairo, .svg: svg), `width` × `height`
// pixels. UserError when gnuplot is missing (with the install hint) or rejects the script.
// At most `limit` rows of `rows`, evenly spaced (figures need no 10⁵ points per curve).
std::vector<std::vector<double>> thin_rows(const std::vector<std::vector<double>>& rows,
                                           std::size_t limit);

// gnuplot's string quoting for titles and labels.
std::string gnuplot_quote(const std::string& text);
// The same for text shown as it is (file and run names): no sub- or superscripts.
std::string gnuplot_plain(const std::string& text);

void render_gnuplot(const std::string& commands, const std::vector<std::filesystem::path>& outputs,
                    int width = 900, int height = 650);

}  // namespace gdrag::io
