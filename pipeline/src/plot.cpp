#include "microcomp/pipeline/plot.hpp"

#include <fmt/format.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/output.hpp"
#include "microcomp/pipeline/results.hpp"
#include "microcomp/pipeline/units.hpp"

namespace microcomp::pipeline {
namespace {

// How a script (and so the pictures beside it) is known to be microcomp's.
constexpr std::string_view kScriptFirstLine = "# gnuplot script written by microcomp";

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += (c == '"' ? std::string("\\\"") : std::string(1, c));
  return out + "\"";
}

void warn_once(const std::string& message) {
  static bool warned = false;  // a warning, not state that changes any result
  if (warned) return;
  warned = true;
  std::fprintf(stderr, "warning: %s; plots skipped (the CSV files are complete)\n",
               message.c_str());
}

/// True if the file ends as a complete picture of its kind does: a PNG with its
/// IEND chunk, an SVG with its closing tag. gnuplot can exit 0 on a cut file.
bool picture_is_complete(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff tail = std::min<std::streamoff>(size, 16);
  std::string end(static_cast<std::size_t>(tail), '\0');
  in.seekg(size - tail);
  in.read(end.data(), tail);
  if (!in) return false;
  if (path.extension() == ".png") return end.find("IEND") != std::string::npos;
  return end.find("</svg>") != std::string::npos;
}

/// Why a picture came out cut: the system's word if the folder's filesystem is full.
std::string no_room_reason(const std::filesystem::path& folder) {
  struct statvfs fs {};
  if (::statvfs(folder.c_str(), &fs) == 0 && fs.f_bavail == 0)
    return std::error_code(ENOSPC, std::generic_category()).message();
  return "gnuplot left the picture incomplete (a full disk or a file size limit)";
}

/// The numeric columns of a CSV written by microcomp (header row, then numbers;
/// a cell that is not a number reads as NaN). Empty if the file cannot be read.
std::vector<std::vector<double>> read_columns(const std::filesystem::path& path) {
  std::vector<std::vector<double>> columns;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::size_t c = 0;
    for (std::string cell; std::getline(row, cell, ','); ++c) {
      if (columns.size() <= c) columns.resize(c + 1);
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      columns[c].push_back(end != cell.c_str() ? v : std::nan(""));
    }
  }
  return columns;
}

/// The values of a 1-based column (empty if the file has no such column).
std::vector<double> column_values(const std::vector<std::vector<double>>& columns, int column) {
  if (column < 1 || static_cast<std::size_t>(column) > columns.size()) return {};
  return columns[static_cast<std::size_t>(column - 1)];
}

/// What the data of one axis looks like: its largest magnitude, its positive
/// range (for a log axis), and whether it is degenerate.
struct AxisData {
  double max_abs = 0.0;
  double min_positive = std::numeric_limits<double>::infinity();
  double max_positive = 0.0;
};

void include(AxisData& axis, const std::vector<double>& values) {
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    axis.max_abs = std::max(axis.max_abs, std::abs(v));
    if (v > 0.0) {
      axis.min_positive = std::min(axis.min_positive, v);
      axis.max_positive = std::max(axis.max_positive, v);
    }
  }
}

/// Why the plot's data cannot show a curve, or "" if it can.
std::string degenerate_note(const PlotSpec& plot,
                            const std::vector<std::vector<std::vector<double>>>& data) {
  std::size_t most_points = 0;
  bool varies = false;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const std::vector<double> y = column_values(data[i], plot.series[i].y_column);
    std::vector<double> finite;
    for (double v : y)
      if (std::isfinite(v)) finite.push_back(v);
    most_points = std::max(most_points, finite.size());
    if (finite.size() >= 2 && *std::max_element(finite.begin(), finite.end()) >
                                  *std::min_element(finite.begin(), finite.end()))
      varies = true;
  }
  if (most_points == 0) return "no data: every value is missing";
  if (most_points == 1) return "one point only: no curve to draw (see the CSV and the log)";
  if (!varies) return "every series is constant: a flat line, not a curve";
  return "";
}

std::string gnuplot_script(const PlotSpec& plot, const std::filesystem::path& folder) {
  std::vector<std::vector<std::vector<double>>> data;  // per series: its CSV's columns
  AxisData x_data, y_data;
  for (const PlotSeries& s : plot.series) {
    data.push_back(read_columns(folder / (s.csv_file.empty() ? plot.csv_file : s.csv_file)));
    include(x_data, column_values(data.back(), s.x_column));
    include(y_data, column_values(data.back(), s.y_column));
  }
  const auto [x_name, x_si] = split_label(plot.x_label);
  const auto [y_name, y_si] = split_label(plot.y_label);
  const DisplayUnit x_unit = display_unit(x_si, x_data.max_abs);
  const DisplayUnit y_unit = display_unit(y_si, y_data.max_abs);
  auto label = [](const std::string& name, const DisplayUnit& unit, const std::string& si) {
    return si.empty() ? name : name + " [" + unit.unit + "]";
  };
  // A log axis over less than a decade labels at most one tick: drawn linear.
  auto spans_a_decade = [](const AxisData& a) { return a.max_positive >= 10.0 * a.min_positive; };
  const bool log_x = plot.log_x && spans_a_decade(x_data);
  const bool log_y = plot.log_y && spans_a_decade(y_data);

  std::ostringstream gp;
  gp << kScriptFirstLine << "; run: gnuplot " << plot.name << ".gp\n";
  gp << "# data in SI; axes in " << (x_si.empty() ? "-" : x_unit.unit) << " (x = SI * "
     << fmt::format("{:g}", x_unit.factor) << "), " << (y_si.empty() ? "-" : y_unit.unit)
     << " (y = SI * " << fmt::format("{:g}", y_unit.factor) << ")\n";
  // The key goes below the axes: markers and notes label the inside.
  gp << "set datafile separator ','\nset key autotitle columnhead below\nset grid\n";
  gp << "set format x '%g'\nset format y '%g'\nset lmargin 12\n";
  gp << "set title " << quoted(plot.title) << "\n";
  gp << "set xlabel " << quoted(label(x_name, x_unit, x_si)) << "\nset ylabel "
     << quoted(label(y_name, y_unit, y_si)) << "\n";
  if (!plot.y_categories.empty()) {
    std::size_t longest = 0;
    gp << "set ytics (";
    for (std::size_t k = 0; k < plot.y_categories.size(); ++k) {
      gp << (k ? ", " : "") << quoted(plot.y_categories[k]) << " " << k + 1;
      longest = std::max(longest, plot.y_categories[k].size());
    }
    gp << ")\nset yrange [" << plot.y_categories.size() + 0.5 << ":0.5]\nset grid noytics\n"
       << "set lmargin " << std::min<std::size_t>(longest + 2, 60) << "\n";
  }
  if (plot.histogram && !data.empty()) {
    // The outer bars reach half a bin beyond the outer centres; headroom above
    // the tallest bar for the markers' labels.
    const std::size_t bins = column_values(data.front(), plot.series.front().x_column).size();
    const double half = bins > 1 ? 0.5 / double(bins - 1) : 0.5;
    gp << "set autoscale xfix\nset yrange [0:*]\n"
       << fmt::format("set offsets graph {0:.6g}, graph {0:.6g}, graph 0.15, 0\n", half);
  }
  if (log_x) gp << "set logscale x\n";
  if (log_y) gp << "set logscale y\n";
  if (plot.log_x != log_x || plot.log_y != log_y)
    gp << "# a log axis over less than a decade is drawn linear\n";
  for (std::size_t k = 0; k < plot.x_markers.size(); ++k) {
    const double x = plot.x_markers[k].x * x_unit.factor;
    gp << fmt::format(
              "set arrow {} from {:.9g}, graph 0 to {:.9g}, graph 1 nohead dt 2 lc 'gray40' "
              "front\n",
              k + 1, x, x)
       << fmt::format("set label {} {} at {:.9g}, graph {:.2f} offset 0.5, 0 tc 'gray40' front\n",
                      k + 1, quoted(plot.x_markers[k].label), x,
                      0.95 - 0.06 * static_cast<double>(k));
  }
  const std::string note = degenerate_note(plot, data);
  if (!note.empty())
    gp << "set label " << plot.x_markers.size() + 1 << " " << quoted("note: " + note)
       << " at graph 0.5, graph 0.5 center front tc 'red'\n";
  std::string plot_cmd = "plot ";
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries& s = plot.series[i];
    const std::string columns = s.using_columns.empty()
                                    ? fmt::format("(${}*{:g}):(${}*{:g})", s.x_column,
                                                  x_unit.factor, s.y_column, y_unit.factor)
                                    : s.using_columns;
    plot_cmd += fmt::format("{}{} using {} with {} title {}", i ? ", " : "",
                            quoted(s.csv_file.empty() ? plot.csv_file : s.csv_file), columns,
                            s.style, quoted(s.title));
  }
  // noenhanced: names like P_out are text, not subscripts.
  for (const char* term : {"pngcairo noenhanced size 900,600", "svg noenhanced size 900,600"}) {
    const std::string ext = std::string(term).starts_with("png") ? "png" : "svg";
    gp << "set terminal " << term << "\nset output " << quoted(plot.name + "." + ext) << "\n"
       << plot_cmd << "\nunset output\n";
  }
  return gp.str();
}

}  // namespace

DisplayUnit display_unit(const std::string& si, double max_abs) {
  // {unit, factor} candidates, largest factor first: the first whose display of
  // max_abs reaches 1 (or the last) is chosen, so the axis reads 1..1000-ish.
  using Ladder = std::vector<DisplayUnit>;
  static const std::map<std::string, Ladder> ladders = {
      {"m", {{"nm", 1e9}, {"um", 1e6}, {"mm", 1e3}, {"m", 1.0}}},
      {"m/V", {{"nm/V", 1e9}, {"um/V", 1e6}, {"mm/V", 1e3}}},
      {"m/Pa", {{"nm/Pa", 1e9}, {"um/Pa", 1e6}}},
      {"Pa", {{"Pa", 1.0}, {"kPa", 1e-3}, {"MPa", 1e-6}}},
      {"Hz", {{"Hz", 1.0}, {"kHz", 1e-3}}},
      {"s", {{"us", 1e6}, {"ms", 1e3}, {"s", 1.0}}},
      {"m^3", {{"pL", 1e15}, {"nL", 1e12}, {"uL", 1e9}}},
      {"m^3/s", {{"uL/min", 6e10}, {"mL/min", 6e7}}},
      {"W", {{"uW", 1e6}, {"mW", 1e3}, {"W", 1.0}}},
      {"kg/s", {{"sccm", 1.0 / kSccmInKgPerSecond}}},
  };
  const auto it = ladders.find(si);
  if (it == ladders.end()) return {si, 1.0};
  const Ladder& ladder = it->second;
  // Ladders run from the smallest unit up: take the largest unit that still
  // shows max_abs as at least 1.
  DisplayUnit chosen = ladder.front();
  for (const DisplayUnit& u : ladder)
    if (max_abs * u.factor >= 1.0) chosen = u;
  return chosen;
}

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

namespace {

// A plot may replace its own earlier files (the script says it wrote them), never
// a picture or script of someone else's: those are kept and the plot skipped.
bool plot_files_are_ours(const PlotSpec& plot, const std::filesystem::path& folder) {
  const auto script = folder / (plot.name + ".gp");
  bool any = false;
  for (const char* ext : {".gp", ".png", ".svg"})
    any |= std::filesystem::exists(folder / (plot.name + ext));
  if (!any) return true;
  std::ifstream in(script);
  std::string first;
  return in && std::getline(in, first) && first.starts_with(kScriptFirstLine);
}

}  // namespace

bool render_plot(const PlotSpec& plot, const std::filesystem::path& folder) {
  const auto script = folder / (plot.name + ".gp");
  if (!plot_files_are_ours(plot, folder)) {
    std::cerr << "microcomp: warning: " << (folder / plot.name).string()
              << ".{gp,png,svg}: not written by microcomp, left as they are (no plot drawn)\n";
    return false;
  }
  write_file(script, gnuplot_script(plot, folder));
  if (!gnuplot_available()) {
    warn_once("gnuplot not found");
    return false;
  }
  const std::string cmd = fmt::format("cd {} && gnuplot {} >/dev/null 2>&1",
                                      quoted(folder.string()), quoted(plot.name + ".gp"));
  if (std::system(cmd.c_str()) != 0) {
    warn_once("gnuplot failed on " + script.string());
    return false;
  }
  // gnuplot exits 0 when it cannot write a picture and leaves it cut or empty:
  // that is a failed write of the result, not a missing convenience.
  for (const char* ext : {".png", ".svg"}) {
    const std::filesystem::path picture = folder / (plot.name + ext);
    if (!picture_is_complete(picture)) throw WriteError(picture.string(), no_room_reason(folder));
  }
  return true;
}

}  // namespace microcomp::pipeline
