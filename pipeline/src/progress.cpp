#include "microcomp/pipeline/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>

#include "microcomp/core/interrupt.hpp"

namespace microcomp::pipeline {

Progress::Progress(bool enabled, std::FILE* stream) : enabled_(enabled), stream_(stream) {}

Progress Progress::for_terminal(bool quiet) {
  return Progress(!quiet && ::isatty(::fileno(stderr)) == 1, stderr);
}

void Progress::begin(const std::string& stage, int total) {
  if (interrupt_requested()) throw Interrupted("before " + stage);
  stage_ = stage;
  sweep_.clear();
  total_ = total;
  start_ = std::chrono::steady_clock::now();
  sweep_start_ = start_;
  sweep_base_ = 0;
  last_done_ = 0;
  if (!enabled_) return;
  fmt::print(stream_, "\r\033[K[{}] ...", stage_);
  std::fflush(stream_);
}

void Progress::update(int done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string line = fmt::format("\r\033[K[{}] ", stage_);
  if (total_ > 0) {
    if (!sweep_.empty()) line += sweep_ + ": ";
    line += fmt::format("point {}/{}  {}", done, total_, format_duration(elapsed));
    // The rate of the points done so far (of the running sweep, if a counter
    // restarted it) times the points left.
    const double rate_time = std::chrono::duration<double>(now - sweep_start_).count();
    if (done > sweep_base_ && done < total_)
      line += "  ETA " + format_duration(rate_time / (done - sweep_base_) * (total_ - done));
  } else {
    line += format_duration(elapsed);
  }
  fmt::print(stream_, "{}", line);
  std::fflush(stream_);
}

void Progress::update(int done, int total) {
  total_ = total;
  update(done);
}

std::function<void(int, int)> Progress::counter(const std::string& sweep) {
  sweep_ = sweep;
  sweep_start_ = std::chrono::steady_clock::now();
  sweep_base_ = 0;
  last_done_ = 0;
  return [this](int done, int total) {
    if (done <= last_done_) {  // a new sweep on the same counter: its rate from here
      sweep_start_ = std::chrono::steady_clock::now();
      sweep_base_ = done;
    }
    last_done_ = done;
    update(done, total);
  };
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
