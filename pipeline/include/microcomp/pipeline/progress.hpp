// Progress of long work on stderr:
//   "[stage 6/6: lumped performance] point 5/16  1.2 s  ETA 2.6 s".
// The clock of a stage starts at begin(); a point counter (counter()) is what the
// sweeps and the Navier-Stokes table call after each point.
// Quiet when stderr is not a terminal or when the user asked for --quiet, so
// logs and CI output stay clean.
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

namespace microcomp::pipeline {

class Progress {
 public:
  /// enabled = false silences everything; use Progress::for_terminal(quiet).
  explicit Progress(bool enabled, std::FILE* stream = stderr);
  /// Enabled only if stderr is a terminal and quiet is false.
  static Progress for_terminal(bool quiet);

  /// Starts a stage of `total` points (total = 0: a stage without a count).
  /// Throws Interrupted when the user has asked to stop (interrupt.hpp): the
  /// stages are where extract can stop cleanly.
  void begin(const std::string& stage, int total = 0);
  /// Reports that `done` of the stage's points are finished.
  void update(int done);
  /// Reports that `done` of `total` points of the running sweep are finished (the
  /// stage's clock keeps running: the ETA is the sweep's).
  void update(int done, int total);
  /// A callback for the libraries' sweeps: (done, total) -> update(done, total),
  /// the line naming `sweep` ("performance curve: point 5/16 ..."). The Progress
  /// must outlive the sweep.
  std::function<void(int done, int total)> counter(const std::string& sweep = "");
  /// Ends the stage (clears the line).
  void end();
  bool enabled() const { return enabled_; }

  /// "12.3 s" / "2 min 05 s".
  static std::string format_duration(double seconds);

 private:
  bool enabled_;
  std::FILE* stream_;
  std::string stage_;
  std::string sweep_;  // the running sweep's name (counter())
  int total_ = 0;
  std::chrono::steady_clock::time_point start_;
  // The running sweep (counter()): its start, the points done at its start, the last count.
  std::chrono::steady_clock::time_point sweep_start_;
  int sweep_base_ = 0;
  int last_done_ = 0;
};

}  // namespace microcomp::pipeline
