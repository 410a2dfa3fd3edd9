// The results store of a design study (DIR/study.sqlite) and the files beside
// it: one SQLite database, one row per finished point, each written in its own
// transaction; the folder check that keeps a study out of a user's files.
// Internal to the pipeline: `microcomp sweep` (threads or MPI ranks) writes
// through it from one thread or rank at a time.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "microcomp/pipeline/sweep.hpp"

struct sqlite3;

namespace microcomp::pipeline::study_store {
namespace fs = std::filesystem;

/// The columns of the points table, in order: id, status, then one per input
/// (its path, SI) and per output (its name, SI), then error, wall_seconds, version.
inline constexpr const char* kPointsTable = "points";

/// The study's results store: one SQLite database, one row per point, each
/// written in its own transaction. Opening checks that the store belongs to the
/// same study (the fingerprint of the study and base device files).
class StudyStore {
 public:
  StudyStore(const fs::path& path, const Study& study);
  ~StudyStore();
  StudyStore(const StudyStore&) = delete;
  StudyStore& operator=(const StudyStore&) = delete;

  /// Ids of the points stored so far.
  std::set<int> finished();
  /// Stores one point's row (and its outputs' units) in one transaction.
  void record(const StudyPoint& p, const PointResult& r);
  /// The table as CSV, rows by id: "id,status,<path> [unit],...,error,wall_seconds [s],version".
  std::string csv();
  /// Every stored point, by id: status, error and outputs.
  std::vector<StoredPoint> points();
  /// Outputs no stored point has a value for: a name that is not a
  /// parameters.json name of these points (misspelt, or of a skipped stage).
  std::vector<std::string> unreported_outputs();
  /// Statuses of all stored points: (ok, other).
  std::pair<int, int> counts();
  /// The SI unit of each output as a point reported it ("" if none did).
  std::vector<std::string> output_units();

 private:
  void exec(const std::string& sql);
  std::optional<std::string> value(const std::string& key);
  void put(const std::string& key, const std::string& v);
  void unit(const std::string& name, const std::string& u);

  sqlite3* db_ = nullptr;
  const Study& study_;
};

/// The output folder: new, empty, or holding this study's store. Anything else
/// is a user's folder and is refused before any work.
void check_study_folder(const fs::path& dir);

/// Writes text to path through a temporary beside it, so a killed run never
/// leaves a half-written file under the final name.
void write_atomically(const fs::path& path, const std::string& text);

/// A study opened in its output folder: the store, and the points not yet in it.
struct OpenedStudy {
  std::unique_ptr<StudyStore> store;
  std::vector<const StudyPoint*> todo;
};

/// Checks the folder (check_study_folder), opens or creates its store and
/// leaves out the points already stored; fills the summary's counts and paths.
OpenedStudy open_study(const Study& study, const std::vector<StudyPoint>& points,
                       const fs::path& output, SweepSummary& summary);

/// Writes study.csv from the store and fills the summary's final counts; for a
/// sampled study also the outputs' summaries (uncertainty.csv, histograms).
void close_study(const Study& study, StudyStore& store, SweepSummary& summary,
                 const fs::path& folder);

}  // namespace microcomp::pipeline::study_store
