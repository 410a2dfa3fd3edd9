#include "microcomp/pipeline/extract.hpp"

#include <fmt/format.h>

#include <fstream>
#include <functional>

#include "microcomp/core/errors.hpp"
#include "stages.hpp"

namespace microcomp::pipeline {
namespace {

/// Runs one stage; a library InputError (which knows the field, not the file)
/// comes back located in the device file.
void run_stage(const Device& device, Progress& progress, const std::string& name,
               const std::function<void()>& stage) {
  progress.begin(name);
  try {
    stage();
  } catch (const InputError& e) {
    progress.end();
    if (!e.location().empty()) throw;
    throw e.located(device.location_of(e.field()));
  }
  progress.end();
}

}  // namespace

ExtractOutput run_extract(const Device& device, const ExtractOptions& /*options*/,
                          Progress& progress) {
  ExtractOutput out;
  run_stage(device, progress, "theoretical pressure ratios",
            [&] { extract_theoretical_ratios(device, out); });
  run_stage(device, progress, "diaphragm", [&] { extract_diaphragm(device, out); });
  run_stage(device, progress, "valve gap flow", [&] { extract_valve_flow(device, out); });
  run_stage(device, progress, "lumped performance", [&] { extract_performance(device, out); });
  return out;
}

void write_extract_results(const Device& device, const ExtractOutput& output,
                           const ExtractOptions& options, const ResultsDirectory& folder,
                           const std::string& version) {
  nlohmann::ordered_json doc = output.parameters.to_json(device.name, version);
  doc["device_file"] = device.source;
  std::ofstream(folder.path("parameters.json")) << doc.dump(2) << '\n';
  for (const Table& t : output.tables) write_csv(t, folder.path(t.file_name));
  if (options.plots)
    for (const PlotSpec& p : output.plots) render_plot(p, folder.path(""));
}

std::string format_summary(const Device& device, const ExtractOutput& output) {
  std::size_t width = 9;
  for (const auto& [name, p] : output.parameters.entries()) width = std::max(width, name.size());
  std::string s = fmt::format("microcomp extract: {} ({})\n\n", device.name, device.source);
  s += fmt::format("{:<{}}  {:>14}  {:<11}  {}\n", "parameter", width, "value", "unit", "sigma");
  s += std::string(width + 40, '-') + "\n";
  for (const auto& [name, p] : output.parameters.entries())
    s += fmt::format("{:<{}}  {:>14.6g}  {:<11}  {}\n", name, width, p.value, p.unit,
                     p.sigma ? fmt::format("{:.3g}", *p.sigma) : std::string("-"));
  if (!output.notes.empty()) s += "\n";
  for (const std::string& n : output.notes) s += n + "\n";
  for (const std::string& w : output.warnings) s += "warning: " + w + "\n";
  return s;
}

}  // namespace microcomp::pipeline
