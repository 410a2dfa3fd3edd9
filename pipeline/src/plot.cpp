#include "microcomp/pipeline/plot.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace microcomp::pipeline {
namespace {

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

}  // namespace

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

bool render_plot(const PlotSpec& plot, const std::filesystem::path& folder) {
  const auto script = folder / (plot.name + ".gp");
  {
    std::ofstream gp(script);
    gp << "# gnuplot script written by microcomp; run: gnuplot " << plot.name << ".gp\n";
    gp << "set datafile separator ','\nset key autotitle columnhead\nset grid\n";
    gp << "set title " << quoted(plot.title) << "\n";
    gp << "set xlabel " << quoted(plot.x_label) << "\nset ylabel " << quoted(plot.y_label) << "\n";
    if (plot.log_x) gp << "set logscale x\n";
    if (plot.log_y) gp << "set logscale y\n";
    std::string plot_cmd = "plot ";
    for (std::size_t i = 0; i < plot.series.size(); ++i) {
      const PlotSeries& s = plot.series[i];
      plot_cmd +=
          fmt::format("{}{} using {}:{} with {} title {}", i ? ", " : "", quoted(plot.csv_file),
                      s.x_column, s.y_column, s.style, quoted(s.title));
    }
    // noenhanced: names like P_out are text, not subscripts.
    for (const char* term : {"pngcairo noenhanced size 900,600", "svg noenhanced size 900,600"}) {
      const std::string ext = std::string(term).starts_with("png") ? "png" : "svg";
      gp << "set terminal " << term << "\nset output " << quoted(plot.name + "." + ext) << "\n"
         << plot_cmd << "\nunset output\n";
    }
  }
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
  return true;
}

}  // namespace microcomp::pipeline
