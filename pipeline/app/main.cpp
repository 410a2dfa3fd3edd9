// microcomp: geometry to performance curve for piezo micro gas compressors.
//
//   microcomp extract [DEVICE] [-o DIR]   derive every parameter of a device
//   microcomp validate [-o DIR]           run every validation case
//   microcomp simulate [DEVICE] [--back-pressure P] [--frequency F] [--trace FILE]
//   microcomp fit KIND DATA.csv [--device DEVICE] [-o DIR]   fits with 1-sigma
//   microcomp help | --version
//
// Exit codes: 0 success; 1 a validation case failed; 2 bad input (the message
// names file:line:column and field); 3 a solver failed; 4 internal error.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/fit_command.hpp"
#include "microcomp/pipeline/results.hpp"
#include "microcomp/pipeline/simulate.hpp"
#include "microcomp/pipeline/units.hpp"
#include "microcomp/pipeline/validation.hpp"
#include "microcomp/pipeline/version.hpp"

namespace mp = microcomp::pipeline;

namespace {

constexpr int kExitValidationFailed = 1;
constexpr int kExitInputError = 2;
constexpr int kExitSolverError = 3;
constexpr int kExitInternal = 4;

struct ExtractArgs {
  std::string device;
  std::string output;
  bool quiet = false;
  bool no_plots = false;
};

struct SimulateArgs {
  std::string device;
  std::string back_pressure = "0 Pa";
  std::string frequency;
  int cycles = 2;
  int samples = 400;
  std::string trace;
};

struct ValidateArgs {
  std::string output = "results/validation";
  bool quiet = false;
};

int run_extract_command(const ExtractArgs& args) {
  const mp::Device device =
      args.device.empty() ? mp::default_device() : mp::load_device(args.device);
  const std::filesystem::path out_dir = args.output.empty()
                                            ? std::filesystem::path("results") / device.name
                                            : std::filesystem::path(args.output);
  mp::Progress progress = mp::Progress::for_terminal(args.quiet);
  mp::ExtractOptions options;
  options.plots = !args.no_plots;
  const mp::ExtractOutput output = mp::run_extract(device, options, progress);

  mp::ResultsDirectory folder(out_dir);
  mp::write_extract_results(device, output, options, folder, microcomp::kVersion);
  folder.commit();
  std::cout << mp::format_summary(device, output)
            << fmt::format("\nresults: {}/parameters.json (+ {} tables)\n", out_dir.string(),
                           output.tables.size());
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
  const mp::SimulateResult result = mp::run_simulate(device, options);
  const std::filesystem::path trace = args.trace.empty()
                                          ? std::filesystem::path(device.name + "-trace.csv")
                                          : std::filesystem::path(args.trace);
  // Written beside its final name and renamed: never a half-written trace.
  const std::filesystem::path partial = trace.string() + ".partial";
  mp::write_csv(result.trace, partial);
  std::filesystem::rename(partial, trace);
  std::cout << result.summary
            << fmt::format("trace: {} ({} samples)\n", trace.string(), result.trace.rows.size());
  return 0;
}

int run_validate_command(const ValidateArgs& args) {
  mp::Progress progress = mp::Progress::for_terminal(args.quiet);
  std::vector<mp::ValidationCase> cases;
  const auto groups = mp::validation_groups();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    progress.begin("validate: " + groups[g].name, static_cast<int>(groups.size()));
    progress.update(static_cast<int>(g));
    for (auto& c : groups[g].run()) cases.push_back(std::move(c));
    progress.end();
  }
  int failed = 0, judged = 0;
  for (const auto& c : cases) {
    if (!c.informational) {
      ++judged;
      failed += c.pass ? 0 : 1;
    }
    std::cout << fmt::format("{:<4}  {:<58}  ref {:>11.6g}  got {:>11.6g} {:<5} tol {:<28} [{}]\n",
                             c.informational ? "INFO"
                             : c.pass        ? "PASS"
                                             : "FAIL",
                             c.name, c.reference, c.computed, c.unit, c.tolerance_rule, c.source);
  }
  mp::ResultsDirectory folder(args.output);
  mp::write_validation_report(cases, folder.path(""), microcomp::kVersion);
  folder.commit();
  std::cout << fmt::format(
      "\n{} passed, {} failed (report: {}/validation.md; {} comparisons "
      "reported, not judged)\n",
      judged - failed, failed, args.output, cases.size() - judged);
  return failed == 0 ? 0 : kExitValidationFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"microcomp: piezo micro gas compressor, from geometry to performance curve"};
  app.set_version_flag("--version", std::string("microcomp ") + microcomp::kVersion);
  app.require_subcommand(0, 1);
  app.footer(
      "Examples:\n"
      "  microcomp extract                          # the built-in le-single-stage device\n"
      "  microcomp extract my-device.yaml -o out    # results in out/\n"
      "  microcomp validate                         # report in results/validation/\n"
      "Exit codes: 0 ok, 1 a validation case failed, 2 bad input, 3 solver failure.");

  ExtractArgs extract_args;
  auto* extract = app.add_subcommand("extract", "Derive every parameter of a device");
  extract->add_option("device", extract_args.device,
                      "Device file (YAML, schema 1); default: the built-in le-single-stage");
  extract->add_option("-o,--output", extract_args.output,
                      "Results folder (default: results/<device name>)");
  extract->add_flag("-q,--quiet", extract_args.quiet, "No progress output");
  extract->add_flag("--no-plots", extract_args.no_plots, "Skip the gnuplot plots");

  ValidateArgs validate_args;
  auto* validate = app.add_subcommand("validate", "Run every validation case");
  validate->add_option("-o,--output", validate_args.output, "Report folder")->capture_default_str();
  validate->add_flag("-q,--quiet", validate_args.quiet, "No progress output");

  SimulateArgs simulate_args;
  auto* simulate =
      app.add_subcommand("simulate", "One operating point of the lumped model, with time traces");
  simulate->add_option("device", simulate_args.device, "Device file; default: built-in");
  simulate
      ->add_option("--back-pressure", simulate_args.back_pressure,
                   "Outlet gauge pressure with unit, e.g. '5 kPa'")
      ->capture_default_str();
  simulate->add_option("--frequency", simulate_args.frequency,
                       "Stage 1 drive frequency with unit, e.g. '1 kHz' (other stages scale)");
  simulate->add_option("--cycles", simulate_args.cycles, "Periodic cycles to record")
      ->capture_default_str();
  simulate->add_option("--samples", simulate_args.samples, "Samples per cycle")
      ->capture_default_str();
  simulate->add_option("--trace", simulate_args.trace,
                       "Trace CSV to write (default: <device name>-trace.csv)");

  mp::FitCommandArgs fit_args;
  auto* fit_cmd = app.add_subcommand(
      "fit",
      "Fit model parameters, each with its 1-sigma, to a CSV curve with units in the header");
  fit_cmd
      ->add_option("kind", fit_args.kind,
                   "loss-factors | ring-down | leak | valve-curve | performance")
      ->required()
      ->check(CLI::IsMember({"loss-factors", "ring-down", "leak", "valve-curve", "performance"}));
  fit_cmd->add_option("data", fit_args.data, "CSV, e.g. 'back_pressure [kPa],leak_flow [sccm]'")
      ->required();
  fit_cmd->add_option("--device", fit_args.device,
                      "Device file (geometry, gas); default: built-in");
  fit_cmd->add_option("--valve", fit_args.valve, "Valve name; default: the device's first");
  fit_cmd->add_option("-o,--output", fit_args.output,
                      "Results folder (default: results/fit-<kind>)");
  fit_cmd->add_option("--loss", fit_args.loss, "Robust loss: none | huber | cauchy")
      ->capture_default_str();
  fit_cmd->add_flag("--offset", fit_args.offset, "leak: also fit a flow offset M_0");
  fit_cmd
      ->add_option("--free", fit_args.free,
                   "performance: free parameters, of beta,C_f,k_v,m_eff,stroke")
      ->capture_default_str();
  fit_cmd->add_option("--predict", fit_args.predict_device,
                      "performance: a device to predict with the calibrated values");

  auto* help = app.add_subcommand("help", "Show this help");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitInputError;
  }

  try {
    if (*extract) return run_extract_command(extract_args);
    if (*validate) return run_validate_command(validate_args);
    if (*simulate) return run_simulate_command(simulate_args);
    if (*fit_cmd) return mp::run_fit_command(fit_args, std::cout);
    // The top-level help, also after `help` was parsed as a subcommand.
    std::cout << app.get_formatter()->make_help(&app, "microcomp", CLI::AppFormatMode::Normal);
    return *help ? 0 : kExitInputError;
  } catch (const microcomp::InputError& e) {
    std::cerr << "microcomp: error: " << e.what() << '\n';
    return kExitInputError;
  } catch (const microcomp::SolverError& e) {
    std::cerr << "microcomp: solver failed: " << e.what() << '\n';
    return kExitSolverError;
  } catch (const std::exception& e) {
    std::cerr << "microcomp: internal error: " << e.what() << '\n';
    return kExitInternal;
  }
}
