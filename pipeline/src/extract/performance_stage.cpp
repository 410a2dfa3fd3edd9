// The lumped compressor (Chapter 4, Section 5.3): maximum pressure rise at zero
// flow, flow at zero back pressure, and the performance curve between them,
// each at the periodic steady state of the CVODE-integrated model.
#include "performance_stage.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <tuple>

#include "lumped_inputs.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/lumped/performance.hpp"
#include "microcomp/lumped/units.hpp"
#include "valve_names.hpp"

namespace microcomp::pipeline {
namespace {

constexpr int kCurvePoints = 16;
constexpr double kMaxStrokesPerPeriod = 4.0;  // longer common periods: see compute_performance
constexpr int kLongPeriodCycles = 40;         // common periods per periodic solve, at most
// windows per quasi-periodic solve, at most: the running means are judged at 4, 8,
// ..., 128 windows (2560 strokes at 20 per window)
constexpr int kRunningMeanWindows = 130;
constexpr int kLongPeriodCurvePoints = 6;
// The dynamic diaphragm's survey (see survey_frequencies) and its refinement at
// each peak: by default (FrequencySweep) 9 points and 2 rounds of 4 points each,
// which shrink the bracket from the survey's spacing (1/8 of the sealed
// resonance) by 5 x 5 = 25, to 0.5% of it.
constexpr int kRefinePoints = 4;
// Without a lift stop a plate lifting this many rest gaps is suspect (it would
// hit the housing long before in most devices).
constexpr double kUnstoppedLiftWarning = 10.0;

const char* flow_law_name(lumped::ValveFlowModel model) {
  switch (model) {
    case lumped::ValveFlowModel::bernoulli:
      return "Bernoulli (Eq. 4-12..4-17)";
    case lumped::ValveFlowModel::lubrication:
      return "lubrication with loss factors (Eq. 3-14)";
    case lumped::ValveFlowModel::loss_table:
      return "lubrication with loss factors interpolated in the gap (Eq. 3-14)";
    case lumped::ValveFlowModel::flow_table:
      return "Navier-Stokes flow table Q(h, dp), interpolated";
  }
  return "";
}

/// Per flow-order valve: its flow model and where its damping came from.
nlohmann::ordered_json valve_settings(const LumpedModel& model) {
  nlohmann::ordered_json valves = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < model.compressor.valves.size(); ++i) {
    const lumped::Valve& v = model.compressor.valves[i];
    nlohmann::ordered_json entry = {{"flow_model", flow_law_name(v.flow_model)},
                                    {"damping_ratio", v.damping_ratio}};
    for (const LumpedInput& in : model.inputs)
      if (in.component.starts_with(fmt::format("valve {} (", i + 1))) {
        if (entry.find("component") == entry.end()) entry["component"] = in.component;
        if (in.quantity == "damping_ratio") entry["damping_source"] = in.source;
      }
    valves.push_back(std::move(entry));
  }
  return valves;
}

std::string stroke_model_name(lumped::StrokeModel model) {
  switch (model) {
    case lumped::StrokeModel::constant:
      return "constant (Eq. 4-11)";
    case lumped::StrokeModel::diaphragm:
      return "diaphragm: C_E U(t) + C_P (P_c - P_ref)";
    case lumped::StrokeModel::dynamic:
      break;
  }
  return "dynamic: the diaphragm's modes as oscillators in the chamber gas";
}

nlohmann::ordered_json solver_settings(const lumped::SolverOptions& o, const LumpedModel& model) {
  const lumped::Compressor& c = model.compressor;
  return {{"model",
           "lumped chambers (Eq. 4-7..4-11), dynamic valves with seat events (Eq. 4-18..4-20), "
           "Bernoulli flow (Eq. 4-12..4-17), sealed-reverse leak (Eq. 5-1..5-3); CVODE BDF"},
          {"relative_tolerance", o.relative_tolerance},
          {"periodic_tolerance", o.periodic_tolerance},
          {"stages", c.stages.size()},
          {"stroke_model", stroke_model_name(c.stages.front().stroke_model)},
          {"cycle", lumped::find_common_period(c.stages)
                        ? "periodic over the common period of the stage drives"
                        : "running means over windows of strokes: the stage drives share no "
                          "period"},
          {"valves", valve_settings(model)},
          {"inputs", "lumped_inputs of parameters.json: every input with its source"}};
}

/// One line per valve: the plate and damping inputs and where they came from.
void note_valve_inputs(const LumpedModel& model, ExtractOutput& out) {
  std::map<std::string, std::string> lines;
  std::vector<std::string> order;
  for (const LumpedInput& in : model.inputs) {
    if (!in.component.starts_with("valve")) continue;
    if (in.quantity != "stiffness" && in.quantity != "effective_mass" &&
        in.quantity != "damping_ratio")
      continue;
    if (!lines.count(in.component)) order.push_back(in.component);
    // A pinned value shows the derived one beside it (its reason says both).
    const auto derived = in.reason.find("derived: ");
    lines[in.component] +=
        fmt::format("{}{} = {:.4g} {} [{}{}]", lines[in.component].empty() ? "" : ", ", in.quantity,
                    in.value, in.unit, in.source,
                    derived == std::string::npos ? "" : "; pinned, " + in.reason.substr(derived));
  }
  for (const std::string& c : order)
    out.notes.push_back(fmt::format("lumped stage, {}: {}", c, lines[c]));
}

/// The same device with every valve value its lumped block gives for k_v, m_eff
/// and zeta pinned (e.g. Table 3-10's), or nothing when it gives none; `what`
/// lists the pins.
std::optional<Device> with_device_valve_values(const Device& device, std::string& what) {
  Device pinned = device;
  for (Valve& v : pinned.valves)
    for (const auto& [key, given] : {std::pair{"stiffness", v.lumped.stiffness},
                                     std::pair{"effective_mass", v.lumped.effective_mass},
                                     std::pair{"damping_ratio", v.lumped.damping_ratio}})
      if (given && !v.lumped.pinned(key)) {
        v.lumped.use.emplace_back(key);
        what += fmt::format("{}{} {} = {:.4g}", what.empty() ? "" : ", ", v.name, key, *given);
      }
  if (what.empty()) return std::nullopt;
  return pinned;
}

/// What the lumped stage computed on the adapter's model.
struct LumpedPerformance {
  LumpedModel model;
  lumped::SolverOptions options;
  double common_period = 0.0;       // s, of the stage drives
  double strokes_per_period = 0.0;  // of stage 1 in the common period (or the window)
  bool quasi_periodic = false;      // no common period: running means over windows
  lumped::MaxPressureResult max;
  std::vector<lumped::OperatingPoint> curve;       // 0 .. max pressure rise
  std::vector<lumped::FrequencyPoint> sweep;       // zero-flow rise and free flow vs drive
  lumped::FrequencyPeak best_pressure, best_flow;  // the sweep refined at each peak
  /// The same maximum with the device file's valve values pinned, and the pins.
  std::optional<lumped::MaxPressureResult> with_device_valves;
  std::string device_valve_pins;
};

/// The frequencies of the survey and the drive itself: the device's
/// `frequency_sweep` points evenly from .. to; without bounds, a decade grid for
/// the kinematic stroke models and 0.5 .. 1.5 x stage 1's sealed-chamber
/// resonance (its first mode on the gas spring) for the dynamic diaphragm, where
/// the pump's response peaks. (Far below it the open valves ring for hundreds of
/// drive periods and the periodic search costs more than it tells; a survey
/// reaching there leaves those points out with a warning.)
std::vector<double> survey_frequencies(const lumped::Compressor& c, const FrequencySweep& sweep) {
  const lumped::Stage& s = c.stages.front();
  std::vector<double> freqs = {100, 200, 500, 1000, 2000, 3000, 4000, 5000, 7000, 10000};
  const bool dynamic = s.stroke_model == lumped::StrokeModel::dynamic;
  if (dynamic || sweep.from || sweep.to) {
    const double fc = dynamic ? s.sealed_chamber_frequency(c.gas) : s.frequency;
    const double lo = sweep.from.value_or(0.5 * fc), hi = sweep.to.value_or(1.5 * fc);
    MICROCOMP_REQUIRE(lo < hi, "frequency_sweep",
                      fmt::format("the survey runs from {:.4g} Hz to {:.4g} Hz: give from below "
                                  "to (the default bound is {:.4g} Hz)",
                                  lo, hi, sweep.from ? 1.5 * fc : 0.5 * fc));
    freqs.clear();
    for (int i = 0; i < sweep.points; ++i)
      freqs.push_back(lo + (hi - lo) * double(i) / (sweep.points - 1));
  }
  freqs.push_back(s.frequency);
  std::sort(freqs.begin(), freqs.end());
  freqs.erase(std::unique(freqs.begin(), freqs.end()), freqs.end());
  return freqs;
}

/// The maximum pressure rise, the same with the device file's valve values
/// pinned (not for long common periods), and the curve between zero and it.
void compute_maximum_and_curve(const Device& device, const DerivedModel& derived,
                               LumpedPerformance& r, Progress& progress) {
  const lumped::Compressor& compressor = r.model.compressor;
  r.max = lumped::max_pressure_rise(compressor, r.options);
  // A compressor that does not pump forward has no zero-flow back pressure to
  // find: that is a result (reported), not a solver failure.
  if (!r.max.converged && r.max.pumps_forward)
    throw SolverError("maximum-pressure search (zero-flow back pressure)",
                      fmt::format("{} after {} periodic solves", r.max.message, r.max.evaluations));
  if (r.strokes_per_period <= kMaxStrokesPerPeriod + 1e-9)
    if (const auto pinned = with_device_valve_values(device, r.device_valve_pins))
      r.with_device_valves =
          lumped::max_pressure_rise(lumped_model_of(*pinned, derived).compressor, r.options);
  const int points =
      r.strokes_per_period > kMaxStrokesPerPeriod + 1e-9 ? kLongPeriodCurvePoints : kCurvePoints;
  std::vector<double> back_pressures;
  const double top = r.max.pumps_forward ? r.max.max_pressure_rise : 0.0;
  for (int i = 0; i < points; ++i) back_pressures.push_back(top * i / (points - 1));
  if (!r.max.pumps_forward) back_pressures.resize(1);
  r.curve = lumped::performance_curve(compressor, back_pressures, r.options, 0,
                                      progress.counter("performance curve"));
  for (const auto& p : r.curve)
    if (!p.converged)
      throw SolverError("performance curve point",
                        fmt::format("back pressure {:.1f} Pa: {}", p.back_pressure, p.message));
}

/// The frequency survey: a survey, not the headline numbers, so a point that does
/// not settle within a few hundred cycles is left out with a warning instead of
/// stalling extract; refined at each peak for the dynamic diaphragm.
void compute_frequency_survey(const Device& device, LumpedPerformance& r, Progress& progress) {
  const lumped::Compressor& compressor = r.model.compressor;
  lumped::SolverOptions survey = r.options;
  survey.max_cycles = 400;
  const FrequencySweep& sweep = device.frequency_sweep;
  r.sweep = lumped::frequency_sweep(compressor, survey_frequencies(compressor, sweep), survey, {},
                                    0, progress.counter("frequency survey"));
  if (compressor.stages.front().stroke_model != lumped::StrokeModel::dynamic) return;
  r.best_pressure = lumped::refine_frequency_peak(
      compressor, r.sweep, lumped::SweepObjective::pressure_rise, sweep.refine_rounds,
      kRefinePoints, survey, {}, 0, progress.counter("pressure peak refinement"));
  r.best_flow = lumped::refine_frequency_peak(
      compressor, r.best_pressure.points, lumped::SweepObjective::free_flow, sweep.refine_rounds,
      kRefinePoints, survey, {}, 0, progress.counter("flow peak refinement"));
  r.sweep = r.best_flow.points;
}

LumpedPerformance compute_performance(const Device& device, const DerivedModel& derived,
                                      LumpedModel model, Progress& progress) {
  LumpedPerformance r;
  r.model = std::move(model);
  // Stages at unrelated frequencies repeat only after their common period (4.8
  // and 5.26 kHz: 50 ms, 240 strokes of stage 1): each periodic solve then
  // integrates whole common periods, so the state is exactly periodic, at the
  // cost of hundreds of strokes per cycle; the curve is thinned and the
  // frequency survey and the device-valve comparison are left out (and said so).
  const lumped::Compressor& c = r.model.compressor;
  // Drives that share no period at all are quasi-periodic: each solve averages
  // windows of strokes (lumped::SolverOptions::running_mean_window), thinned alike.
  const std::optional<double> period = lumped::find_common_period(c.stages);
  r.quasi_periodic = !period;
  r.common_period = period ? *period : r.options.running_mean_window / c.stages.front().frequency;
  r.strokes_per_period = r.common_period * c.stages.front().frequency;
  if (r.strokes_per_period > kMaxStrokesPerPeriod + 1e-9) {
    r.options.max_cycles = r.quasi_periodic ? kRunningMeanWindows : kLongPeriodCycles;
    r.options.subharmonic_orders = 1;
  }
  compute_maximum_and_curve(device, derived, r, progress);
  if (r.strokes_per_period <= kMaxStrokesPerPeriod + 1e-9)
    compute_frequency_survey(device, r, progress);
  return r;
}

/// The headline numbers: max pressure rise and ratio, flow at zero back pressure.
void report_maximum(const Device& device, const LumpedPerformance& r, ExtractOutput& out) {
  const lumped::MaxPressureResult& max = r.max;
  nlohmann::ordered_json settings = solver_settings(r.options, r.model);
  settings["evaluations"] = max.evaluations;
  settings["cycles"] = max.total_cycles;
  settings["rhs_evaluations"] = max.stats.rhs_evaluations;
  settings["pumps_forward"] = max.pumps_forward;
  settings["scan_intervals"] = lumped::MaxPressureOptions{}.scan_intervals;
  settings["further_zero_flow_back_pressures"] = max.further_crossings;
  if (device.measured.max_pressure_rise) settings["measured"] = *device.measured.max_pressure_rise;
  out.parameters.add(
      "performance.max_pressure_rise",
      {max.max_pressure_rise, "Pa",
       "the lowest back pressure of zero cycle-mean outlet flow: flow(back pressure) scanned "
       "upward, the first sign change refined by Brent's method",
       std::nullopt, settings});
  if (!max.further_crossings.empty())
    out.warnings.push_back(fmt::format(
        "performance: the flow changes sign again at {} Pa back pressure (a multi-valued "
        "performance curve); max_pressure_rise is the first crossing",
        fmt::join(max.further_crossings, ", ")));
  out.parameters.add(
      "performance.max_pressure_ratio",
      {max.max_pressure_ratio, "-", "(P_in + max pressure rise) / P_in", std::nullopt, settings});
  const double rho0 = r.model.compressor.gas.density;
  nlohmann::ordered_json flow_settings = solver_settings(r.options, r.model);
  flow_settings["sccm"] = lumped::kg_per_s_to_sccm(max.flow_at_zero_back_pressure);
  if (device.measured.max_flow)
    flow_settings["measured_sccm"] = lumped::kg_per_s_to_sccm(*device.measured.max_flow);
  out.parameters.add("performance.max_flow",
                     {max.flow_at_zero_back_pressure / rho0, "m^3/s",
                      "cycle-mean outlet flow at zero back pressure, as volume at the inlet "
                      "density",
                      std::nullopt, flow_settings});
  out.parameters.add(
      "performance.max_mass_flow",
      {max.flow_at_zero_back_pressure, "kg/s", "cycle-mean outlet mass flow at zero back pressure",
       std::nullopt, flow_settings});
  out.notes.push_back(fmt::format(
      "performance: max pressure rise {:.3f} kPa, max flow {:.3f} sccm{}",
      max.max_pressure_rise / 1e3, lumped::kg_per_s_to_sccm(max.flow_at_zero_back_pressure),
      device.measured.max_pressure_rise && device.measured.max_flow
          ? fmt::format(" (measured {:.3g} kPa, {:.3g} sccm)",
                        *device.measured.max_pressure_rise / 1e3,
                        lumped::kg_per_s_to_sccm(*device.measured.max_flow))
          : std::string()));
  if (!max.pumps_forward)
    out.warnings.push_back(
        "the lumped model does not pump forward at this drive: the outlet flow at zero back "
        "pressure is not positive (see performance_curve.csv and `microcomp simulate`)");
}

/// What the device file's own valve values would predict, beside the derived ones.
void report_device_valve_values(const LumpedPerformance& r, ExtractOutput& out) {
  if (!r.with_device_valves) return;
  const lumped::MaxPressureResult& max = *r.with_device_valves;
  if (!max.converged && max.pumps_forward) {
    out.warnings.push_back(
        "with the device file's valve values pinned the maximum-pressure search did not "
        "converge: " +
        max.message);
    return;
  }
  const nlohmann::ordered_json settings = {{"pinned", r.device_valve_pins},
                                           {"pumps_forward", max.pumps_forward}};
  out.parameters.add("performance.device_valve_values.max_pressure_rise",
                     {max.max_pressure_rise, "Pa",
                      "as performance.max_pressure_rise, with the device file's k_v, m_eff, zeta "
                      "pinned in place of the derived ones",
                      std::nullopt, settings});
  out.parameters.add("performance.device_valve_values.max_mass_flow",
                     {max.flow_at_zero_back_pressure, "kg/s",
                      "as performance.max_mass_flow, with the device file's k_v, m_eff, zeta "
                      "pinned in place of the derived ones",
                      std::nullopt, settings});
  out.notes.push_back(fmt::format(
      "performance with the device file's valve values pinned ({}): max pressure rise {:.3f} kPa, "
      "max flow {:.3f} sccm",
      r.device_valve_pins, max.max_pressure_rise / 1e3,
      lumped::kg_per_s_to_sccm(max.flow_at_zero_back_pressure)));
}

double total_reactive_power(const lumped::OperatingPoint& p) {
  double q = 0.0;
  for (const lumped::NodeResult& n : p.nodes) q += n.reactive_power;
  return q;
}

/// frequency_sweep.csv: the survey (refined at the peaks for the dynamic
/// diaphragm), with the diaphragm's motion at zero flow and at free flow.
void report_frequency_sweep(const LumpedPerformance& r, double valve_f, ExtractOutput& out) {
  Table by_frequency{
      "frequency_sweep.csv",
      {"frequency [Hz]", "max_pressure_rise [Pa]", "flow_at_zero_back_pressure [sccm]",
       "pumps_forward [-]", "center_deflection_amplitude_zero_flow [m]",
       "center_deflection_amplitude_free_flow [m]", "stroke_volume_zero_flow [m^3]",
       "stroke_volume_free_flow [m^3]", "periodic_change_zero_flow [-]",
       "mass_residual_zero_flow [-]", "periodic_change_free_flow [-]",
       "mass_residual_free_flow [-]"},
      {}};
  for (const auto& p : r.sweep) {
    if (!p.result.converged && p.result.pumps_forward) {
      out.warnings.push_back(
          fmt::format("frequency sweep: {:.0f} Hz left out ({})", p.frequency, p.result.message));
      continue;
    }
    const lumped::OperatingPoint& zero_point = p.result.at_max_pressure.nodes.empty()
                                                   ? p.result.at_zero_back_pressure
                                                   : p.result.at_max_pressure;
    const lumped::OperatingPoint& free_point = p.result.at_zero_back_pressure;
    const lumped::NodeResult& zero_flow = zero_point.nodes[0];
    const lumped::NodeResult& free_flow = free_point.nodes[0];
    by_frequency.rows.push_back(
        {p.frequency, p.result.max_pressure_rise,
         lumped::kg_per_s_to_sccm(p.result.flow_at_zero_back_pressure),
         p.result.pumps_forward ? 1.0 : 0.0, zero_flow.center_deflection_amplitude,
         free_flow.center_deflection_amplitude, zero_flow.max_volume - zero_flow.min_volume,
         free_flow.max_volume - free_flow.min_volume, zero_point.cycle_change,
         zero_point.mass_residual, free_point.cycle_change, free_point.mass_residual});
  }
  out.tables.push_back(std::move(by_frequency));
  const std::string sweep_title =
      fmt::format("Lumped model vs drive frequency (valve natural frequency {:.0f} Hz)", valve_f);
  const std::vector<PlotMarker> drive = {
      {r.model.compressor.stages.front().frequency, "device drive"},
      {valve_f, "valve sqrt(k_v/m_eff)"}};
  out.plots.push_back({"frequency_sweep_pressure",
                       "frequency_sweep.csv",
                       sweep_title,
                       "stage 1 drive frequency [Hz]",
                       "max pressure rise [Pa]",
                       {{"zero-flow pressure rise", 1, 2, "linespoints"}},
                       true,
                       false,
                       drive});
  out.plots.push_back({"frequency_sweep_flow",
                       "frequency_sweep.csv",
                       sweep_title,
                       "stage 1 drive frequency [Hz]",
                       "flow at zero back pressure [sccm]",
                       {{"free flow", 1, 3, "linespoints"}},
                       true,
                       false,
                       drive});
  if (r.model.compressor.stages.front().stroke_model == lumped::StrokeModel::dynamic)
    out.plots.push_back({"frequency_sweep_deflection",
                         "frequency_sweep.csv",
                         "Diaphragm center deflection amplitude vs drive frequency",
                         "stage 1 drive frequency [Hz]",
                         "center deflection amplitude [m]",
                         {{"zero flow", 1, 5, "linespoints"}, {"free flow", 1, 6, "linespoints"}},
                         true,
                         false,
                         drive});
}

/// The device's measured end points of its performance curve (zero-flow pressure
/// rise, flow at zero back pressure), in the curve's units, for the plot overlay.
std::optional<Table> measured_end_points(const Device& device) {
  const Measured& m = device.measured;
  if (!m.max_pressure_rise && !m.max_flow) return std::nullopt;
  Table t{"performance_measured.csv", {"back_pressure [Pa]", "outlet_flow [sccm]"}, {}};
  if (m.max_flow) t.rows.push_back({0.0, lumped::kg_per_s_to_sccm(*m.max_flow)});
  if (m.max_pressure_rise) t.rows.push_back({*m.max_pressure_rise, 0.0});
  return t;
}

/// The frequencies of the largest pressure rise and free flow (dynamic diaphragm).
void report_best_frequencies(const Device& device, const LumpedPerformance& r, ExtractOutput& out) {
  if (r.best_pressure.points.empty()) return;
  for (const auto& [name, peak, what] :
       {std::tuple{"performance.best_frequency_pressure", &r.best_pressure,
                   "stage-1 drive frequency of the largest zero-flow pressure rise"},
        std::tuple{"performance.best_frequency_flow", &r.best_flow,
                   "stage-1 drive frequency of the largest flow at zero back pressure"}}) {
    nlohmann::ordered_json settings = {
        {"method", "survey refined at the peak, then a parabola through the best 3 points"},
        {"bracket", peak->bracket},
        {"evaluated_frequencies", peak->points.size()}};
    if (device.measured.frequency_at_max_pressure && std::string(name).ends_with("pressure"))
      settings["measured"] = *device.measured.frequency_at_max_pressure;
    out.parameters.add(name, {peak->frequency, "Hz", what, std::nullopt, settings});
  }
}

/// Electrical power and efficiency (dynamic diaphragm): at free flow and the
/// best point of the curve.
void report_energy(const LumpedPerformance& r, ExtractOutput& out) {
  if (r.curve.empty() || !(r.curve.front().electrical_power > 0.0)) return;
  const lumped::OperatingPoint& free_flow = r.curve.front();
  const lumped::Stage& s = r.model.compressor.stages.front();
  nlohmann::ordered_json settings = {{"back_pressure", free_flow.back_pressure},
                                     {"voltage_amplitude", s.drive_amplitude},
                                     {"frequency", s.frequency},
                                     {"clamped_capacitance", s.clamped_capacitance},
                                     {"dielectric_loss_tangent", s.dielectric_loss_tangent},
                                     {"reactive_power", total_reactive_power(free_flow)},
                                     {"current_amplitude", free_flow.nodes[0].current_amplitude}};
  // where the power goes (lumped::EnergyBalance): what is not delivered is
  // dissipated in the plate, the piezo or the valves' gaps
  const lumped::EnergyBalance& e = free_flow.energy;
  settings["dielectric_loss"] = e.dielectric_loss;
  settings["diaphragm_damping"] = e.diaphragm_damping;
  settings["compression_power"] = e.compression_power;
  settings["flow_dissipation"] = e.flow_dissipation;
  settings["balance_residual"] = e.residual;
  out.parameters.add("performance.electrical_power",
                     {free_flow.electrical_power, "W",
                      "mean U I at zero back pressure: the piezo's work on the plate plus the "
                      "dielectric loss of C0",
                      std::nullopt, settings});
  const auto best =
      std::max_element(r.curve.begin(), r.curve.end(),
                       [](const auto& a, const auto& b) { return a.efficiency < b.efficiency; });
  out.parameters.add(
      "performance.efficiency_max",
      {best->efficiency,
       "-",
       "largest isothermal efficiency on the curve: m_out (P0/rho0) ln(P_out/P0) over the "
       "electrical power",
       std::nullopt,
       {{"back_pressure", best->back_pressure},
        {"pneumatic_power", best->pneumatic_power},
        {"compression_power", best->energy.compression_power},
        {"flow_dissipation", best->energy.flow_dissipation},
        {"electrical_power", best->electrical_power}}});
}

/// A plate resting open with no stop that lifts far beyond its rest gap.
void warn_unstopped_lift(const LumpedPerformance& r, ExtractOutput& out) {
  const lumped::Compressor& c = r.model.compressor;
  for (std::size_t k = 0; k < c.valve_count(); ++k) {
    const lumped::Valve& v = c.valve_at(k);
    if (v.lift_stop > 0.0 || !(v.initial_gap > 0.0)) continue;
    double lift = 0.0;
    for (const auto& p : r.curve) lift = std::max(lift, p.valves[k].max_lift);
    if (lift > kUnstoppedLiftWarning * v.initial_gap)
      out.warnings.push_back(fmt::format(
          "valve {}: lifts {:.3g} um, {:.0f} x its rest gap, and the device gives no lift stop "
          "(valves[].lumped.lift_stop)",
          k + 1, lift * 1e6, lift / v.initial_gap));
  }
}

/// performance_curve.csv and frequency_sweep.csv with their plots, and the
/// stage-1 inlet valve's natural frequency they are read against.
void report_curves(const Device& device, const LumpedPerformance& r, ExtractOutput& out) {
  Table curve{
      "performance_curve.csv",
      {"back_pressure [Pa]", "outlet_mass_flow [kg/s]", "outlet_flow [sccm]", "pressure_ratio [-]",
       "rectification_efficiency_stage1 [-]", "cycles [-]", "electrical_power [W]",
       "reactive_power [var]", "pneumatic_power [W]", "efficiency [-]",
       "center_deflection_amplitude_stage1 [m]", "stroke_volume_stage1 [m^3]",
       "periodic_change [-]", "mass_residual [-]", "compression_power [W]", "flow_dissipation [W]",
       "diaphragm_damping [W]", "valve_plate_damping [W]"},
      {}};
  for (const auto& p : r.curve)
    curve.rows.push_back({p.back_pressure, p.outlet_mass_flow,
                          lumped::kg_per_s_to_sccm(p.outlet_mass_flow), p.pressure_ratio,
                          p.rectification_efficiency.empty() ? 0.0 : p.rectification_efficiency[0],
                          double(p.cycles), p.electrical_power, total_reactive_power(p),
                          p.pneumatic_power, p.efficiency, p.nodes[0].center_deflection_amplitude,
                          p.nodes[0].max_volume - p.nodes[0].min_volume, p.cycle_change,
                          p.mass_residual, p.energy.compression_power, p.energy.flow_dissipation,
                          p.energy.diaphragm_damping, p.energy.plate_damping});
  out.tables.push_back(std::move(curve));
  // Where the device pumps, beside the valve's own natural frequency sqrt(k/m)/(2 pi).
  const lumped::Valve& inlet = r.model.compressor.valve_at(0);
  const double valve_f =
      std::sqrt(inlet.stiffness / inlet.effective_mass) / (2.0 * std::numbers::pi);
  out.parameters.add("valve.natural_frequency",
                     {valve_f,
                      "Hz",
                      "sqrt(k_v / m_eff) / (2 pi) of the stage-1 inlet valve",
                      std::nullopt,
                      {{"stiffness", inlet.stiffness}, {"effective_mass", inlet.effective_mass}}});
  report_frequency_sweep(r, valve_f, out);
  PlotSpec plot{"performance_curve",
                "performance_curve.csv",
                "Performance curve (lumped model, periodic steady state)",
                "back pressure [Pa]",
                "outlet flow [sccm]",
                {{"lumped model", 1, 3, "linespoints"}},
                false,
                false};
  if (std::optional<Table> measured = measured_end_points(device)) {
    plot.series.push_back(
        {"measured (device file)", 1, 2, "points pt 7 ps 1.5", measured->file_name});
    out.tables.push_back(std::move(*measured));
  }
  out.plots.push_back(std::move(plot));
}

}  // namespace

void extract_performance(const Device& device, const DerivedModel& derived, ExtractOutput& out,
                         Progress& progress) {
  // The model and its inputs are reported before the runs, so a failed run
  // still leaves what it ran on.
  LumpedModel model = lumped_model_of(device, derived);
  out.lumped_inputs = lumped_inputs_json(model.inputs);
  out.lumped_model = model.compressor;
  note_valve_inputs(model, out);
  const LumpedPerformance r = compute_performance(device, derived, std::move(model), progress);
  if (r.quasi_periodic)
    out.notes.push_back(fmt::format(
        "performance: the stage frequencies share no period (none within 1000 strokes of "
        "stage 1); each operating point is a running mean over windows of {:.0f} strokes, grown "
        "until its halves agree to {:g} of the flow scale ({} windows at most), the curve has "
        "{} points, and the frequency survey and the device-valve comparison are left out",
        r.strokes_per_period, r.options.running_mean_tolerance, kRunningMeanWindows,
        kLongPeriodCurvePoints));
  else if (r.strokes_per_period > kMaxStrokesPerPeriod + 1e-9)
    out.notes.push_back(fmt::format(
        "performance: the stage frequencies repeat every {:.0f} strokes of stage 1 (common "
        "period {:.4g} s); each operating point is periodic over whole common periods ({} of "
        "them at most), the curve has {} points, and the frequency survey and the device-valve "
        "comparison are left out",
        r.strokes_per_period, r.common_period, kLongPeriodCycles, kLongPeriodCurvePoints));
  report_maximum(device, r, out);
  report_device_valve_values(r, out);
  report_curves(device, r, out);
  report_best_frequencies(device, r, out);
  report_energy(r, out);
  warn_unstopped_lift(r, out);
}

}  // namespace microcomp::pipeline
