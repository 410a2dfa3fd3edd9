// `microcomp simulate`: one operating point of the lumped compressor at its
// periodic steady state, with time traces of chamber pressures, valve lifts,
// valve flows, chamber volumes and the drive voltage over the recorded cycles.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "microcomp/lumped/compressor.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/plot.hpp"
#include "microcomp/pipeline/results.hpp"

namespace microcomp::pipeline {

/// Budgets of a trace: beyond them a run writes tens of megabytes and takes
/// minutes (about 200 bytes and one output step per row).
inline constexpr int kMaxTraceCycles = 1000;
inline constexpr int kMaxSamplesPerCycle = 20000;
inline constexpr long long kMaxTraceRows = 200000;

struct SimulateOptions {
  double back_pressure = 0.0;       // Pa gauge at the outlet
  std::optional<double> frequency;  // Hz for stage 1; the other stages keep their ratio to it
  int cycles = 2;                   // periodic cycles to record (>= 1)
  int samples_per_cycle = 400;      // (>= 8)
  bool navier_stokes = true;        // derive C_f / xi by Navier-Stokes, as extract does
  bool quiet = false;               // no progress of the deriving stages
};

/// The first column of the trace and of the phase map: how an earlier output of
/// the same command is recognised, so that a rerun may replace it.
inline constexpr std::string_view kTraceFirstColumn = "time [s]";
inline constexpr std::string_view kPhaseMapFirstColumn = "frequency_ratio [-]";

struct SimulateResult {
  lumped::Compressor compressor;    // the model it ran on (as extract builds it)
  lumped::OperatingPoint periodic;  // the periodic state the trace starts from
  Table trace;          // time [s], P per node [Pa], lift per valve [m], flow per valve [kg/s],
                        // volume per node [m^3], drive voltage per node [V] (0 for a plenum)
  std::string summary;  // the operating point, for the terminal
  std::vector<std::string> warnings;  // one line each, for stderr
  bool complete = true;               // every point solved (else exit 3 after writing)
};

/// trace.csv's table of a recorded trace: time [s], P per node [Pa], lift per
/// valve [m], flow per valve [kg/s], volume per node [m^3], drive voltage per
/// node [V] (0 for a plenum).
Table trace_table(const lumped::Trace& trace);

/// Throws InputError (bad options, missing lumped parameters, located in the
/// device file) and SolverError (a failed step or no periodic state).
SimulateResult run_simulate(const Device& device, const SimulateOptions& options);

/// Figure 4-28 for a two-stage device: the zero-flow pressure ratio with stage 2
/// at ratio * f1 and a phase offset against stage 1, each a max-pressure search
/// of the lumped model (points in parallel, deterministic).
struct PhaseMapOptions {
  bool navier_stokes = true;
  bool quiet = false;
  double stage1_frequency = 1000.0;                            // Hz
  std::vector<double> frequency_ratios = {1, 2, 3};            // f2 / f1 (> 0)
  std::vector<double> phases = {0.0, 3.14159265358979323846};  // rad, stage 2 minus stage 1
  lumped::SolverOptions solver;                                // of every periodic solve
};

/// phase_map.csv (frequency_ratio, phase_deg, max_pressure_ratio, max_pressure_rise [Pa],
/// pumps_forward, further crossings, periodic residuals, converged) and a printed
/// table. A point whose search did not converge is kept, marked converged = 0
/// with what it reached, and named in `warnings`; the result is then not
/// `complete`. Throws InputError unless the device has 2 stages.
SimulateResult run_phase_map(const Device& device, const PhaseMapOptions& options);

/// The pictures of a trace written as `csv_file` (a trace_table): STEM_pressure
/// (every node's pressure against time) and STEM_lift (every valve's lift), STEM
/// the file's stem.
std::vector<PlotSpec> trace_plots(const Table& trace, const std::string& csv_file);

/// The picture of a phase map written as `csv_file`: STEM, the zero-flow pressure
/// ratio against stage 2's phase, one curve per frequency ratio.
std::vector<PlotSpec> phase_map_plots(const Table& map, const std::string& csv_file);

}  // namespace microcomp::pipeline
