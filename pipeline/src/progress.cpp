#include "microcomp/pipeline/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>

namespace microcomp::pipeline {

Progress::Progress(bool enabled, std::FILE* stream) : enabled_(enabled), stream_(stream) {}

Progress Progress::for_terminal(bool quiet) {
  return Progress(!quiet && ::isatty(::fileno(stderr)) == 1, stderr);
}

void Progress::begin(const std::string& stage, int total) {
  stage_ = stage;
  total_ = total;
  start_ = std::chrono::steady_clock::now();
  if (!enabled_) return;
  fmt::print(stream_, "\r\033[K[{}] ...", stage_);
  std::fflush(stream_);
}

void Progress::update(int done) {
  if (!enabled_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string line = fmt::format("\r\033[K[{}] ", stage_);
  if (total_ > 0) {
    line += fmt::format("point {}/{}  {}", done, total_, format_duration(elapsed));
    if (done > 0 && done < total_)
      line += "  ETA " + format_duration(elapsed / done * (total_ - done));
  } else {
    line += format_duration(elapsed);
  }
  fmt::print(stream_, "{}", line);
  std::fflush(stream_);
}

void Progress::end() {
  if (!enabled_) return;
  fmt::print(stream_, "\r\033[K");
  std::fflush(stream_);
}

std::string Progress::format_duration(double seconds) {
  if (seconds < 60.0) return fmt::format("{:.1f} s", seconds);
  const int total = static_cast<int>(std::lround(seconds));
  return fmt::format("{} min {:02d} s", total / 60, total % 60);
}

}  // namespace microcomp::pipeline
