// `microcomp sensitivity DEVICE`: normalised local sensitivities
//   S = d ln y / d ln x
// of chosen outputs y with respect to every geometric, material and drive
// input x of a device, by central differences through the whole extract chain:
//   S(h) = [ln|y(x(1+h))| - ln|y(x(1-h))|] / [ln(1+h) - ln(1-h)],
// at the step h and at h/2. For a smooth output the two agree to O(h^2); where
// they do not (a mesh that changes topology, a solver tolerance, a switch in
// the model) the coefficient is flagged, not trusted. The points run as a
// design study (sweep.hpp): threads or MPI ranks, a store that resumes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "microcomp/pipeline/study.hpp"
#include "microcomp/pipeline/sweep.hpp"

namespace microcomp::pipeline {

/// The outputs `sensitivity` ranks by default: the performance-curve end
/// points, the best efficiency and the best frequency for pressure.
const std::vector<std::string>& default_sensitivity_outputs();

struct SensitivityOptions {
  std::vector<std::string> outputs = default_sensitivity_outputs();
  double step = 0.05;             // h, relative; the check uses h/2 as well
  std::vector<std::string> only;  // input path prefixes to keep ("valves[0]"); empty = all
  ExtractOptions extract;         // stages (plots are never drawn per point)
  SweepOptions sweep;             // folder, threads, MPI
};

/// One coefficient: output y with respect to input x.
struct Sensitivity {
  std::string input, output;
  double input_value = 0.0, output_value = 0.0;  // at the base point, SI
  double coefficient = 0.0;                      // S(h)
  double coefficient_half_step = 0.0;            // S(h/2)
  /// |S(h) - S(h/2)| <= max(0.01 |S(h/2)|, 1e-3): the two steps agree.
  bool steps_agree = false;
  std::string note;  // why there is no coefficient ("the output is 0 at the base")
};

struct SensitivityResult {
  std::vector<Sensitivity> coefficients;  // by output, then by |S| descending
  SweepSummary sweep;
};

/// The device text with every built-in material name replaced by its properties
/// inline, so they can be perturbed like any other value.
std::string with_inline_materials(const std::string& device_text);

/// The inputs of a device a sensitivity perturbs: every non-zero dimensional
/// value (and Poisson's ratio, loss tangent) under diaphragm, valves and
/// stages, except counts, names, mesh sizes, angles, pinned lumped values and
/// planform outline vertices.
std::vector<std::string> sensitivity_inputs(const std::string& device_text);

/// Runs the base point and the four perturbed points of every input, and the
/// coefficients. device_text as loaded; base_dir for its relative paths.
SensitivityResult run_sensitivity(const std::string& device_text, const std::string& device_name,
                                  const std::filesystem::path& base_dir,
                                  const SensitivityOptions& options);

/// Writes folder/sensitivity.csv (every coefficient, ranked per output, SI
/// values) and per output a ranked bar chart tornado_<output>.csv/.png/.svg.
void write_sensitivity_results(const SensitivityResult& result,
                               const std::filesystem::path& folder);

/// What the command prints: per output the inputs ranked by |S|, the largest ten.
std::string format_sensitivity_summary(const SensitivityResult& result);

}  // namespace microcomp::pipeline
