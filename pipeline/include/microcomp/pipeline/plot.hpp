// Plots of the curves `extract` writes, drawn by gnuplot as PNG and SVG beside
// the CSV. gnuplot is optional: without it a plot is skipped with a warning,
// never a failure.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace microcomp::pipeline {

struct PlotSeries {
  std::string title;
  int x_column = 1;  // 1-based columns of the CSV
  int y_column = 2;
  std::string style = "linespoints";  // gnuplot "with" style
};

struct PlotSpec {
  std::string name;      // output stem: NAME.png, NAME.svg, NAME.gp
  std::string csv_file;  // the data, in the same folder
  std::string title;
  std::string x_label, y_label;
  std::vector<PlotSeries> series;
  bool log_x = false;
  bool log_y = false;
};

/// True if a gnuplot executable is on PATH.
bool gnuplot_available();

/// Writes NAME.gp into folder and, if gnuplot is available, runs it to make
/// NAME.png and NAME.svg. Returns false (and warns once on stderr) if gnuplot
/// is missing or fails; the CSV is the result, the picture a convenience. A
/// picture gnuplot could not write to the end (a full disk) is a WriteError.
bool render_plot(const PlotSpec& plot, const std::filesystem::path& folder);

}  // namespace microcomp::pipeline
