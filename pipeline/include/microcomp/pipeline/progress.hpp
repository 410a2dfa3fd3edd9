// Progress of long work on stderr: "[performance curve] point 5/16  1.2 s  ETA 2.6 s".
// Quiet when stderr is not a terminal or when the user asked for --quiet, so
// logs and CI output stay clean.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace microcomp::pipeline {

class Progress {
 public:
  /// enabled = false silences everything; use Progress::for_terminal(quiet).
  explicit Progress(bool enabled, std::FILE* stream = stderr);
  /// Enabled only if stderr is a terminal and quiet is false.
  static Progress for_terminal(bool quiet);

  /// Starts a stage of `total` points (total = 0: a stage without a count).
  void begin(const std::string& stage, int total = 0);
  /// Reports that `done` of the stage's points are finished.
  void update(int done);
  /// Ends the stage (clears the line).
  void end();
  bool enabled() const { return enabled_; }

  /// "12.3 s" / "2 min 05 s".
  static std::string format_duration(double seconds);

 private:
  bool enabled_;
  std::FILE* stream_;
  std::string stage_;
  int total_ = 0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace microcomp::pipeline
