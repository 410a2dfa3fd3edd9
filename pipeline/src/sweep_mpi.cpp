#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "microcomp/core/errors.hpp"
#include "study_store.hpp"
#include "sweep_internal.hpp"

#ifdef MICROCOMP_HAVE_MPI
#include <mpi.h>
#endif

namespace microcomp::pipeline {

bool MpiSession::launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

bool MpiSession::built_with_mpi() {
#ifdef MICROCOMP_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiSession::MpiSession([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
#ifdef MICROCOMP_HAVE_MPI
  if (!launched_by_mpirun()) return;
  int provided = 0;
  // Only the main thread calls MPI (the solvers' OpenMP threads never do).
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  initialized_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

MpiSession::~MpiSession() {
#ifdef MICROCOMP_HAVE_MPI
  if (initialized_) MPI_Finalize();
#endif
}

namespace sweep_internal {

std::string to_message(int id, const PointResult& r) {
  nlohmann::json j;
  j["id"] = id;
  j["status"] = r.status;
  j["error"] = r.error;
  j["wall_seconds"] = r.wall_seconds;
  j["units"] = r.output_units;
  nlohmann::json outputs = nlohmann::json::array();
  for (const auto& v : r.outputs) outputs.push_back(v ? nlohmann::json(*v) : nlohmann::json());
  j["outputs"] = outputs;
  // Doubles print as the shortest text that reads back to the same double, so
  // rank 0 stores exactly what the worker computed; text that is not UTF-8 (a
  // solver message quoting bytes) is replaced rather than thrown on.
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

PointResult from_message(const std::string& message, int& id) {
  const nlohmann::json j = nlohmann::json::parse(message);
  PointResult r;
  id = j.at("id").get<int>();
  r.status = j.at("status").get<std::string>();
  r.error = j.at("error").get<std::string>();
  r.wall_seconds = j.at("wall_seconds").get<double>();
  r.output_units = j.at("units").get<std::vector<std::string>>();
  for (const auto& v : j.at("outputs"))
    r.outputs.push_back(v.is_null() ? std::optional<double>()
                                    : std::optional<double>(v.get<double>()));
  return r;
}

#ifdef MICROCOMP_HAVE_MPI
namespace {

constexpr int kTaskTag = 1, kResultTag = 2;
constexpr int kStop = -1;
constexpr int kTasksPerWorker = 2;  // one running, one waiting: a worker never idles on rank 0

void send_task(int worker, int id) { MPI_Send(&id, 1, MPI_INT, worker, kTaskTag, MPI_COMM_WORLD); }

/// Workers (rank > 0): run the ids rank 0 sends until it sends kStop.
void work(const Study& study, const std::vector<StudyPoint>& points) {
  int ready = 0;
  MPI_Bcast(&ready, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ready) throw InputError("", "rank 0 could not open the study (its message says why)");
  for (;;) {
    int id = kStop;
    MPI_Recv(&id, 1, MPI_INT, 0, kTaskTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (id == kStop) return;
    const StudyPoint& p = points.at(static_cast<std::size_t>(id));
    const std::string file = (std::filesystem::path("points") / point_file_name(id)).string();
    const std::string m = to_message(id, run_study_point(study, p, file));
    MPI_Send(m.data(), static_cast<int>(m.size()), MPI_CHAR, 0, kResultTag, MPI_COMM_WORLD);
  }
}

/// Rank 0's bookkeeping: which ids remain, what each worker holds.
class Coordinator {
 public:
  Coordinator(const Study& study, const SweepOptions& options, std::vector<const StudyPoint*> todo,
              study_store::StudyStore& store, SweepSummary& summary, int ranks)
      : study_(study),
        options_(options),
        todo_(std::move(todo)),
        store_(store),
        summary_(summary),
        held_(static_cast<std::size_t>(ranks), 0),
        stopped_(static_cast<std::size_t>(ranks), false) {}

  /// Rank 0 computes points on a thread of its own while this (the main, the
  /// only MPI) thread answers the workers: a worker never waits for rank 0 to
  /// finish a point. The main thread polls every few milliseconds instead of
  /// blocking in MPI, whose blocking calls spin and would take the core from
  /// rank 0's own point.
  void run() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (int w = 1; w < int(held_.size()); ++w)
        for (int k = 0; k < kTasksPerWorker; ++k) hand_out(w);
    }
    std::thread local([this] { compute_locally(); });
    try {
      while (!finished()) {
        if (!drain()) std::this_thread::sleep_for(std::chrono::milliseconds(kPollMilliseconds));
      }
    } catch (...) {
      abandon();
      local.join();
      throw;
    }
    local.join();
    if (local_failure_) std::rethrow_exception(local_failure_);
    for (int w = 1; w < int(held_.size()); ++w) stop(w);
  }

  /// After a failure on rank 0: every worker is told to stop (main thread only).
  void stop_all() {
    for (int w = 1; w < int(held_.size()); ++w) stop(w);
  }

 private:
  static constexpr int kPollMilliseconds = 2;

  /// rank 0's own points, one at a time on one core.
  void compute_locally() {
    omp_set_num_threads(1);
    try {
      for (;;) {
        const StudyPoint* p = nullptr;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (next_ >= todo_.size()) break;
          p = todo_[next_++];
          prepare(*p);
        }
        const PointResult r = run_study_point(study_, *p, display_name(p->id));
        std::lock_guard<std::mutex> lock(mutex_);
        store(*p, r);
      }
    } catch (...) {
      local_failure_ = std::current_exception();
      abandon();
    }
    local_done_ = true;
  }
  /// No more points are handed out (a failure on rank 0).
  void abandon() {
    std::lock_guard<std::mutex> lock(mutex_);
    next_ = todo_.size();
  }
  bool finished() {
    std::lock_guard<std::mutex> lock(mutex_);
    return local_done_ && next_ >= todo_.size() &&
           std::none_of(held_.begin(), held_.end(), [](int h) { return h > 0; });
  }

  static std::string display_name(int id) {
    return (std::filesystem::path("points") / point_file_name(id)).string();
  }
  void prepare(const StudyPoint& p) {
    study_store::write_atomically(options_.output / "points" / point_file_name(p.id),
                                  p.device_text);
  }
  void store(const StudyPoint& p, const PointResult& r) {
    store_.record(p, r);
    ++summary_.run;
    if (options_.on_point) options_.on_point(summary_.already_done + summary_.run, summary_.points);
  }
  void hand_out(int w) {
    if (next_ >= todo_.size()) {
      if (held_[w] == 0) stop(w);
      return;
    }
    const StudyPoint& p = *todo_[next_++];
    prepare(p);
    send_task(w, p.id);
    ++held_[w];
  }
  void stop(int w) {
    if (stopped_[w]) return;
    send_task(w, kStop);
    stopped_[w] = true;
  }
  /// Stores every result waiting and refills its worker; false if there was none.
  bool drain() {
    bool any = false;
    for (;;) {
      MPI_Status status;
      int waiting = 0;
      MPI_Iprobe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &waiting, &status);
      if (!waiting) return any;
      any = true;
      int size = 0;
      MPI_Get_count(&status, MPI_CHAR, &size);
      std::string m(static_cast<std::size_t>(size), '\0');
      MPI_Recv(m.data(), size, MPI_CHAR, status.MPI_SOURCE, kResultTag, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      int id = 0;
      const PointResult r = from_message(m, id);
      std::lock_guard<std::mutex> lock(mutex_);
      --held_[status.MPI_SOURCE];
      store(*by_id(id), r);
      hand_out(status.MPI_SOURCE);
    }
  }
  const StudyPoint* by_id(int id) const {
    for (const StudyPoint* p : todo_)
      if (p->id == id) return p;
    throw std::logic_error("a worker returned a point it was not given");
  }

  const Study& study_;
  const SweepOptions& options_;
  std::vector<const StudyPoint*> todo_;
  study_store::StudyStore& store_;
  SweepSummary& summary_;
  // Shared by the main thread and rank 0's compute thread, under mutex_: the
  // next point, what each worker holds, the store and the progress callback.
  std::mutex mutex_;
  std::size_t next_ = 0;
  std::vector<int> held_;
  std::vector<bool> stopped_;
  std::atomic<bool> local_done_{false};
  std::exception_ptr local_failure_;
};

}  // namespace

SweepSummary run_across_ranks(const Study& study, const SweepOptions& options,
                              const std::vector<StudyPoint>& points) {
  // Every rank computes one point at a time on one core: a point's numbers do
  // not depend on the rank that ran it.
  omp_set_num_threads(1);
  SweepSummary summary;
  summary.points = static_cast<int>(points.size());
  if (options.mpi->rank() != 0) {
    work(study, points);
    return summary;
  }
  study_store::OpenedStudy opened;
  int ready = 0;
  try {
    opened = study_store::open_study(study, points, options.output, summary);
    ready = 1;
  } catch (...) {
    MPI_Bcast(&ready, 1, MPI_INT, 0, MPI_COMM_WORLD);
    throw;
  }
  MPI_Bcast(&ready, 1, MPI_INT, 0, MPI_COMM_WORLD);
  Coordinator coordinator(study, options, std::move(opened.todo), *opened.store, summary,
                          options.mpi->size());
  try {
    coordinator.run();
  } catch (...) {
    coordinator.stop_all();
    throw;
  }
  study_store::close_study(study, *opened.store, summary, options.output);
  return summary;
}
#else
SweepSummary run_across_ranks(const Study&, const SweepOptions&, const std::vector<StudyPoint>&) {
  throw InputError("mpirun", "this microcomp was built without MPI: run one process (--threads)");
}
#endif

}  // namespace sweep_internal
}  // namespace microcomp::pipeline
