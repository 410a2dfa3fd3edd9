#include "study_store.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <map>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/output.hpp"
#include "microcomp/pipeline/results.hpp"
#include "microcomp/pipeline/version.hpp"

namespace microcomp::pipeline::study_store {
namespace {

/// One prepared SQL statement; a failed step throws naming the database.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      throw SolverError("results store: preparing '" + sql + "'", sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return s_; }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw WriteError(sqlite3_db_filename(db_, "main"), sqlite3_errmsg(db_));
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

std::string quoted(const std::string& name) {
  std::string q = "\"";
  for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// How long a write waits for a reader's lock, ms: a reader's query takes
// milliseconds; a minute is a lock that is not going away.
constexpr int kBusyTimeoutMs = 60000;

}  // namespace

StudyStore::StudyStore(const fs::path& path, const Study& study) : study_(study) {
  if (sqlite3_open(path.string().c_str(), &db_) != SQLITE_OK)
    throw WriteError(path.string(), db_ ? sqlite3_errmsg(db_) : "cannot open");
  // Another process reading the store (a progress query, the sqlite3 shell) holds a
  // shared lock for the moment of its query: wait for it instead of failing the study.
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  // A point committed is on disk (synchronous=FULL, rollback journal): a
  // killed run loses at most the points it was computing.
  exec("PRAGMA journal_mode=DELETE");
  exec("PRAGMA synchronous=FULL");
  exec("CREATE TABLE IF NOT EXISTS study (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  std::string columns = "id INTEGER PRIMARY KEY, status TEXT NOT NULL";
  for (const StudyInput& in : study.inputs) columns += ", " + quoted(in.path) + " REAL";
  for (const std::string& out : study.outputs) columns += ", " + quoted(out) + " REAL";
  columns += ", error TEXT, wall_seconds REAL NOT NULL, version TEXT NOT NULL";
  exec(std::string("CREATE TABLE IF NOT EXISTS ") + kPointsTable + " (" + columns + ")");
  exec("CREATE TABLE IF NOT EXISTS units (name TEXT PRIMARY KEY, unit TEXT NOT NULL)");
  const std::string fingerprint =
      sha256_hex(study.text + '\0' + study.base_device_text +
                 (study.fitted ? '\0' + study.fitted->text : std::string()));
  const std::optional<std::string> stored = value("fingerprint");
  if (stored && *stored != fingerprint)
    throw InputError("-o",
                     "holds the results of a different study (the study or its base "
                     "device file changed): give another folder",
                     path.parent_path().string());
  if (!stored) {
    exec("BEGIN");
    put("fingerprint", fingerprint);
    put("study_file", study.text);
    put("base_device", study.base_device_name);
    for (const StudyInput& in : study.inputs) unit(in.path, named_si_unit(in.dimension));
    exec("COMMIT");
  }
}

StudyStore::~StudyStore() { sqlite3_close(db_); }

std::set<int> StudyStore::finished() {
  std::set<int> ids;
  Statement s(db_, std::string("SELECT id FROM ") + kPointsTable);
  while (s.step()) ids.insert(sqlite3_column_int(s.get(), 0));
  return ids;
}

void StudyStore::record(const StudyPoint& p, const PointResult& r) {
  std::string sql = std::string("INSERT INTO ") + kPointsTable + " VALUES (?, ?";
  const std::size_t n = 2 + p.input_values.size() + r.outputs.size() + 3;
  for (std::size_t k = 2; k < n; ++k) sql += ", ?";
  sql += ")";
  exec("BEGIN IMMEDIATE");
  {
    Statement s(db_, sql);
    int k = 1;
    sqlite3_bind_int(s.get(), k++, p.id);
    sqlite3_bind_text(s.get(), k++, r.status.c_str(), -1, SQLITE_TRANSIENT);
    for (double v : p.input_values) sqlite3_bind_double(s.get(), k++, v);
    for (const auto& v : r.outputs)
      v ? sqlite3_bind_double(s.get(), k++, *v) : sqlite3_bind_null(s.get(), k++);
    r.error.empty() ? sqlite3_bind_null(s.get(), k++)
                    : sqlite3_bind_text(s.get(), k++, r.error.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_double(s.get(), k++, r.wall_seconds);
    sqlite3_bind_text(s.get(), k++, kVersion, -1, SQLITE_STATIC);
    s.step();
  }
  for (std::size_t j = 0; j < r.outputs.size(); ++j)
    if (!r.output_units[j].empty()) unit(study_.outputs[j], r.output_units[j]);
  exec("COMMIT");
}

std::string StudyStore::csv() {
  std::map<std::string, std::string> units;
  {
    Statement s(db_, "SELECT name, unit FROM units");
    while (s.step())
      units[reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0))] =
          reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 1));
  }
  std::string text = "id,status";
  auto head = [&](const std::string& name) {
    const auto u = units.find(name);
    text += "," + name + (u != units.end() && u->second != "-" ? " [" + u->second + "]" : "");
  };
  for (const StudyInput& in : study_.inputs) head(in.path);
  for (const std::string& out : study_.outputs) head(out);
  text += ",error,wall_seconds [s],version\n";
  Statement s(db_, std::string("SELECT * FROM ") + kPointsTable + " ORDER BY id");
  const int columns = sqlite3_column_count(s.get());
  while (s.step()) {
    for (int c = 0; c < columns; ++c) {
      if (c > 0) text += ",";
      const int type = sqlite3_column_type(s.get(), c);
      if (type == SQLITE_NULL) continue;
      if (type == SQLITE_FLOAT)
        text += fmt::format("{:.10g}", sqlite3_column_double(s.get(), c));
      else if (type == SQLITE_INTEGER)
        text += std::to_string(sqlite3_column_int64(s.get(), c));
      else
        text += csv_field(reinterpret_cast<const char*>(sqlite3_column_text(s.get(), c)));
    }
    text += "\n";
  }
  return text;
}

std::vector<StoredPoint> StudyStore::points() {
  std::string sql = "SELECT id, status, error";
  for (const std::string& out : study_.outputs) sql += ", " + quoted(out);
  Statement s(db_, sql + std::string(" FROM ") + kPointsTable + " ORDER BY id");
  std::vector<StoredPoint> rows;
  while (s.step()) {
    StoredPoint p;
    p.id = sqlite3_column_int(s.get(), 0);
    p.status = reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 1));
    if (sqlite3_column_type(s.get(), 2) != SQLITE_NULL)
      p.error = reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 2));
    for (std::size_t j = 0; j < study_.outputs.size(); ++j) {
      const int c = 3 + static_cast<int>(j);
      p.outputs.push_back(sqlite3_column_type(s.get(), c) == SQLITE_NULL
                              ? std::optional<double>()
                              : std::optional<double>(sqlite3_column_double(s.get(), c)));
    }
    rows.push_back(std::move(p));
  }
  return rows;
}

std::vector<std::string> StudyStore::unreported_outputs() {
  std::vector<std::string> names;
  for (const std::string& out : study_.outputs) {
    Statement s(db_, "SELECT COUNT(" + quoted(out) + ") FROM " + kPointsTable);
    if (s.step() && sqlite3_column_int(s.get(), 0) == 0) names.push_back(out);
  }
  return names;
}

std::pair<int, int> StudyStore::counts() {
  Statement s(db_, std::string("SELECT status = 'ok', COUNT(*) FROM ") + kPointsTable +
                       " GROUP BY status = 'ok'");
  std::pair<int, int> c{0, 0};
  while (s.step())
    (sqlite3_column_int(s.get(), 0) ? c.first : c.second) = sqlite3_column_int(s.get(), 1);
  return c;
}

void StudyStore::exec(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string why = message ? message : "unknown error";
    sqlite3_free(message);
    throw WriteError(sqlite3_db_filename(db_, "main"), why + " (" + sql.substr(0, 60) + ")");
  }
}

std::optional<std::string> StudyStore::value(const std::string& key) {
  Statement s(db_, "SELECT value FROM study WHERE key = ?");
  sqlite3_bind_text(s.get(), 1, key.c_str(), -1, SQLITE_TRANSIENT);
  if (!s.step()) return std::nullopt;
  return std::string(reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0)));
}

void StudyStore::put(const std::string& key, const std::string& v) {
  Statement s(db_, "INSERT OR REPLACE INTO study VALUES (?, ?)");
  sqlite3_bind_text(s.get(), 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s.get(), 2, v.c_str(), -1, SQLITE_TRANSIENT);
  s.step();
}

void StudyStore::unit(const std::string& name, const std::string& u) {
  Statement s(db_, "INSERT OR IGNORE INTO units VALUES (?, ?)");
  sqlite3_bind_text(s.get(), 1, name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s.get(), 2, u.c_str(), -1, SQLITE_TRANSIENT);
  s.step();
}
/// The output folder: new, empty, or holding this study's store. Anything else
/// is a user's folder and is refused before any work.
void check_study_folder(const fs::path& dir) {
  if (!fs::exists(dir)) return;
  if (!fs::is_directory(dir))
    throw InputError("-o", "is a file, not a folder: give a folder for the study", dir.string());
  if (fs::exists(dir / "study.sqlite")) return;
  if (fs::directory_iterator(dir) != fs::directory_iterator())
    throw InputError("-o",
                     "is a folder with other files and no study.sqlite: a study writes only "
                     "into a new or empty folder, or resumes its own",
                     dir.string());
}

/// Writes text to path through a temporary beside it, so a killed run never
/// leaves a half-written file under the final name.
void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".partial";
  write_file(tmp, text);
  fs::rename(tmp, path);
}

OpenedStudy open_study(const Study& study, const std::vector<StudyPoint>& points,
                       const fs::path& output, SweepSummary& summary) {
  check_study_folder(output);
  fs::create_directories(output / "points");
  summary.points = static_cast<int>(points.size());
  summary.database = output / "study.sqlite";
  summary.table = output / "study.csv";
  OpenedStudy opened{std::make_unique<StudyStore>(summary.database, study), {}};
  const std::set<int> done = opened.store->finished();
  summary.already_done = static_cast<int>(done.size());
  for (const StudyPoint& p : points)
    if (!done.contains(p.id)) opened.todo.push_back(&p);
  return opened;
}

std::vector<std::string> StudyStore::output_units() {
  std::vector<std::string> units;
  for (const std::string& out : study_.outputs) {
    Statement s(db_, "SELECT unit FROM units WHERE name = ?");
    sqlite3_bind_text(s.get(), 1, out.c_str(), -1, SQLITE_TRANSIENT);
    units.push_back(s.step() ? reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0)) : "");
  }
  return units;
}

void close_study(const Study& study, StudyStore& store, SweepSummary& summary,
                 const fs::path& folder) {
  write_atomically(summary.table, store.csv());
  std::tie(summary.ok, summary.failed) = store.counts();
  summary.unreported_outputs = store.unreported_outputs();
  if (study.sampling == Sampling::grid) return;
  // A sampled study is a statement about its outputs' distribution.
  const std::vector<std::string> units = store.output_units();
  const std::vector<StoredPoint> points = store.points();
  std::vector<OutputSamples> samples;
  for (std::size_t j = 0; j < study.outputs.size(); ++j) {
    OutputSamples o{study.outputs[j], units[j], {}};
    for (const StoredPoint& p : points)
      if (p.status == "ok" && p.outputs[j]) o.values.push_back(*p.outputs[j]);
    if (!o.values.empty()) samples.push_back(std::move(o));
  }
  for (const OutputSamples& o : samples) summary.uncertainty.push_back(summarize_samples(o));
  write_uncertainty(samples, summary.uncertainty, study.name, folder);
}

}  // namespace microcomp::pipeline::study_store
