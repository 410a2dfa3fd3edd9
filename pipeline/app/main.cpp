// microcomp: geometry to performance curve for piezo micro gas compressors.
//
//   microcomp extract [DEVICE] [-o DIR]   derive every parameter of a device
//   microcomp validate [-o DIR]           run every validation case
//   microcomp simulate [DEVICE] [--back-pressure P] [--frequency F] [--trace FILE]
//   microcomp phase-map TWO_STAGE_DEVICE [--f1 F] [--ratios ..] [--phases ..]
//   microcomp loss-factors [DEVICE] [--heights ..] [--pressures ..] [-o DIR]
//   microcomp mesh [DEVICE] [-o DIR]      planform meshes (VTU) and their quality
//   microcomp fit KIND DATA.csv [--device DEVICE] [-o DIR]   fits with 1-sigma
//   microcomp help | --version
//
// Exit codes: 0 success; 1 a validation case failed; 2 bad input (the message
// names file:line:column and field); 3 a solver failed, or its results could not be
// written (the message names the file; nothing half-written is left); 4 internal error;
// 5 a calibration (fit) converged but does not reproduce its data.
#include <fmt/format.h>
#include <glog/logging.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <regex>
#include <thread>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/memory.hpp"
#include "microcomp/pipeline/design.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/fit_command.hpp"
#include "microcomp/pipeline/loss_factors.hpp"
#include "microcomp/pipeline/output.hpp"
#include "microcomp/pipeline/planform_meshes.hpp"
#include "microcomp/pipeline/plot.hpp"
#include "microcomp/pipeline/results.hpp"
#include "microcomp/pipeline/sensitivity.hpp"
#include "microcomp/pipeline/simulate.hpp"
#include "microcomp/pipeline/sweep.hpp"
#include "microcomp/pipeline/units.hpp"
#include "microcomp/pipeline/validation.hpp"
#include "microcomp/pipeline/version.hpp"

namespace mp = microcomp::pipeline;

namespace {

constexpr int kExitValidationFailed = 1;
constexpr int kExitInputError = 2;
constexpr int kExitSolverError = 3;
constexpr int kExitInternal = 4;

constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 a validation case failed, 2 bad input, 3 a solve or a write failed, "
    "4 internal error, 5 a calibration does not reproduce its data.";

/// The --help footer of a subcommand: its own examples and the exit codes.
std::string subcommand_footer(const std::string& name) {
  static const std::map<std::string, std::string> examples = {
      {"extract", "  microcomp extract my-device.yaml -o out --no-navier-stokes"},
      {"loss-factors",
       "  microcomp loss-factors --heights '5 um' '10 um' --pressures '1 kPa' '5 kPa'"},
      {"mesh", "  microcomp mesh my-device.yaml -o meshes"},
      {"validate", "  microcomp validate -o report"},
      {"simulate",
       "  microcomp simulate --frequency '1 kHz' --back-pressure '5 kPa' --trace t.csv"},
      {"fit", "  microcomp fit ring-down validation/examples/fit/ring_down.csv -o fit"},
      {"phase-map", "  microcomp phase-map validation/devices/le-two-stage.yaml --f1 '1 kHz'"},
      {"sweep",
       "  microcomp sweep validation/studies/diaphragm-thickness.yaml -o study --threads 2"},
      {"sensitivity", "  microcomp sensitivity --inputs valves[0] diaphragm.layers[0] -o sens"},
      {"design", "  microcomp design validation/designs/built-in-frequency.yaml -o design"},
      {"help", "  microcomp help"}};
  const auto it = examples.find(name);
  return (it == examples.end() ? std::string() : "Example:\n" + it->second + "\n") + kExitCodesHelp;
}

constexpr const char* kForceFolderHelp =
    "Replace a non-empty folder at -o that microcomp did not write (never a file)";

struct SensitivityArgs {
  std::string device;
  std::string output;
  std::vector<std::string> outputs;  // parameters.json names; empty: the defaults
  std::vector<std::string> inputs;   // path prefixes; empty: all
  std::vector<std::string> skip;
  double step = 0.05;
  int threads = 0;
  bool quiet = false;
};

struct DesignArgs {
  std::string target;
  std::string output;
  int threads = 0;  // 0: one per core
  bool quiet = false;
  bool force = false;
};

struct SweepArgs {
  std::string study;
  std::string output;
  int threads = 0;  // 0: one per core
  bool quiet = false;
};

struct ExtractArgs {
  std::string device;
  std::string output;
  bool quiet = false;
  bool no_plots = false;
  bool no_navier_stokes = false;
  std::vector<std::string> skip;  // stages left out (--skip)
  bool force = false;
};

struct LossFactorArgs {
  std::string device;
  std::string output;
  std::vector<std::string> heights, pressures;
  std::string outlet_length;
  double flow_tolerance = microcomp::cfd::ValveFlowOptions{}.flow_tolerance;
  int max_adaptations = microcomp::cfd::ValveFlowOptions{}.max_adaptations;
  bool quiet = false;
  bool force = false;
};

struct SimulateArgs {
  std::string device;
  std::string back_pressure = "0 Pa";
  std::string frequency;
  int cycles = 2;
  int samples = 400;
  std::string trace;
  bool force = false;
  bool no_navier_stokes = false;
  bool quiet = false;
  bool no_plots = false;
};

struct PhaseMapArgs {
  std::string device;
  std::string f1 = "1 kHz";
  std::vector<double> ratios = {1, 2, 3};
  std::vector<double> phases_deg = {0, 180};
  std::string output = "phase_map.csv";
  bool force = false;
  bool no_plots = false;
};

struct MeshArgs {
  std::string device;
  std::string output;
  bool force = false;
};

struct ValidateArgs {
  std::string output = "results/validation";
  bool quiet = false;
  bool force = false;
};

/// The stages of extract a --skip list (and --no-navier-stokes) leaves in.
mp::ExtractOptions extract_options(const std::vector<std::string>& skip, bool no_navier_stokes) {
  auto skipped = [&](const char* stage) {
    return std::find(skip.begin(), skip.end(), stage) != skip.end();
  };
  mp::ExtractOptions options;
  options.navier_stokes = !no_navier_stokes && !skipped("navier-stokes");
  options.fluid_structure = !skipped("valve-fluid-structure");
  options.lumped = !skipped("lumped");
  return options;
}

/// The results folder of a command: -o if given, else results/<default_name>.
/// The output is checked (and its work folder made) before any computation.
std::filesystem::path output_folder(const std::string& option_value,
                                    const std::string& default_name) {
  return option_value.empty() ? std::filesystem::path("results") / default_name
                              : std::filesystem::path(option_value);
}

int run_extract_command(const ExtractArgs& args) {
  const mp::Device device =
      args.device.empty() ? mp::default_device() : mp::load_device(args.device);
  const std::filesystem::path out_dir = output_folder(args.output, device.name);
  mp::ResultsDirectory folder(out_dir, {.option = "-o", .command = "extract", .force = args.force});
  mp::Progress progress = mp::Progress::for_terminal(args.quiet);
  mp::ExtractOptions options = extract_options(args.skip, args.no_navier_stokes);
  options.plots = !args.no_plots;
  const mp::ExtractOutput output = mp::run_extract(device, options, progress);

  mp::write_extract_results(device, output, options, folder, microcomp::kVersion);
  folder.commit();
  std::cout << mp::format_summary(device, output)
            << fmt::format("\nresults: {}/parameters.json (+ {} tables){}\n", out_dir.string(),
                           output.tables.size(), output.failure ? ", INCOMPLETE" : "");
  if (output.failure) {
    std::cerr << "microcomp: solver failed in the " << output.failure->stage
              << " stage: " << output.failure->error << " (the results before it are in "
              << out_dir.string() << ")\n";
    return kExitSolverError;
  }
  return 0;
}

int run_sweep_command(const SweepArgs& args, const mp::MpiSession& mpi) {
  const mp::Study study = mp::read_study(args.study);
  mp::SweepOptions options;
  options.mpi = &mpi;
  options.output = output_folder(args.output, study.name);
  options.threads =
      args.threads > 0 ? args.threads : std::max(1, int(std::thread::hardware_concurrency()));
  mp::Progress progress = mp::Progress::for_terminal(args.quiet || mpi.rank() > 0);
  progress.begin("sweep " + study.name);
  options.on_point = progress.counter("points");
  const mp::SweepSummary s = mp::run_sweep(study, options);
  progress.end();
  if (mpi.size() > 1)
    std::cout << fmt::format("{} MPI ranks, one point at a time each\n", mpi.size());
  std::cout << fmt::format(
      "study {}: {} points, {} run now ({} were done before), {} ok, {} with an error\n"
      "results: {} (one row per point), {}\n",
      study.name, s.points, s.run, s.already_done, s.ok, s.failed, s.database.string(),
      s.table.string());
  if (!s.uncertainty.empty())
    std::cout << mp::format_uncertainty(s.uncertainty)
              << fmt::format("summaries: {} (histogram_*.csv and plots beside it)\n",
                             (options.output / "uncertainty.csv").string());
  for (const std::string& name : s.unreported_outputs)
    std::cerr << "warning: no point reported output '" << name
              << "': not a parameters.json name of these points (misspelt, or the output of a "
                 "skipped stage); its column is empty\n";
  return 0;
}

int run_design_command(const DesignArgs& args) {
  const mp::Design design = mp::read_design(args.target);
  const std::filesystem::path out_dir = output_folder(args.output, design.name);
  mp::ResultsDirectory folder(out_dir, {.option = "-o", .command = "design", .force = args.force});
  mp::DesignOptions options;
  options.threads =
      args.threads > 0 ? args.threads : std::max(1, int(std::thread::hardware_concurrency()));
  mp::Progress progress = mp::Progress::for_terminal(args.quiet);
  progress.begin("design " + design.name);
  options.on_evaluation = progress.counter("evaluations (at most)");
  const mp::DesignResult r = mp::run_design(design, options);
  progress.end();
  mp::write_design_results(design, r, folder.path(""));
  folder.commit();
  std::cout << mp::format_design_summary(design, r)
            << fmt::format("results: {} (design.json, design_evaluations.csv, best_device.yaml)\n",
                           out_dir.string());
  return 0;
}

int run_sensitivity_command(const SensitivityArgs& args, const mp::MpiSession& mpi) {
  const bool builtin = args.device.empty();
  const mp::Device device = builtin ? mp::default_device() : mp::load_device(args.device);
  mp::SensitivityOptions options;
  if (!args.outputs.empty()) options.outputs = args.outputs;
  options.only = args.inputs;
  options.step = args.step;
  options.extract = extract_options(args.skip, false);
  options.sweep.output = output_folder(args.output, device.name + "-sensitivity");
  options.sweep.threads =
      args.threads > 0 ? args.threads : std::max(1, int(std::thread::hardware_concurrency()));
  options.sweep.mpi = &mpi;
  mp::Progress progress = mp::Progress::for_terminal(args.quiet || mpi.rank() > 0);
  progress.begin("sensitivity " + device.name);
  options.sweep.on_point = progress.counter("points");
  const std::filesystem::path base_dir =
      builtin || std::filesystem::path(args.device).parent_path().empty()
          ? std::filesystem::path(".")
          : std::filesystem::path(args.device).parent_path();
  const mp::SensitivityResult r =
      mp::run_sensitivity(device.text, device.source, base_dir, options);
  progress.end();
  if (mpi.rank() > 0) return 0;
  mp::write_sensitivity_results(r, options.sweep.output);
  std::cout << mp::format_sensitivity_summary(r)
            << fmt::format("results: {}/sensitivity.csv, {} (one row per point)\n",
                           options.sweep.output.string(), r.sweep.database.string());
  return 0;
}

/// A command-line quantity with its unit ("5 kPa"); errors name the option.
double option_quantity(const std::string& text, const mp::Dimension& d, const std::string& option) {
  try {
    return mp::parse_quantity_as(text, d);
  } catch (const microcomp::InputError& e) {
    throw microcomp::InputError(option, e.message(), "command line");
  }
}

/// The pictures of a table just written at `csv`, drawn beside it (render_plot
/// keeps any picture microcomp did not write). The table is the result, already
/// complete: a picture that cannot be written to the end (a full disk) is removed
/// with its script and said, not left cut, and the command still succeeds.
void draw_beside(const std::filesystem::path& csv, const mp::Table& table,
                 std::vector<mp::PlotSpec> (*plots)(const mp::Table&, const std::string&)) {
  const std::filesystem::path folder = csv.parent_path().empty() ? "." : csv.parent_path();
  for (const mp::PlotSpec& p : plots(table, csv.filename().string())) {
    try {
      mp::render_plot(p, folder);
    } catch (const microcomp::WriteError& e) {
      std::error_code ignored;
      for (const char* ext : {".gp", ".png", ".svg"})
        std::filesystem::remove(folder / (p.name + ext), ignored);
      std::cerr << "microcomp: warning: " << (folder / p.name).string()
                << ".png not drawn: " << e.what() << "\n";
    }
  }
}

int run_simulate_command(const SimulateArgs& args) {
  const mp::Device device =
      args.device.empty() ? mp::default_device() : mp::load_device(args.device);
  mp::SimulateOptions options;
  options.back_pressure =
      option_quantity(args.back_pressure, mp::Dimension::pressure(), "--back-pressure");
  if (!args.frequency.empty())
    options.frequency = option_quantity(args.frequency, mp::Dimension::frequency(), "--frequency");
  options.cycles = args.cycles;
  options.samples_per_cycle = args.samples;
  options.navier_stokes = !args.no_navier_stokes;
  options.quiet = args.quiet;
  mp::ResultFile trace(args.trace.empty() ? device.name + "-trace.csv" : args.trace,
                       std::string(mp::kTraceFirstColumn),
                       {.option = "--trace", .command = "simulate", .force = args.force});
  const mp::SimulateResult result = mp::run_simulate(device, options);
  mp::write_csv(result.trace, trace.path());
  trace.commit();
  if (!args.no_plots) draw_beside(trace.final_path(), result.trace, mp::trace_plots);
  std::cout << result.summary
            << fmt::format("trace: {} ({} samples)\n", trace.final_path().string(),
                           result.trace.rows.size());
  return 0;
}

/// `microcomp phase-map`: Figure 4-28 for a two-stage device.
int run_phase_map_command(const PhaseMapArgs& args) {
  const mp::Device device =
      args.device.empty() ? mp::default_device() : mp::load_device(args.device);
  mp::PhaseMapOptions options;
  options.stage1_frequency = option_quantity(args.f1, mp::Dimension::frequency(), "--f1");
  options.frequency_ratios = args.ratios;
  options.phases.clear();
  for (double d : args.phases_deg) options.phases.push_back(d * 3.14159265358979323846 / 180.0);
  mp::ResultFile table(args.output, std::string(mp::kPhaseMapFirstColumn),
                       {.option = "-o", .command = "phase-map", .force = args.force});
  const mp::SimulateResult result = mp::run_phase_map(device, options);
  mp::write_csv(result.trace, table.path());
  table.commit();
  if (!args.no_plots) draw_beside(table.final_path(), result.trace, mp::phase_map_plots);
  std::cout << result.summary << "table: " << table.final_path().string() << "\n";
  for (const std::string& w : result.warnings) std::cerr << "microcomp: warning: " << w << "\n";
  if (!result.complete) {
    std::cerr << "microcomp: the phase map is incomplete: the points marked converged = 0 in "
              << table.final_path().string() << " did not converge\n";
    return kExitSolverError;
  }
  return 0;
}

/// Names every converged point beyond the incompressible (Mach) or laminar
/// (Reynolds) limit of the Navier-Stokes model; they are kept and marked.
void warn_outside_validity(const microcomp::cfd::LossFactorTable& table,
                           const microcomp::cfd::ValveFlowOptions& flow) {
  std::vector<std::string> lines;
  for (const auto& row : table.rows)
    for (const auto& p : row.points)
      if (p.converged && (p.mach_warning || p.reynolds_warning))
        lines.push_back(
            fmt::format("  h = {:g} um, dp = {:g} Pa: Mach {:.3f}, Re gap {:.0f}, "
                        "Re hole {:.0f}",
                        p.gap_height * 1e6, p.pressure_drop, p.mach, p.reynolds, p.hole_reynolds));
  if (lines.empty()) return;
  std::cerr << fmt::format(
      "microcomp: {} Navier-Stokes point(s) beyond the model's validity (Mach > {:g}: "
      "compressible; Re > {:g}: not laminar), kept and marked in "
      "valve_pressure_flow_navier_stokes.csv:\n",
      lines.size(), flow.mach_warning, flow.laminar_reynolds);
  for (const std::string& l : lines) std::cerr << l << "\n";
}

/// Names every converged point whose estimated error of Q stayed above the
/// tolerance; they are kept and marked (accurate = 0).
void warn_inaccurate(const microcomp::cfd::LossFactorTable& table) {
  std::vector<std::string> lines;
  for (const auto& row : table.rows)
    for (const auto& p : row.points)
      if (p.converged && !p.accurate) lines.push_back("  " + p.message);
  if (lines.empty()) return;
  std::cerr << fmt::format(
      "microcomp: {} Navier-Stokes point(s) did not reach the flow tolerance; kept and marked "
      "accurate = 0 in valve_pressure_flow_navier_stokes.csv:\n",
      lines.size());
  for (const std::string& l : lines) std::cerr << l << "\n";
}

/// `microcomp loss-factors`: the Table 3-7 form regenerated by Navier-Stokes.
int run_loss_factors_command(const LossFactorArgs& args) {
  const mp::Device device =
      args.device.empty() ? mp::default_device() : mp::load_device(args.device);
  const mp::Valve& valve = device.valves.front();
  microcomp::cfd::LossFactorOptions options;
  if (!args.heights.empty()) {
    options.gap_heights.clear();
    for (const auto& h : args.heights)
      options.gap_heights.push_back(option_quantity(h, mp::Dimension::length(), "--heights"));
  }
  if (!args.pressures.empty()) {
    options.pressure_drops.clear();
    for (const auto& p : args.pressures)
      options.pressure_drops.push_back(
          option_quantity(p, mp::Dimension::pressure(), "--pressures"));
    if (options.pressure_drops.size() < 2)
      throw microcomp::InputError("--pressures",
                                  "a loss-factor fit (Eq. 3-22, two coefficients) needs at least "
                                  "2 pressure drops");
  }
  options.flow.flow_tolerance = args.flow_tolerance;
  options.flow.max_adaptations = args.max_adaptations;
  microcomp::cfd::ValveFlowGeometry geometry = mp::valve_gap_geometry(valve);
  if (!args.outlet_length.empty())
    geometry.outlet_length =
        option_quantity(args.outlet_length, mp::Dimension::length(), "--outlet-length");
  if (!(geometry.outlet_length > 0.0))
    throw microcomp::InputError("--outlet-length", "must be > 0 m", "command line");
  const std::filesystem::path out_dir = output_folder(args.output, device.name + "-loss-factors");
  mp::ResultsDirectory folder(out_dir,
                              {.option = "-o", .command = "loss-factors", .force = args.force});
  mp::Progress progress = mp::Progress::for_terminal(args.quiet);
  progress.begin("loss factors (Navier-Stokes)");
  options.on_point = progress.counter("points");
  const auto table = microcomp::cfd::generate_loss_factor_table(geometry, device.gas, options);
  const std::vector<mp::LossFactorRowFit> fits = mp::fit_loss_factor_rows(table);
  progress.end();
  const mp::Table summary = mp::loss_factor_csv(table, fits);
  mp::write_csv(summary, folder.path(summary.file_name));
  const mp::Table points =
      mp::loss_factor_points_csv(table, "valve_pressure_flow_navier_stokes.csv");
  mp::write_csv(points, folder.path(points.file_name));
  const mp::Table printed = mp::published_loss_factors("table_3_7_printed.csv");
  mp::write_csv(printed, folder.path(printed.file_name));
  mp::render_plot({"loss_factors",
                   summary.file_name,
                   "Loss factors from Navier-Stokes (Eq. 3-23/3-24) beside Table 3-7 as printed",
                   "gap height [m]",
                   "loss factor [-]",
                   {{"xi1 (total drop)", 1, 4, "linespoints"},
                    {"xi2 (total drop)", 1, 6, "linespoints"},
                    {"xi1 (gap alone)", 1, 8, "linespoints"},
                    {"xi1, Table 3-7 (printed)", 1, 2, "points pt 7", printed.file_name},
                    {"xi2, Table 3-7 (printed)", 1, 3, "points pt 5", printed.file_name}},
                   false,
                   false},
                  folder.path(""));
  folder.commit();
  std::cout << fmt::format("{:>8} {:>11} {:>11} {:>7} {:>7} {:>9} {:>9} {:>7} {:>6} {}\n", "h [um]",
                           "a1", "a2", "xi1", "xi2", "xi1 gap", "xi2 gap", "Re", "Mach", "failed");
  int failed = 0;
  const double none = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    const auto& row = table.rows[k];
    const auto& total = fits[k].total;
    const auto& gap = fits[k].gap;
    failed += row.failed_points;
    std::cout << fmt::format(
        "{:>8.3g} {:>11.4g} {:>11.4g} {:>7.3f} {:>7.3f} {:>9.3f} {:>9.3f} {:>7.3g} "
        "{:>6.3f} {}\n",
        row.gap_height * 1e6, total ? total->a1.value : none, total ? total->a2.value : none,
        total ? total->xi1.value : none, total ? total->xi2.value : none,
        gap ? gap->xi1.value : none, gap ? gap->xi2.value : none, row.max_reynolds, row.max_mach,
        row.failed_points);
  }
  std::cout << fmt::format(
      "\nxi from the total drop (hole entrance to ambient), which the lumped "
      "valve model uses; results: {}/loss_factors.csv\n",
      out_dir.string());
  if (failed > 0) {
    std::cerr << fmt::format(
        "microcomp: {} Navier-Stokes point(s) did not converge; they are kept "
        "and marked in valve_pressure_flow_navier_stokes.csv:\n",
        failed);
    for (const auto& row : table.rows)
      for (const auto& p : row.points)
        if (!p.converged) std::cerr << "  " << p.message << "\n";
  }
  warn_inaccurate(table);
  warn_outside_validity(table, options.flow);
  return 0;
}

/// `microcomp mesh`: every planform mesh of a device as VTU, with a quality report.
int run_mesh_command(const MeshArgs& args) {
  const mp::Device device =
      args.device.empty() ? mp::default_device() : mp::load_device(args.device);
  const std::filesystem::path out_dir = output_folder(args.output, device.name + "-meshes");
  mp::ResultsDirectory folder(out_dir, {.option = "-o", .command = "mesh", .force = args.force});
  const std::vector<mp::WrittenMesh> written = mp::write_device_meshes(device, folder.path(""));
  mp::write_file(folder.path("mesh_quality.json"), mp::mesh_quality_json(written).dump(2) + "\n");
  folder.commit();
  std::cout << fmt::format("{:<24} {:>9} {:>10} {:>14} {:>12}  {}\n", "mesh", "vertices",
                           "triangles", "min angle [deg]", "time [ms]", "file");
  for (const mp::WrittenMesh& m : written)
    std::cout << fmt::format("{:<24} {:>9} {:>10} {:>14.2f} {:>12.1f}  {}/{}\n", m.name,
                             m.quality.vertices, m.quality.triangles, m.quality.min_angle_degrees,
                             1e3 * m.seconds, out_dir.string(), m.file_name);
  return 0;
}

int run_validate_command(const ValidateArgs& args) {
  mp::ResultsDirectory folder(args.output,
                              {.option = "-o", .command = "validate", .force = args.force});
  mp::Progress progress = mp::Progress::for_terminal(args.quiet);
  std::vector<mp::ValidationCase> cases;
  const auto groups = mp::validation_groups();
  // One clock for the whole run: point g of n is the g-th group finished.
  progress.begin("validate", static_cast<int>(groups.size()));
  const auto count = progress.counter();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    count(static_cast<int>(g), static_cast<int>(groups.size()));
    for (auto& c : groups[g].run()) cases.push_back(std::move(c));
  }
  progress.end();
  for (const auto& c : cases) {
    std::cout << fmt::format("{:<4}  {:<58}  ref {:>11.6g}  got {:>11.6g} {:<5} tol {:<28} [{}]\n",
                             c.informational ? "INFO"
                             : c.pass        ? "PASS"
                                             : "FAIL",
                             c.name, c.reference, c.computed, c.unit, c.tolerance_rule, c.source);
  }
  mp::write_validation_report(cases, folder.path(""), microcomp::kVersion);
  folder.commit();
  const mp::ValidationSummary summary = mp::summarize(cases);
  std::cout << "\nReported, not judged:\n";
  for (const auto& c : cases)
    if (c.informational) std::cout << "  " << mp::reported_line(c) << "\n";
  std::cout << fmt::format("\n{}\n(report: {}/validation.md)\n", mp::headline(summary),
                           args.output);
  return summary.failed == 0 ? 0 : kExitValidationFailed;
}

CLI::App* add_extract(CLI::App& app, ExtractArgs& args) {
  CLI::App* extract = app.add_subcommand("extract", "Derive every parameter of a device");
  extract->add_option("device", args.device,
                      "Device file (YAML, schema 1); default: the built-in le-single-stage");
  extract->add_option("-o,--output", args.output,
                      "Results folder (default: results/<device name>)");
  extract->add_flag("-q,--quiet", args.quiet, "No progress output");
  extract->add_flag("--force", args.force, kForceFolderHelp);
  extract->add_flag("--no-plots", args.no_plots, "Skip the gnuplot plots");
  extract->add_flag("--no-navier-stokes", args.no_navier_stokes,
                    "Skip the Navier-Stokes loss factors (the slowest stage)");
  extract
      ->add_option("--skip", args.skip,
                   "Stages to leave out: navier-stokes, valve-fluid-structure (then the valves' "
                   "zeta and film load come from the device file), lumped")
      ->check(CLI::IsMember({"navier-stokes", "valve-fluid-structure", "lumped"}));
  return extract;
}

CLI::App* add_loss_factors(CLI::App& app, LossFactorArgs& args) {
  CLI::App* loss = app.add_subcommand(
      "loss-factors", "Regenerate the valve's loss-factor table (Table 3-7) by Navier-Stokes");
  loss->add_option("device", args.device, "Device file; default: built-in");
  loss->add_option("--heights", args.heights, "Gap heights with unit, e.g. '5 um' '10 um'");
  loss->add_option("--pressures", args.pressures,
                   "Pressure drops with unit, e.g. '1 kPa' (at least 2: the fit has two terms)");
  loss->add_option("--outlet-length", args.outlet_length,
                   "Radial extent of the outlet region beyond the plate rim, with unit "
                   "(default 0.2 mm)");
  loss->add_option("--flow-tolerance", args.flow_tolerance,
                   "Estimated relative error of Q each point is solved to, on meshes adapted "
                   "to it (default 0.002; 0: one mesh, no estimate)");
  loss->add_option("--max-adaptations", args.max_adaptations,
                   "Mesh adaptations per gap height before a point is reported as not "
                   "reaching the tolerance (default 8)");
  loss->add_option("-o,--output", args.output,
                   "Results folder (default: results/<device>-loss-factors)");
  loss->add_flag("-q,--quiet", args.quiet, "No progress output");
  loss->add_flag("--force", args.force, kForceFolderHelp);
  return loss;
}

CLI::App* add_sensitivity(CLI::App& app, SensitivityArgs& args) {
  CLI::App* sens = app.add_subcommand(
      "sensitivity",
      "Normalised sensitivities d ln y / d ln x of the performance to every input, ranked");
  sens->add_option("device", args.device, "Device file; default: built-in");
  sens->add_option("-o,--output", args.output,
                   "Folder (default: results/<device>-sensitivity); rerun to resume");
  sens->add_option("--outputs", args.outputs,
                   "parameters.json names (default: max pressure rise, max mass flow, "
                   "best efficiency, best frequency for pressure)");
  sens->add_option("--inputs", args.inputs,
                   "Device paths (prefixes) to perturb, e.g. valves[0] diaphragm.layers[1] "
                   "(default: every geometric, material and drive input)");
  sens->add_option("--step", args.step, "Relative step h (the check repeats at h/2)")
      ->capture_default_str();
  sens->add_option("--skip", args.skip,
                   "Stages to leave out: navier-stokes, valve-fluid-structure, lumped")
      ->check(CLI::IsMember({"navier-stokes", "valve-fluid-structure", "lumped"}));
  sens->add_option("--threads", args.threads, "Points run at once (default: one per core)")
      ->check(CLI::Range(1, 1024));
  sens->add_flag("-q,--quiet", args.quiet, "No progress output");
  return sens;
}

CLI::App* add_design(CLI::App& app, DesignArgs& args) {
  CLI::App* d = app.add_subcommand(
      "design", "Search inputs and stage count for a target pressure ratio (at a flow), bounded");
  d->add_option("target", args.target, "Design file (docs/design.md)")->required();
  d->add_option("-o,--output", args.output, "Results folder (default: results/<design name>)");
  d->add_option("--threads", args.threads, "Starts searched at once (default: one per core)")
      ->check(CLI::Range(1, 1024));
  d->add_flag("-q,--quiet", args.quiet, "No progress output");
  d->add_flag("--force", args.force, kForceFolderHelp);
  return d;
}

CLI::App* add_sweep(CLI::App& app, SweepArgs& args) {
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run a design study: a base device with inputs varied, every point through extract");
  sweep->add_option("study", args.study, "Study file (docs/studies.md)")->required();
  sweep->add_option("-o,--output", args.output,
                    "Study folder (default: results/<study name>); rerun to resume");
  sweep->add_option("--threads", args.threads, "Points run at once (default: one per core)")
      ->check(CLI::Range(1, 1024));
  sweep->add_flag("-q,--quiet", args.quiet, "No progress output");
  return sweep;
}

CLI::App* add_mesh(CLI::App& app, MeshArgs& args) {
  CLI::App* mesh = app.add_subcommand("mesh", "Write the device's planform meshes (VTU) only");
  mesh->add_option("device", args.device, "Device file; default: built-in");
  mesh->add_option("-o,--output", args.output, "Results folder (default: results/<device>-meshes)");
  mesh->add_flag("--force", args.force, kForceFolderHelp);
  return mesh;
}

CLI::App* add_validate(CLI::App& app, ValidateArgs& args) {
  CLI::App* validate = app.add_subcommand("validate", "Run every validation case");
  validate->add_option("-o,--output", args.output, "Report folder")->capture_default_str();
  validate->add_flag("-q,--quiet", args.quiet, "No progress output");
  validate->add_flag("--force", args.force, kForceFolderHelp);
  return validate;
}

CLI::App* add_simulate(CLI::App& app, SimulateArgs& args) {
  CLI::App* simulate =
      app.add_subcommand("simulate", "One operating point of the lumped model, with time traces");
  simulate->add_option("device", args.device, "Device file; default: built-in");
  simulate
      ->add_option("--back-pressure", args.back_pressure,
                   "Outlet gauge pressure with unit, e.g. '5 kPa'")
      ->capture_default_str();
  simulate->add_option("--frequency", args.frequency,
                       "Stage 1 drive frequency with unit, e.g. '1 kHz' (other stages scale)");
  simulate->add_option("--cycles", args.cycles, "Periodic cycles to record")->capture_default_str();
  simulate->add_option("--samples", args.samples, "Samples per cycle")->capture_default_str();
  simulate->add_option("--trace", args.trace,
                       "Trace CSV to write (default: <device name>-trace.csv)");
  simulate->add_flag("--no-navier-stokes", args.no_navier_stokes,
                     "Skip the Navier-Stokes stage (C_f from the device file)");
  simulate->add_flag("-q,--quiet", args.quiet, "No progress output");
  simulate->add_flag("--no-plots", args.no_plots,
                     "Skip the gnuplot plots (TRACE_pressure, TRACE_lift beside the trace)");
  simulate->add_flag("--force", args.force,
                     "Replace an existing file at --trace that is not a microcomp trace");
  return simulate;
}

CLI::App* add_fit(CLI::App& app, mp::FitCommandArgs& args) {
  CLI::App* fit_cmd = app.add_subcommand(
      "fit",
      "Fit model parameters, each with its 1-sigma, to a CSV curve with units in the header");
  fit_cmd
      ->add_option("kind", args.kind,
                   "loss-factors | ring-down | leak | valve-curve | performance | mount")
      ->required()
      ->check(CLI::IsMember(
          {"loss-factors", "ring-down", "leak", "valve-curve", "performance", "mount"}));
  fit_cmd->add_option("data", args.data, "CSV, e.g. 'back_pressure [kPa],leak_flow [sccm]'")
      ->required();
  fit_cmd->add_option("--device", args.device, "Device file (geometry, gas); default: built-in");
  fit_cmd->add_option("--valve", args.valve, "Valve name; default: the device's first");
  fit_cmd->add_option("-o,--output", args.output, "Results folder (default: results/fit-<kind>)");
  fit_cmd->add_option("--loss", args.loss, "Robust loss: none | huber | cauchy")
      ->capture_default_str();
  fit_cmd->add_flag("--offset", args.offset, "leak: also fit a flow offset M_0");
  fit_cmd->add_flag("--force", args.force, kForceFolderHelp);
  fit_cmd
      ->add_option("--free", args.free,
                   "performance: free parameters, of beta,C_f,k_v,m_eff,stroke")
      ->capture_default_str();
  fit_cmd->add_option("--predict", args.predict_device,
                      "performance: a device to predict with the calibrated values");
  return fit_cmd;
}

CLI::App* add_phase_map(CLI::App& app, PhaseMapArgs& args) {
  CLI::App* phase_map = app.add_subcommand(
      "phase-map", "Two-stage zero-flow pressure ratio vs f2/f1 and phase (Figure 4-28)");
  phase_map->add_option("device", args.device, "Two-stage device file");
  phase_map->add_option("--f1", args.f1, "Stage 1 frequency with unit")->capture_default_str();
  phase_map->add_option("--ratios", args.ratios, "f2/f1 values")->capture_default_str();
  phase_map->add_option("--phases", args.phases_deg, "Stage 2 phase offsets in degrees")
      ->capture_default_str();
  phase_map->add_option("-o,--output", args.output, "CSV to write")->capture_default_str();
  phase_map->add_flag("--no-plots", args.no_plots, "Skip the gnuplot plot beside the CSV");
  phase_map->add_flag("--force", args.force,
                      "Replace an existing file at -o that is not a microcomp phase map");
  return phase_map;
}

/// Runs a command and maps what it throws to the documented exit codes, one line each.
int run_reporting_errors(const std::function<int()>& command) {
  try {
    return command();
  } catch (const microcomp::InputErrors& e) {
    for (const microcomp::InputError& p : e.problems())
      std::cerr << "microcomp: error: " << p.what() << '\n';
    return kExitInputError;
  } catch (const microcomp::InputError& e) {
    std::cerr << "microcomp: error: " << e.what() << '\n';
    return kExitInputError;
  } catch (const microcomp::SolverError& e) {
    std::cerr << "microcomp: solver failed: " << e.what() << '\n';
    return kExitSolverError;
  } catch (const microcomp::WriteError& e) {
    // Named as the user will look for it: "out/x.vtu", not the hidden work folder.
    static const std::regex work_folder(R"(\.([^/]+)\.partial-[0-9]+)");
    std::cerr << "microcomp: cannot write " << std::regex_replace(e.file(), work_folder, "$1")
              << ": " << e.reason()
              << " (nothing was committed; an earlier result there is as it was)\n";
    return kExitSolverError;
  } catch (const std::exception& e) {
    std::cerr << "microcomp: internal error: " << e.what() << '\n';
    return kExitInternal;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Ceres reports through glog; what a fit has to say is in its result (status,
  // message), so the library's own log lines stay off the one-line stderr.
  FLAGS_minloglevel = google::GLOG_FATAL;
  microcomp::keep_freed_memory_for_reuse();
  // Under mpirun: one process per rank; only rank 0 speaks (and writes).
  const mp::MpiSession mpi(argc, argv);
  if (mpi.rank() > 0) {
    std::cout.rdbuf(nullptr);
    std::cerr.rdbuf(nullptr);
  }
  CLI::App app{"microcomp: piezo micro gas compressor, from geometry to performance curve"};
  app.set_version_flag("--version", std::string("microcomp ") + microcomp::kVersion);
  app.require_subcommand(0, 1);
  app.footer(std::string("Examples:\n"
                         "  microcomp extract                          # the built-in device\n"
                         "  microcomp extract my-device.yaml -o out    # results in out/\n"
                         "  microcomp validate                         # results/validation/\n") +
             kExitCodesHelp);

  ExtractArgs extract_args;
  CLI::App* extract = add_extract(app, extract_args);
  LossFactorArgs loss_args;
  CLI::App* loss = add_loss_factors(app, loss_args);
  MeshArgs mesh_args;
  CLI::App* mesh = add_mesh(app, mesh_args);
  ValidateArgs validate_args;
  CLI::App* validate = add_validate(app, validate_args);
  SimulateArgs simulate_args;
  CLI::App* simulate = add_simulate(app, simulate_args);
  mp::FitCommandArgs fit_args;
  CLI::App* fit_cmd = add_fit(app, fit_args);
  PhaseMapArgs phase_args;
  CLI::App* phase_map = add_phase_map(app, phase_args);
  SweepArgs sweep_args;
  CLI::App* sweep = add_sweep(app, sweep_args);
  SensitivityArgs sensitivity_args;
  CLI::App* sensitivity = add_sensitivity(app, sensitivity_args);
  DesignArgs design_args;
  CLI::App* design = add_design(app, design_args);
  auto* help = app.add_subcommand("help", "Show this help");
  // A subcommand inherits the top-level footer: each gets its own examples instead.
  for (CLI::App* sub : app.get_subcommands({})) sub->footer(subcommand_footer(sub->get_name()));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitInputError;
  }

  return run_reporting_errors([&] {
    if (mpi.size() > 1 && !*sweep && !*sensitivity)
      throw microcomp::InputError("mpirun",
                                  "only `microcomp sweep` and `sensitivity` run across MPI ranks");
    if (*extract) return run_extract_command(extract_args);
    if (*validate) return run_validate_command(validate_args);
    if (*simulate) return run_simulate_command(simulate_args);
    if (*loss) {
      // Its threads factorise and little else: they share the heap that keeps
      // freed memory, so each factorisation reuses pages already mapped.
      microcomp::share_one_heap_between_threads();
      return run_loss_factors_command(loss_args);
    }
    if (*mesh) return run_mesh_command(mesh_args);
    if (*phase_map) return run_phase_map_command(phase_args);
    if (*sweep) return run_sweep_command(sweep_args, mpi);
    if (*sensitivity) return run_sensitivity_command(sensitivity_args, mpi);
    if (*design) return run_design_command(design_args);
    if (*fit_cmd) return mp::run_fit_command(fit_args, std::cout, std::cerr);
    // The top-level help, also after `help` was parsed as a subcommand.
    std::cout << app.get_formatter()->make_help(&app, "microcomp", CLI::AppFormatMode::Normal);
    return *help ? 0 : kExitInputError;
  });
}
