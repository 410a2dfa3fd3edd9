#include "microcomp/pipeline/extract.hpp"

#include <fmt/format.h>

#include <cmath>
#include <functional>

#include "diaphragm_stage.hpp"
#include "loss_factor_stage.hpp"
#include "lumped_inputs.hpp"
#include "microcomp/core/errors.hpp"
#include "performance_stage.hpp"
#include "theory_stage.hpp"
#include "valve_flow_stage.hpp"
#include "valve_stages.hpp"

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

/// The zero-flow theory of a stage without a stroke_volume takes the diaphragm
/// model's peak-to-peak volume at its drive amplitude and frequency, said in a note.
Device with_derived_strokes(const Device& device, const DiaphragmStroke& diaphragm,
                            ExtractOutput& out) {
  Device resolved = device;
  for (std::size_t j = 0; j < resolved.stages.size(); ++j) {
    if (resolved.stages[j].stroke_volume) continue;
    resolved.stages[j].stroke_volume =
        2.0 * std::abs(diaphragm.volume_per_volt.at(resolved.stages[j].drive.frequency)) *
        resolved.stages[j].drive.voltage_amplitude;
    out.notes.push_back(fmt::format(
        "stage {}: no stroke_volume given; the zero-flow theory uses the diaphragm model's "
        "{:.4g} m^3 (stage{}.diaphragm_stroke_volume)",
        j + 1, *resolved.stages[j].stroke_volume, j + 1));
  }
  return resolved;
}

/// What a stage may read besides the device: the options it runs under and the
/// progress line its sweeps count on.
struct StageContext {
  const ExtractOptions& options;
  Progress& progress;
};

/// One extraction stage: what it is called, whether the lumped model takes what
/// it derives, whether it runs with these options, and the stage itself.
struct ExtractionStage {
  const char* name;
  bool feeds_lumped;
  bool (*enabled)(const ExtractOptions&);
  void (*run)(const Device&, DerivedModel&, ExtractOutput&, const StageContext&);
};

bool always(const ExtractOptions&) { return true; }

/// The copy of the device file in the results folder.
constexpr const char* kDeviceCopyName = "device.yaml";

/// "stage 2/6: valve plate ...": what the progress line calls a stage.
std::string stage_label(int index, int count, const std::string& name) {
  return fmt::format("stage {}/{}: {}", index, count, name);
}

/// The stages in the order they run. The lumped stage follows them.
const std::vector<ExtractionStage>& extraction_stages() {
  static const std::vector<ExtractionStage> stages = {
      {"diaphragm", true, always,
       [](const Device& d, DerivedModel& m, ExtractOutput& o, const StageContext&) {
         m.diaphragm = extract_diaphragm(d, o);
       }},
      {"theoretical pressure ratios", false, always,
       [](const Device& d, DerivedModel& m, ExtractOutput& o, const StageContext&) {
         extract_theoretical_ratios(with_derived_strokes(d, *m.diaphragm, o), o);
       }},
      {"valve plate and fluid-structure (planform FE + Reynolds film)", true, always,
       [](const Device& d, DerivedModel& m, ExtractOutput& o, const StageContext& c) {
         m.valves = extract_valves(d, c.options.fluid_structure, o);
       }},
      {"valve gap flow", false, always,
       [](const Device& d, DerivedModel&, ExtractOutput& o, const StageContext&) {
         extract_valve_flow(d, o);
       }},
      {"valve loss factors (Navier-Stokes)", true,
       [](const ExtractOptions& options) { return options.navier_stokes; },
       [](const Device& d, DerivedModel& m, ExtractOutput& o, const StageContext& c) {
         extract_loss_factors(d, m.valves, o, c.progress);
       }},
  };
  return stages;
}

/// The stages these options run, in order (all enabled ones, or those the lumped
/// model takes).
std::vector<const ExtractionStage*> chosen_stages(const ExtractOptions& options, bool lumped_only) {
  std::vector<const ExtractionStage*> chosen;
  for (const ExtractionStage& stage : extraction_stages())
    if (stage.enabled(options) && (stage.feeds_lumped || !lumped_only)) chosen.push_back(&stage);
  return chosen;
}

/// Every device input a chosen stage cannot run on, all at once: a passive plate
/// has no drive for the lumped stage, a tethered valve with initial_gap 0 no film
/// for the fluid-structure stage.
void check_stage_inputs(const Device& device, const ExtractOptions& options, bool lumped_only) {
  std::vector<std::string> problems;
  if ((options.lumped || lumped_only) && !device.diaphragm.has_piezo_layer())
    problems.push_back(fmt::format(
        "diaphragm.layers at {}: no piezo layer, so nothing drives the lumped compressor; a "
        "passive plate runs with extract --skip lumped (statics and modes)",
        device.location_of("diaphragm.layers")));
  for (std::size_t v = 0; v < device.valves.size(); ++v) {
    const Valve& valve = device.valves[v];
    if (options.fluid_structure && valve.has_planform() && !(valve.initial_gap > 0.0)) {
      const std::string field = fmt::format("valves[{}].initial_gap", v);
      problems.push_back(fmt::format(
          "{} at {}: 0 leaves no gas film for the valve fluid-structure stage; give the gap "
          "the plate rests at, or skip the stage (--skip valve-fluid-structure)",
          field, device.location_of(field)));
    }
  }
  if (problems.empty()) return;
  std::string list;
  for (const std::string& p : problems) list += (list.empty() ? "" : "; ") + p;
  throw InputError("device", list);
}

/// True when the caller needs no more than what is reported.
bool reported_enough(const ExtractOptions& options, const ExtractOutput& out) {
  return options.reported_enough && options.reported_enough(out.parameters);
}

/// The note of the stages left out because what was reported was enough.
std::string not_needed_note(const std::string& first_stage_left_out) {
  return fmt::format(
      "{} and the stages after it: not run, every output asked for is reported before it",
      first_stage_left_out);
}

/// Runs the stages (all, or those the lumped model takes). With `keep_going`, a
/// stage whose solver fails after the first is recorded in out.failure and the
/// rest are skipped (they may need its results); without, the error propagates.
/// Once the options say the reported parameters are enough the remaining stages
/// are left out, and `left_out` (if given) says so.
DerivedModel run_stages(const Device& device, const ExtractOptions& options, bool lumped_only,
                        bool keep_going, Progress& progress, ExtractOutput& out,
                        bool* left_out = nullptr) {
  check_stage_inputs(device, options, lumped_only);
  if (options.lumped || lumped_only)
    check_lumped_inputs(device, {options.navier_stokes, options.fluid_structure});
  DerivedModel derived;
  bool first = true;
  const std::vector<const ExtractionStage*> chosen = chosen_stages(options, lumped_only);
  const int count = static_cast<int>(chosen.size()) + (lumped_only || !options.lumped ? 0 : 1);
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const ExtractionStage& stage = *chosen[i];
    if (!lumped_only && reported_enough(options, out)) {
      out.notes.push_back(not_needed_note(stage.name));
      if (left_out) *left_out = true;
      break;
    }
    try {
      run_stage(device, progress, stage_label(static_cast<int>(i) + 1, count, stage.name), [&] {
        stage.run(device, derived, out, {options, progress});
      });
    } catch (const SolverError& e) {
      if (!keep_going || first) throw;
      out.failure = ExtractFailure{stage.name, e.what()};
      break;
    }
    first = false;
  }
  return derived;
}

}  // namespace

ExtractOutput run_extract(const Device& device, const ExtractOptions& options, Progress& progress) {
  ExtractOutput out;
  bool stages_left_out = false;
  const DerivedModel derived =
      run_stages(device, options, false, true, progress, out, &stages_left_out);
  if (out.failure) return out;
  if (!options.lumped) {
    out.notes.push_back("lumped performance: skipped (--skip lumped)");
    return out;
  }
  if (reported_enough(options, out)) {
    if (!stages_left_out) out.notes.push_back(not_needed_note("lumped performance"));
    return out;
  }
  try {
    const int count = static_cast<int>(chosen_stages(options, false).size()) + 1;  // + lumped
    run_stage(device, progress, stage_label(count, count, "lumped performance"),
              [&] { extract_performance(device, derived, out, progress); });
  } catch (const SolverError& e) {
    // What was computed before stays: the folder is committed, and says so.
    out.failure = ExtractFailure{"lumped performance", e.what()};
  }
  return out;
}

LumpedModel derive_lumped_model(const Device& device, const ExtractOptions& options,
                                Progress& progress) {
  ExtractOutput reports;  // the stages' tables and plots are not wanted here
  const DerivedModel derived = run_stages(device, options, true, false, progress, reports);
  return lumped_model_of(device, derived);
}

// One stage on its own: its reports are not wanted, its typed result is returned.

DiaphragmStroke derive_diaphragm(const Device& device) {
  Progress quiet(false);
  ExtractOutput reports;
  DiaphragmStroke stroke;
  run_stage(device, quiet, "diaphragm", [&] { stroke = extract_diaphragm(device, reports); });
  return stroke;
}

std::vector<ValveDerivation> derive_valves(const Device& device, bool fluid_structure) {
  ExtractOptions options;
  options.fluid_structure = fluid_structure;
  options.lumped = false;
  check_stage_inputs(device, options, false);
  Progress quiet(false);
  ExtractOutput reports;
  std::vector<ValveDerivation> valves;
  run_stage(device, quiet, "valve plate",
            [&] { valves = extract_valves(device, fluid_structure, reports); });
  return valves;
}

void derive_loss_factors(const Device& device, std::vector<ValveDerivation>& valves,
                         Progress& progress) {
  ExtractOutput reports;
  run_stage(device, progress, "valve loss factors (Navier-Stokes)",
            [&] { extract_loss_factors(device, valves, reports, progress); });
}

std::vector<Table> derive_valve_gap_flow(const Device& device) {
  Progress quiet(false);
  ExtractOutput reports;
  run_stage(device, quiet, "valve gap flow", [&] { extract_valve_flow(device, reports); });
  return reports.tables;
}

void write_extract_results(const Device& device, const ExtractOutput& output,
                           const ExtractOptions& options, const ResultsDirectory& folder,
                           const std::string& version) {
  nlohmann::ordered_json doc = output.parameters.to_json(device.name, version);
  doc["device_file"] = device.source;
  // The device file itself is kept beside the results (device.yaml), fingerprinted.
  doc["device_file_copy"] = kDeviceCopyName;
  doc["device_file_sha256"] = sha256_hex(device.text);
  doc["status"] = output.failure ? nlohmann::ordered_json{{"complete", false},
                                                          {"failed_stage", output.failure->stage},
                                                          {"error", output.failure->error}}
                                 : nlohmann::ordered_json{{"complete", true}};
  doc["lumped_inputs"] = output.lumped_inputs;
  write_file(folder.path("parameters.json"), doc.dump(2) + "\n");
  write_file(folder.path(kDeviceCopyName), device.text);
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
  if (output.failure)
    s += fmt::format(
        "\nINCOMPLETE: the {} stage failed: {}\neverything before it is in the "
        "results folder\n",
        output.failure->stage, output.failure->error);
  return s;
}

}  // namespace microcomp::pipeline
