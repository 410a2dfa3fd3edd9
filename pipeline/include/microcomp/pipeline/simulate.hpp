// `microcomp simulate`: one operating point of the lumped compressor at its
// periodic steady state, with time traces of chamber pressures, valve lifts and
// valve flows over the recorded cycles.
#pragma once

#include <optional>
#include <string>

#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/results.hpp"

namespace microcomp::pipeline {

struct SimulateOptions {
  double back_pressure = 0.0;       // Pa gauge at the outlet
  std::optional<double> frequency;  // Hz for stage 1; the other stages keep their ratio to it
  int cycles = 2;                   // periodic cycles to record (>= 1)
  int samples_per_cycle = 400;      // (>= 8)
};

struct SimulateResult {
  Table trace;          // time [s], P per node [Pa], lift per valve [m], flow per valve [kg/s]
  std::string summary;  // the operating point, for the terminal
};

/// Throws InputError (bad options, missing lumped parameters, located in the
/// device file) and SolverError (a failed step or no periodic state).
SimulateResult run_simulate(const Device& device, const SimulateOptions& options);

}  // namespace microcomp::pipeline
