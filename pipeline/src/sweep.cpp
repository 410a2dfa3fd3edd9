#include "microcomp/pipeline/sweep.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/interrupt.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/output.hpp"
#include "microcomp/pipeline/version.hpp"
#include "study_store.hpp"
#include "sweep_internal.hpp"

namespace microcomp::pipeline {
namespace fs = std::filesystem;
using study_store::StudyStore;
using study_store::write_atomically;

void sweep_internal::run_on_threads(int threads, const std::function<void()>& work) {
  if (threads == 1) {
    work();
    return;
  }
  std::vector<std::thread> pool;
  std::mutex failure_mutex;
  std::exception_ptr failure;  // the first exception of any thread, rethrown after the join
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      omp_set_num_threads(1);
      try {
        work();
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    });
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

std::string point_file_name(int id) { return fmt::format("point-{:06d}.yaml", id); }

PointResult run_study_point(const Study& study, const StudyPoint& point,
                            const std::string& device_file_name) {
  const auto t0 = std::chrono::steady_clock::now();
  PointResult r;
  r.outputs.assign(study.outputs.size(), std::nullopt);
  r.output_units.assign(study.outputs.size(), "");
  try {
    const Device device = parse_device(point.device_text, device_file_name, study.base_dir);
    Progress quiet(false);
    const ExtractOutput out = run_extract(device, study.extract, quiet);
    // The outputs are parameters.json names, as the user asked for them: they
    // are picked from the named report, the one place those names live.
    for (const auto& [name, parameter] : out.parameters.entries()) {
      const auto it = std::find(study.outputs.begin(), study.outputs.end(), name);
      if (it == study.outputs.end()) continue;
      const auto j = static_cast<std::size_t>(it - study.outputs.begin());
      r.outputs[j] = parameter.value;
      r.output_units[j] = parameter.unit;
    }
    r.status = out.failure ? "incomplete" : "ok";
    if (out.failure) r.error = out.failure->stage + ": " + out.failure->error;
  } catch (const Interrupted&) {
    throw;  // the user stops the study, not this point
  } catch (const InputErrors& e) {
    r.status = "input_error";
    for (const InputError& p : e.problems())
      r.error += (r.error.empty() ? "" : "; ") + std::string(p.what());
  } catch (const InputError& e) {
    r.status = "input_error";
    r.error = e.what();
  } catch (const SolverError& e) {
    r.status = "solver_error";
    r.error = e.what();
  } catch (const std::exception& e) {
    // A defect of microcomp, not of the point: kept with its message, the study goes on.
    r.status = "internal_error";
    r.error = e.what();
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

SweepSummary run_sweep(const Study& study, const SweepOptions& options) {
  MICROCOMP_REQUIRE(options.threads >= 1, "--threads", "must be >= 1");
  // Ranks that do not know of each other would all write the same store.
  if (MpiSession::launched_by_mpirun() && !MpiSession::built_with_mpi())
    throw InputError("mpirun", "this microcomp was built without MPI: run one process (--threads)");
  return run_sweep(study, study_points(study), options);
}

std::vector<StoredPoint> read_stored_points(const Study& study, const fs::path& database) {
  StudyStore store(database, study);
  return store.points();
}

SweepSummary run_sweep(const Study& study, const std::vector<StudyPoint>& points,
                       const SweepOptions& options) {
  MICROCOMP_REQUIRE(options.threads >= 1, "--threads", "must be >= 1");
  if (options.mpi && options.mpi->size() > 1)
    return sweep_internal::run_across_ranks(study, options, points);
  SweepSummary summary;
  auto [opened_store, todo] = study_store::open_study(study, points, options.output, summary);
  StudyStore& store = *opened_store;

  std::mutex store_mutex;
  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{summary.already_done};
  std::exception_ptr failure;
  auto worker = [&] {
    for (std::size_t i = next++; i < todo.size(); i = next++) {
      const StudyPoint& p = *todo[i];
      try {
        const std::string file = point_file_name(p.id);
        write_atomically(options.output / "points" / file, p.device_text);
        const PointResult r = run_study_point(study, p, (fs::path("points") / file).string());
        std::lock_guard<std::mutex> lock(store_mutex);
        store.record(p, r);
        ++summary.run;
        if (options.on_point) options.on_point(++finished, summary.points);
      } catch (...) {
        std::lock_guard<std::mutex> lock(store_mutex);
        if (!failure) failure = std::current_exception();
        next = todo.size();  // a store that cannot be written stops the study
      }
    }
  };
  sweep_internal::run_on_threads(options.threads, worker);
  if (failure) std::rethrow_exception(failure);
  study_store::close_study(study, store, summary, options.output);
  return summary;
}

}  // namespace microcomp::pipeline
