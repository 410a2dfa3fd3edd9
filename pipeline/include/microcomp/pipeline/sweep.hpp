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
#include "microcomp/pipeline/uncertainty.hpp"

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

/// The processes of `mpirun -np N microcomp sweep ...`: MPI_Init_thread on
/// construction and MPI_Finalize on destruction, when the program was started
/// by an MPI launcher and built with MPI (MICROCOMP_MPI); otherwise one rank.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

  /// True if an MPI launcher started this process (it sets OMPI_COMM_WORLD_SIZE,
  /// PMI_SIZE or PMIX_RANK).
  static bool launched_by_mpirun();
  /// True if this microcomp was built with MPI.
  static bool built_with_mpi();

 private:
  int rank_ = 0, size_ = 1;
  bool initialized_ = false;
};

struct SweepOptions {
  std::filesystem::path output;  // DIR
  int threads = 1;               // points run at once in this process (one rank)
  /// The MPI session of `mpirun -np N`: rank 0 hands out points one by one and is
  /// the only writer of DIR; every rank computes. Null or one rank: threads.
  const MpiSession* mpi = nullptr;
  /// Called after each point is stored: (points finished, points in the study).
  std::function<void(int, int)> on_point;
};

struct SweepSummary {
  int points = 0;          // in the study
  int already_done = 0;    // found in the store and skipped (a resumed run)
  int run = 0;             // run by this call
  int ok = 0, failed = 0;  // over all points in the store
  std::filesystem::path database, table;
  /// Outputs that no point reported: not a parameters.json name of these
  /// points (misspelt, or the output of a skipped stage).
  std::vector<std::string> unreported_outputs;
  /// A sampled study's outputs over its ok points (uncertainty.csv); empty for a grid.
  std::vector<SampleSummary> uncertainty;
};

/// Runs every point not yet in DIR/study.sqlite and exports DIR/study.csv.
/// DIR must be new, empty, or a folder of this same study (else InputError:
/// results of another study, or a user's files, are never touched).
SweepSummary run_sweep(const Study& study, const SweepOptions& options);

/// The same for points made by the caller (a sensitivity's perturbations): ids
/// 0..n-1, input values in the order of study.inputs. Every rank of an MPI run
/// must pass the same points.
SweepSummary run_sweep(const Study& study, const std::vector<StudyPoint>& points,
                       const SweepOptions& options);

/// A point as the store holds it.
struct StoredPoint {
  int id = 0;
  std::string status, error;
  std::vector<std::optional<double>> outputs;  // in the order of Study::outputs
};

/// Every stored point of a study's store (DIR/study.sqlite), by id.
std::vector<StoredPoint> read_stored_points(const Study& study,
                                            const std::filesystem::path& database);

/// The file name of point `id`'s device file ("point-000042.yaml").
std::string point_file_name(int id);

}  // namespace microcomp::pipeline
