// `microcomp sweep STUDY.yaml -o DIR`: every point of a study through extract,
// in parallel, into a results store that survives being killed.
//
// DIR holds
//   study.sqlite   one row per finished point (inputs, outputs, status, error,
//                  wall time, version), each committed in its own transaction;
//   points/point-NNNNNN.yaml  the device file of every point (rerun one alone
//                  with `microcomp extract DIR/points/point-000042.yaml`);
//   study.csv      the table, exported when every point is done.
// Rerunning the same command resumes: finished points are skipped, so none is
// done twice and none is lost. A point whose device is refused (InputError) or
// whose solve fails (SolverError) is a row with its error; the study goes on.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "microcomp/pipeline/study.hpp"

namespace microcomp::pipeline {

/// What became of one point.
struct PointResult {
  /// "ok"; "incomplete" (a late extract stage failed, earlier outputs kept);
  /// "input_error" (the point's device is refused); "solver_error".
  std::string status;
  std::string error;                           // the one-line reason, "" if ok
  std::vector<std::optional<double>> outputs;  // SI, in the order of Study::outputs
  std::vector<std::string> output_units;       // SI unit of each ("" if not reached)
  double wall_seconds = 0.0;
};

/// Runs one point: its device file through extract with the study's stages.
/// Never throws for the point's own input or solver problems (they are its result).
PointResult run_study_point(const Study& study, const StudyPoint& point,
                            const std::string& device_file_name);

struct SweepOptions {
  std::filesystem::path output;  // DIR
  int threads = 1;               // points run at once in this process
  /// Called after each point is stored: (points finished, points in the study).
  std::function<void(int, int)> on_point;
};

struct SweepSummary {
  int points = 0;          // in the study
  int already_done = 0;    // found in the store and skipped (a resumed run)
  int run = 0;             // run by this call
  int ok = 0, failed = 0;  // over all points in the store
  std::filesystem::path database, table;
};

/// Runs every point not yet in DIR/study.sqlite and exports DIR/study.csv.
/// DIR must be new, empty, or a folder of this same study (else InputError:
/// results of another study, or a user's files, are never touched).
SweepSummary run_sweep(const Study& study, const SweepOptions& options);

/// The file name of point `id`'s device file ("point-000042.yaml").
std::string point_file_name(int id);

}  // namespace microcomp::pipeline
