// Pieces of `microcomp sweep` shared by its thread and MPI drivers.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "microcomp/pipeline/sweep.hpp"

namespace microcomp::pipeline::sweep_internal {

/// Runs `work` once on each of `threads` threads (on the calling thread for 1)
/// and waits for all. With more than one, each thread runs its solvers on one
/// core: points in parallel, each with a result that does not depend on how
/// many run beside it. The first exception a thread throws is rethrown once all
/// have finished (the others run to their end).
void run_on_threads(int threads, const std::function<void()>& work);

/// A point's result as one message between ranks, and back.
std::string to_message(int id, const PointResult& result);
PointResult from_message(const std::string& message, int& id);

/// Points run at once by `mpirun -np N`: every rank computes; rank 0 hands out
/// the ids (each worker holds two, so it never waits for rank 0's own point),
/// stores every result and writes the point files and study.csv.
SweepSummary run_across_ranks(const Study& study, const SweepOptions& options,
                              const std::vector<StudyPoint>& points);

}  // namespace microcomp::pipeline::sweep_internal
