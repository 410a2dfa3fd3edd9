// Plots of the curves the commands write, drawn by gnuplot as PNG and SVG beside
// the CSV. gnuplot is optional: without it a plot is skipped with a warning,
// never a failure.
//
// The CSV stays in SI; an axis label "name [SI unit]" is drawn in an engineering
// unit chosen from the data's magnitude (display_unit: m -> nm/um/mm, Pa -> kPa,
// kg/s -> sccm, m^3/s -> mL/min, Hz -> kHz, s -> ms/us, ...), the script scaling
// the columns ("using ($1*1e6):($2*0.001)"). A log axis over less than a decade
// is drawn linear (log ticks would label at most one value). A plot whose data is
// degenerate (fewer than two points, or a constant curve) carries a visible note.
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
  /// The series' own CSV in the same folder (a reference or measured overlay, in
  /// the same SI units); empty = the plot's csv_file.
  std::string csv_file{};
  /// A gnuplot "using" of the series' own ("($2/2):1:(abs($2)/2):(0.35)" for a
  /// horizontal bar), for dimensionless axes only (no unit scaling); empty = the columns.
  std::string using_columns{};
};

/// A vertical line at x (SI, the x axis' unit) with a label, e.g. the drive frequency.
struct PlotMarker {
  double x = 0.0;
  std::string label;
};

struct PlotSpec {
  std::string name;      // output stem: NAME.png, NAME.svg, NAME.gp
  std::string csv_file;  // the data, in the same folder
  std::string title;
  std::string x_label, y_label;
  std::vector<PlotSeries> series;
  bool log_x = false;
  bool log_y = false;
  std::vector<PlotMarker> x_markers{};
  /// A categorical y axis: these labels at y = 1, 2, ..., the first on top
  /// (a tornado chart's inputs by rank).
  std::vector<std::string> y_categories{};
  /// A histogram: bars of equal width centred on the x values (the first
  /// series' rows), drawn whole, with the y axis from 0.
  bool histogram = false;
};

/// The engineering unit an axis in `si_unit` is drawn in for data up to max_abs:
/// the display value is SI value * factor. Units without a rule are kept (factor 1).
struct DisplayUnit {
  std::string unit;
  double factor = 1.0;
};
DisplayUnit display_unit(const std::string& si_unit, double max_abs);

/// True if a gnuplot executable is on PATH.
bool gnuplot_available();

/// Writes NAME.gp into folder and, if gnuplot is available, runs it to make
/// NAME.png and NAME.svg. Returns false (and warns once on stderr) if gnuplot
/// is missing or fails; the CSV is the result, the picture a convenience. A
/// picture gnuplot could not write to the end (a full disk) is a WriteError.
bool render_plot(const PlotSpec& plot, const std::filesystem::path& folder);

}  // namespace microcomp::pipeline
