// `microcomp extract`: a device in, every derived parameter out.
//
// run_extract() computes in memory (nothing touches the disk), stage by stage:
//   theory      zero-flow pressure ratios per stage and in total (Eq. 4-1/4-5/4-24)
//   diaphragm   C_E, C_P (Eq. 3-2), modes, harmonic response (plate FE + CLPT)
//   valve flow  lubrication pressure-flow curves of each valve (Eq. 3-19 to 3-27)
//   loss factors Navier-Stokes xi1, xi2 at the working gap (Eq. 3-22 to 3-24)
//   performance lumped compressor: max pressure rise, max flow, performance curve
// and later issues add their stages (diaphragm, valve, lumped, ...).
// write_extract_results() then writes parameters.json, the CSV tables and their
// plots into a ResultsDirectory, which the caller commits.
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "microcomp/lumped/compressor.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/output.hpp"
#include "microcomp/pipeline/plot.hpp"
#include "microcomp/pipeline/progress.hpp"
#include "microcomp/pipeline/results.hpp"

namespace microcomp::pipeline {

/// What extract runs. A stage is left out only by these switches (the command
/// line's --skip), never by a side effect of the device file: a valve whose
/// initial_gap is 0 has no film for the fluid-structure stage, and that is an
/// input error unless the stage is skipped.
struct ExtractOptions {
  bool plots = true;            // render PNG/SVG with gnuplot (skipped with a warning if absent)
  bool navier_stokes = true;    // loss factors at the working gap (a few seconds)
  bool fluid_structure = true;  // valve plate under the Reynolds film: zeta, film load, curves
  bool lumped = true;           // the lumped compressor (performance curve, sweeps)
  /// Whether what is reported so far is all the caller needs (a study: every
  /// output it keeps): asked after each stage, and once it says yes the later
  /// stages are left out (said in a note). Empty: every stage the switches choose.
  std::function<bool(const ParameterSet&)> reported_enough{};
};

/// A stage that failed after the earlier ones had produced their results.
struct ExtractFailure {
  std::string stage;
  std::string error;
};

struct ExtractOutput {
  ParameterSet parameters;
  /// Every input of the lumped model: component, quantity, value, unit, source, reason.
  nlohmann::ordered_json lumped_inputs = nlohmann::ordered_json::array();
  /// The compressor the lumped stage integrated (absent if it did not run).
  std::optional<lumped::Compressor> lumped_model;
  /// Set when a late stage failed: the results are incomplete and say so.
  std::optional<ExtractFailure> failure;
  std::vector<Table> tables;
  std::vector<PlotSpec> plots;
  /// Other files (VTU fields, ...): a name and the function that writes its content.
  std::vector<std::pair<std::string, std::function<void(std::ostream&)>>> files;
  std::vector<std::string> notes;     // printed after the summary table
  std::vector<std::string> warnings;  // printed with the summary, never fatal
};

/// Checks that every lumped input will be derived or given (one InputError naming
/// all that will not), then runs every extraction stage on the device. Library
/// InputErrors come back with the device file's location of the field attached.
/// A failure of the lumped stage is kept in `failure`, with everything before it.
ExtractOutput run_extract(const Device& device, const ExtractOptions& options, Progress& progress);

/// Writes parameters.json, the tables and (if options.plots) the plots.
void write_extract_results(const Device& device, const ExtractOutput& output,
                           const ExtractOptions& options, const ResultsDirectory& folder,
                           const std::string& version);

/// The human-readable summary `extract` prints: one line per parameter.
std::string format_summary(const Device& device, const ExtractOutput& output);

}  // namespace microcomp::pipeline
