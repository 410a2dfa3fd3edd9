#include "microcomp/pipeline/plot.hpp"

#include <fmt/format.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/output.hpp"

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

std::string gnuplot_script(const PlotSpec& plot) {
  std::ostringstream gp;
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

  return gp.str();
}

}  // namespace

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

bool render_plot(const PlotSpec& plot, const std::filesystem::path& folder) {
  const auto script = folder / (plot.name + ".gp");
  write_file(script, gnuplot_script(plot));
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
