// Valve fluid-structure (Sections 3.2.6 and 4.1.5, Table 3-10): the planform
// plate FE of the tethered valve coupled to the 2-D Reynolds film under it.
//  - quasi-steady: lift, tilt and flow vs inlet pressure 1..11 kPa (Figures 4-12,
//    4-14), beside the rigid plate on a spring of the same k_v (corrected Eq.
//    3-26/3-27);
//  - transient: the modal plate after a 7 kPa inlet step with the squeeze film,
//    its ring-down fitted (fit::fit_ring_down) for zeta, the loaded frequency and
//    m_eff = k_v / omega^2 (Eq. 3-33 to 3-37). The lumped stage takes this zeta.
#include <fmt/format.h>

#include <cmath>

#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/fit/ring_down.hpp"
#include "microcomp/fit/valve_curve.hpp"
#include "microcomp/pipeline/loss_factors.hpp"
#include "microcomp/pipeline/valve_coupling.hpp"
#include "valve_names.hpp"
#include "valve_reports.hpp"

namespace microcomp::pipeline {
namespace {

nlohmann::ordered_json coupling_settings(const Valve& valve, const ValveStructure& structure) {
  return {{"model", "planform plate FE + 2-D Reynolds film (incompressible, squeeze term)"},
          {"film_vertices", structure.film().mesh.vertex_count()},
          {"structure_dofs", structure.dof_count()},
          {"initial_gap", valve.initial_gap}};
}

/// valve_flexible_curve.csv beside the rigid plate on the same spring (corrected
/// Eq. 3-26/3-27, xi = 1), with the flow regime at the hole rim; warns where the
/// gas is too fast (Mach > 0.3) for a lubrication film.
void report_flexible_curve(const Device& device, const Valve& valve, double k,
                           const cfd::ValveCurve& curve, const std::string& stem,
                           ExtractOutput& out) {
  const physics::Gas& gas = device.gas;
  const cfd::RadialGap seat{valve.seat_hole_radius, valve.plate_radius, valve.initial_gap};
  Table table{
      stem + "_flexible_curve.csv",
      {"inlet_pressure [Pa]", "lift [m]", "min_gap [m]", "tilt [rad]", "volume_flow [m^3/s]",
       "mass_flow [kg/s]", "load [N]", "iterations [-]", "rigid_lift [m]",
       "rigid_volume_flow [m^3/s]", "reynolds_at_r1 [-]", "mach_at_r1 [-]"},
      {}};
  double valid_up_to = 0.0;  // largest inlet pressure with Mach <= 0.3 at the hole rim
  bool beyond = false;
  for (const cfd::ValveOperatingPoint& p : curve.points) {
    // Rigid plate on the same spring (corrected Eq. 3-26/3-27, xi = 1), gap h0 + W/k.
    const double lift = cfd::lubrication_load(seat, p.inlet_pressure) / k;
    const double q = cfd::lubrication_flow(
        {seat.inner_radius, seat.outer_radius, valve.initial_gap + lift}, gas, p.inlet_pressure);
    // Flow regime at the hole rim with the mean gap (Eq. 3-5..3-10): the film is a
    // lubrication model, doubtful once the gas is fast (Mach > 0.3).
    const cfd::RadialGap mean{seat.inner_radius, seat.outer_radius, valve.initial_gap + p.lift};
    const double re = cfd::reynolds_number(mean, gas, p.volume_flow, seat.inner_radius);
    const double mach = cfd::mach_number(mean, gas, p.volume_flow, seat.inner_radius);
    if (mach <= 0.3 && !beyond) valid_up_to = p.inlet_pressure;
    beyond |= mach > 0.3;
    table.rows.push_back({p.inlet_pressure, p.lift, p.min_gap, p.tilt_angle, p.volume_flow,
                          p.mass_flow, p.load, static_cast<double>(p.iterations), lift, q, re,
                          mach});
  }
  if (beyond)
    out.warnings.push_back(fmt::format(
        "{}: the flexible-valve curve ({}_flexible_curve.csv) reaches Mach > 0.3 at the hole "
        "rim above {:g} kPa: the lubrication film is outside its validity there",
        valve.name, stem, valid_up_to / 1e3));
  for (const cfd::ValveCurveFailure& f : curve.failures)
    out.warnings.push_back(fmt::format("{}: flexible-valve point at {:g} kPa did not converge: {}",
                                       valve.name, f.inlet_pressure / 1e3, f.message));
  out.tables.push_back(std::move(table));
  out.plots.push_back({stem + "_flexible_lift",
                       stem + "_flexible_curve.csv",
                       "Valve lift vs inlet pressure: flexible plate FE vs rigid plate on k_v",
                       "inlet pressure [Pa]",
                       "lift [m]",
                       {{"planform FE + film", 1, 2, "linespoints"},
                        {"rigid plate on k_v (Eq. 3-26)", 1, 9, "lines"}},
                       false,
                       false});
  out.plots.push_back({stem + "_flexible_flow",
                       stem + "_flexible_curve.csv",
                       "Valve flow vs inlet pressure (Figure 4-14 form)",
                       "inlet pressure [Pa]",
                       "volume flow [m^3/s]",
                       {{"planform FE + film", 1, 5, "linespoints"},
                        {"rigid plate on k_v (Eq. 3-27)", 1, 10, "lines"}},
                       false,
                       false});
}

/// The operating point at 7 kPa, the force area, and the flexible-plate fit.
void report_curve_parameters(const Device& device, const Valve& valve, double k,
                             const ValveFsi& fsi, const nlohmann::ordered_json& settings,
                             ExtractOutput& out) {
  const std::string prefix = valve_prefix(device, valve);
  for (const cfd::ValveOperatingPoint& p : fsi.curve.points)
    if (std::abs(p.inlet_pressure - 7000.0) < 1.0) {
      out.parameters.add(prefix + "lift_at_7kPa",
                         {p.lift, "m", "quasi-steady coupling, seat-land mean deflection",
                          std::nullopt, settings});
      out.parameters.add(prefix + "flow_at_7kPa",
                         {p.mass_flow, "kg/s", "quasi-steady coupling (Figure 4-10: ~1e-6)",
                          std::nullopt, settings});
    }
  if (fsi.film_load_per_pascal) {
    const cfd::RadialGap seat{valve.seat_hole_radius, valve.plate_radius, valve.initial_gap};
    const double p_in = fsi.curve.points.front().inlet_pressure;
    nlohmann::ordered_json fs = settings;
    fs["inlet_pressure"] = p_in;
    fs["rigid_plate_closed_form"] = cfd::lubrication_load(seat, p_in) / p_in;
    out.parameters.add(prefix + "film_load_per_pascal",
                       {*fsi.film_load_per_pascal, "m^2",
                        "film load on the plate per pascal of inlet pressure (quasi-steady "
                        "coupling): the force area C_d A_v of Eq. 4-18",
                        std::nullopt, fs});
  }
  if (!fsi.flexible_fit) return;
  const fit::ValveCurveFit& vf = *fsi.flexible_fit;
  nlohmann::ordered_json fs = settings;
  fs["points"] = fsi.curve.points.size();
  fs["converged"] = vf.fit.converged;
  fs["fit_message"] = vf.fit.message;
  fs["residual_rms"] = vf.fit.residual_rms;
  fs["fe_stiffness"] = k;
  if (!vf.fit.converged) {
    out.warnings.push_back(
        fmt::format("{}: the flexible-plate fit to the coupled curve did not converge: {}",
                    valve.name, vf.fit.message));
    return;
  }
  const fit::Estimate& kv = vf.fit.estimate("k_v");
  const fit::Estimate& h0 = vf.fit.estimate("h0");
  out.parameters.add(prefix + "flexible_curve_stiffness",
                     {kv.value, "N/m",
                      "flexible-plate model (corrected Eq. 3-26/3-27, xi = 1) fitted to the "
                      "coupled curve",
                      kv.sigma, fs});
  out.parameters.add(prefix + "flexible_curve_initial_gap",
                     {h0.value, "m", "same fit: the gap at zero pressure", h0.sigma, fs});
}

/// zeta, the loaded frequency and m_eff of the ring-down; its trace and plot.
void report_ring_down(const Device& device, const Valve& valve, const ValveRingDown& rd,
                      const nlohmann::ordered_json& settings, const std::string& stem,
                      ExtractOutput& out) {
  const std::string prefix = valve_prefix(device, valve);
  nlohmann::ordered_json ts = settings;
  ts["time_step"] = rd.options.time_step;
  ts["end_time"] = rd.options.end_time;
  ts["step_pressure"] = rd.options.step_pressure;
  ts["modes"] = rd.mode_count;
  ts["fit_residual_rms"] = rd.fit.fit.residual_rms;
  ts["log_decrement_damping_ratio"] = rd.fit.log_decrement.damping_ratio;
  ts["log_decrement_frequency"] = rd.fit.log_decrement.natural_frequency;
  ts["reference_table_3_10"] = {{"damping_ratio", 0.095}, {"loaded_frequency", 4000.0}};
  out.parameters.add(prefix + "damping_ratio",
                     {rd.fit.damping_ratio.value, "-",
                      "squeeze-film ring-down fitted by a damped sinusoid (Eq. 3-33..3-35)",
                      rd.fit.damping_ratio.sigma, ts});
  out.parameters.add(prefix + "loaded_frequency",
                     {rd.fit.natural_frequency.value, "Hz",
                      "natural frequency of the fitted ring-down at 7 kPa (Eq. 3-37)",
                      rd.fit.natural_frequency.sigma, ts});
  if (rd.fit.effective_mass)
    out.parameters.add(
        prefix + "effective_mass_loaded",
        {rd.fit.effective_mass->value, "kg", "k_v / omega^2 of the ring-down (Eq. 3-36)",
         rd.fit.effective_mass->sigma, ts});
  Table trace{
      stem + "_ring_down.csv",
      {"time [s]", "lift [m]", "min_gap [m]", "volume_flow [m^3/s]", "load [N]", "fitted_lift [m]"},
      {}};
  const auto& e = rd.fit;
  for (const cfd::ValveTransientSample& s : rd.transient.samples)
    trace.rows.push_back(
        {s.time, s.lift, s.min_gap, s.volume_flow, s.load,
         fit::damped_sinusoid(s.time, e.amplitude.value, e.damping_ratio.value,
                              e.natural_frequency.value, e.phase.value, e.offset.value)});
  out.tables.push_back(std::move(trace));
  out.plots.push_back(
      {stem + "_ring_down",
       stem + "_ring_down.csv",
       fmt::format("Valve ring-down after a {:g} kPa step (zeta = {:.3f})",
                   rd.options.step_pressure / 1e3, e.damping_ratio.value),
       "time [s]",
       "lift [m]",
       {{"planform FE + squeeze film", 1, 2, "lines"}, {"fitted damped sinusoid", 1, 6, "lines"}},
       false,
       false});
  out.notes.push_back(fmt::format(
      "{}: FSI ring-down at {:g} kPa: zeta = {:.4f} +- {:.2g}, loaded f = {:.0f} Hz (Table 3-10: "
      "0.095, 4.0 kHz); the lumped stage uses this zeta unless the device pins damping_ratio",
      valve.name, rd.options.step_pressure / 1e3, e.damping_ratio.value, e.damping_ratio.sigma,
      e.natural_frequency.value));
}

}  // namespace

ValveFsi compute_valve_fsi(const Device& device, const Valve& valve,
                           const ValveStructure& structure) {
  const physics::Gas& gas = device.gas;
  ValveFsi fsi;
  std::vector<double> pressures;
  for (int i = 1; i <= 11; ++i) pressures.push_back(1000.0 * i);
  fsi.curve =
      cfd::sweep_valve_curve(structure.film(), gas, structure.static_deflection(), pressures);
  // The force on the plate per pascal at the lowest pressure, where the plate is
  // nearest its rest gap: C_d A_v of Eq. 4-18 (the film's log pressure profile
  // over the seat land plus the full pressure on the hole).
  if (!fsi.curve.points.empty())
    fsi.film_load_per_pascal =
        fsi.curve.points.front().load / fsi.curve.points.front().inlet_pressure;

  // The flexible-plate valve model (corrected Eq. 3-26/3-27, xi = 1) fitted to the
  // coupled curve for k_v and the initial gap: the fit `microcomp fit valve-curve`
  // applies to a measured curve, here on the simulated one. It recovers the FE k_v
  // up to the plate's own bending under the film load.
  std::vector<fit::ValveCurvePoint> points;
  for (const cfd::ValveOperatingPoint& p : fsi.curve.points)
    points.push_back({p.inlet_pressure, p.volume_flow, 0.0});
  if (points.size() >= 3) {
    fit::FlexiblePlateOptions fo;
    fo.fit_xi = false;
    fo.xi = 1.0;
    fo.fit_initial_gap = true;
    fo.initial_gap = valve.initial_gap;
    fsi.flexible_fit = fit::fit_flexible_plate(points, {valve.seat_hole_radius, valve.plate_radius},
                                               {gas.viscosity, gas.density}, fo);
  }
  fsi.ring_down = valve_ring_down(device, structure);  // the 7 kPa step
  return fsi;
}

void report_valve_fsi(const Device& device, const Valve& valve, const ValveStructure& structure,
                      const ValveFsi& fsi, ExtractOutput& out) {
  const std::string stem = device.valves.size() == 1 ? std::string("valve") : "valve_" + valve.name;
  const nlohmann::ordered_json settings = coupling_settings(valve, structure);
  report_flexible_curve(device, valve, structure.stiffness(), fsi.curve, stem, out);
  report_curve_parameters(device, valve, structure.stiffness(), fsi, settings, out);
  report_ring_down(device, valve, fsi.ring_down, settings, stem, out);
}

}  // namespace microcomp::pipeline
