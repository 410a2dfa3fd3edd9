// microcomp: geometry to performance curve for piezo micro gas compressors.
//
//   microcomp extract [DEVICE] [-o DIR]   derive every parameter of a device
//   microcomp validate [-o DIR]           run every validation case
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
#include "microcomp/pipeline/results.hpp"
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
  int failed = 0;
  for (const auto& c : cases) {
    failed += c.pass ? 0 : 1;
    std::cout << fmt::format("{:<4}  {:<58}  ref {:>11.6g}  got {:>11.6g} {:<5} tol {:<28} [{}]\n",
                             c.pass ? "PASS" : "FAIL", c.name, c.reference, c.computed, c.unit,
                             c.tolerance_rule, c.source);
  }
  mp::ResultsDirectory folder(args.output);
  mp::write_validation_report(cases, folder.path(""), microcomp::kVersion);
  folder.commit();
  std::cout << fmt::format("\n{} passed, {} failed (report: {}/validation.md)\n",
                           cases.size() - failed, failed, args.output);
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
