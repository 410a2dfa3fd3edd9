// `microcomp design TARGET.yaml`: a bounded, derivative-free search (NLopt's
// subplex, multistart) over device inputs and the stage count for a compressor
// that meets a target: a pressure ratio P_out/P_in, at zero flow or while
// delivering a given flow. Each candidate runs the derivation chain (diaphragm,
// valve structure, and the stages the file does not skip) into the lumped model,
// then the lumped model's zero-flow pressure search (flow 0) or one periodic
// solve at the target back pressure (flow > 0). The answer: the best design,
// its margin, the inputs at a bound, the quasi-static limits of the design
// (the diaphragms' blocking pressure, the dead volume's compression ratio) and
// which of them binds, and, when the target is out of reach, what it would take.
// File format and method: docs/design.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "microcomp/pipeline/study.hpp"

namespace microcomp::pipeline {

/// What the design must reach.
struct DesignTarget {
  double pressure_ratio = 0.0;  // -, P_out / P_in (> 1), P_in the gas's ambient pressure
  double mass_flow = 0.0;       // kg/s delivered at that ratio; 0 = the zero-flow ratio
};

struct DesignSearch {
  int starts = 4;          // per stage count: the base device's values, then a Latin hypercube
  int evaluations = 30;    // per start (NLopt maxeval)
  std::uint64_t seed = 1;  // of the starts' Latin hypercube
};

struct Design {
  Study space;  // base device, skipped stages, bounded inputs (SI)
  std::string name;
  DesignTarget target;
  std::vector<int> stage_counts;  // searched in this order; empty = the base device's
  DesignSearch search;
};

/// Reads and checks a design file: every problem with its file:line:column, all at once.
Design read_design(const std::filesystem::path& path);
Design parse_design(std::string_view yaml_text, const std::string& display_name,
                    const std::filesystem::path& base_dir);

/// The device text with n stages: extra stages copy the last (without an inlet
/// valve: the stage before feeds them) and are named stage<k>; interconnects
/// follow (one per gap, copies of the last, default config A).
std::string with_stage_count(const std::string& device_text, int stages);

/// A candidate's device text: the base device at `stages` stages with every input's
/// SI value `si[j]` written at its path, in its unit. An input of a stage this count
/// does not have (`stages[2]...` with two stages) is left out: it changes nothing.
std::string candidate_device(const Design& d, int stages, const std::vector<double>& si);

/// The quasi-static limits of a design, per stage j: the blocking pressure
/// P_b = C_E U_a / C_P (the rise at which the chamber pressure cancels the
/// stroke) and the dead volume's zero-flow ratio ((V_s + V_d)/V_d)^n (Eq. 4-1);
/// over the stages, the ceilings 1 + sum P_b / P0 and prod r_j.
struct DesignLimits {
  std::vector<double> blocking_pressure;  // Pa, per stage (0: a constant-stroke stage)
  std::vector<double> dead_volume_ratio;  // -, per stage
  std::vector<double> stroke_volume;      // m^3, per stage, quasi-static peak to peak
  double polytropic_index = 1.0;          // n of the gas
  double ambient_pressure = 0.0;          // Pa, P0 = P_in
  double blocking_ceiling = 0.0;          // -, 1 + sum P_b / P0
  double dead_volume_ceiling = 0.0;       // -, prod of the stage ratios
};

/// One candidate the search ran.
struct DesignEvaluation {
  int start = 0;  // which start of its stage count
  int stages = 0;
  std::vector<double> inputs;  // SI, in the order of Design::space.inputs
  bool ok = false;
  std::string error;            // why the candidate failed (bad geometry, no periodic state)
  double pressure_ratio = 0.0;  // zero-flow search: the maximum ratio
  double mass_flow = 0.0;       // kg/s at the target ratio (flow target)
  double margin = 0.0;          // achieved / required - 1: >= 0 meets the target
  DesignLimits limits;          // of this candidate's lumped model (ok only)
};

struct DesignResult {
  std::vector<DesignEvaluation> evaluations;  // by stage count, start, then order
  std::vector<DesignEvaluation> best_by_stages;
  DesignEvaluation best;    // the fewest stages that meet the target, else the best margin
  std::string best_device;  // its device file text
  bool feasible = false;
  std::string active_limit;                     // the binding one of best.limits, in words
  std::vector<std::string> inputs_at_bounds;    // "stages[*].drive.frequency at its upper bound"
  std::vector<std::string> what_it_would_take;  // when out of reach
};

struct DesignOptions {
  int threads = 1;  // starts run at once, each on one core
  std::function<void(int done, int total)> on_evaluation{};
};

/// Runs the search. Throws InputError for a base device the chain cannot take.
DesignResult run_design(const Design& design, const DesignOptions& options);

/// design.json (target, best, margin, limits, active constraint, per stage
/// count), design_evaluations.csv (every candidate) and best_device.yaml.
void write_design_results(const Design& design, const DesignResult& result,
                          const std::filesystem::path& folder);

/// What the terminal shows: best design, margin, limits, what it would take.
std::string format_design_summary(const Design& design, const DesignResult& result);

}  // namespace microcomp::pipeline
