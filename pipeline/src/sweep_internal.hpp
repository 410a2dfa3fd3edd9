// Pieces of `microcomp sweep` shared by its thread and MPI drivers.
#pragma once

#include <string>
#include <vector>

#include "microcomp/pipeline/sweep.hpp"

namespace microcomp::pipeline::sweep_internal {

/// A point's result as one message between ranks, and back.
std::string to_message(int id, const PointResult& result);
PointResult from_message(const std::string& message, int& id);

/// Points run at once by `mpirun -np N`: every rank computes; rank 0 hands out
/// the ids (each worker holds two, so it never waits for rank 0's own point),
/// stores every result and writes the point files and study.csv.
SweepSummary run_across_ranks(const Study& study, const SweepOptions& options,
                              const std::vector<StudyPoint>& points);

}  // namespace microcomp::pipeline::sweep_internal
