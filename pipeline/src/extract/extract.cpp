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

/// A stage without a stroke_volume gets the diaphragm FE's peak-to-peak volume
/// at its drive amplitude and frequency ("geometry to derive it"), said in a note.
Device with_derived_strokes(const Device& device, ExtractOutput& out) {
  Device resolved = device;
  for (std::size_t j = 0; j < resolved.stages.size(); ++j) {
    if (resolved.stages[j].stroke_volume) continue;
    const std::string name = fmt::format("stage{}.diaphragm_stroke_volume", j + 1);
    resolved.stages[j].stroke_volume = out.parameters.at(name).value;
    out.notes.push_back(
        fmt::format("stage {}: no stroke_volume given; using the diaphragm model's {:.4g} m^3 ({})",
                    j + 1, *resolved.stages[j].stroke_volume, name));
  }
  return resolved;
}

}  // namespace

ExtractOutput run_extract(const Device& device, const ExtractOptions& options, Progress& progress) {
  ExtractOutput out;
  run_stage(device, progress, "diaphragm", [&] { extract_diaphragm(device, out); });
  const Device resolved = with_derived_strokes(device, out);
  run_stage(resolved, progress, "theoretical pressure ratios",
            [&] { extract_theoretical_ratios(resolved, out); });
  run_stage(resolved, progress, "valve plate and fluid-structure (planform FE + Reynolds film)",
            [&] { extract_valves(resolved, out); });
  run_stage(resolved, progress, "valve gap flow", [&] { extract_valve_flow(resolved, out); });
  if (options.navier_stokes)
    run_stage(resolved, progress, "valve loss factors (Navier-Stokes)",
              [&] { extract_loss_factors(resolved, out); });
  run_stage(resolved, progress, "lumped performance", [&] { extract_performance(resolved, out); });
  return out;
}

void write_extract_results(const Device& device, const ExtractOutput& output,
                           const ExtractOptions& options, const ResultsDirectory& folder,
                           const std::string& version) {
  nlohmann::ordered_json doc = output.parameters.to_json(device.name, version);
  doc["device_file"] = device.source;
  write_file(folder.path("parameters.json"), doc.dump(2) + "\n");
  for (const Table& t : output.tables) write_csv(t, folder.path(t.file_name));
  for (const auto& [name, write] : output.files) write_file(folder.path(name), write);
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
