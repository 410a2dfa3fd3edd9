// The dynamic compressor: the built-in device's diaphragm modes (plate FE) as
// oscillators in its chamber gas, judged against the closed forms of the model's
// limits (a sealed chamber's gas spring, the quasi-static diaphragm model, the
// work balance over a cycle, the piezo's capacitance), and the device's
// predicted frequency response and electrical side reported beside the
// measurement (Sections 6.2, 3.1).
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "../extract/lumped_inputs.hpp"
#include "../extract/model_inputs.hpp"
#include "../validation_cases.hpp"
#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/laminate.hpp"
#include "microcomp/lumped/performance.hpp"
#include "microcomp/lumped/units.hpp"
#include "microcomp/pipeline/embedded_files.hpp"

namespace microcomp::pipeline {
namespace {

/// The built-in device's stage 1 on its own: the FE modes, the chamber, no valves
/// worth counting (ideal, 1e-30 m^2), undamped, no drive.
lumped::Compressor sealed_chamber(const lumped::Compressor& device, double dead_volume) {
  lumped::Compressor c;
  c.gas = device.gas;
  lumped::Stage s = device.stages.front();
  s.dead_volume = dead_volume;
  s.drive_amplitude = 0.0;
  s.frequency = 200.0;  // one recorded cycle of 5 ms holds ~35 periods of the ring
  for (lumped::DiaphragmMode& m : s.diaphragm_modes) m.damping_ratio = 0.0;
  c.stages = {s};
  c.valve.response = lumped::ValveResponse::ideal;
  c.valve.ideal_open_area = 1e-30;
  return c;
}

/// Free ring of the sealed chamber, released from a deflection of the first mode
/// that changes the volume by 1e-4.
double sealed_ring(const lumped::Compressor& c) {
  const lumped::Stage& s = c.stages.front();
  lumped::PeriodicState start;
  start.node_pressures = {c.gas.ambient_pressure};
  start.lifts = start.velocities = {0.0, 0.0};
  start.seated = {1, 1};
  start.modal_coordinates.assign(s.diaphragm_modes.size(), 0.0);
  start.modal_velocities.assign(s.diaphragm_modes.size(), 0.0);
  start.modal_coordinates[0] = 1e-4 * s.dead_volume / s.diaphragm_modes[0].volume_per_coordinate;
  lumped::SolverOptions o;
  o.relative_tolerance = 1e-9;
  lumped::TraceOptions t;
  t.from_periodic_state = false;
  t.initial_state = &start;
  t.samples_per_cycle = 40000;
  const lumped::Trace trace = lumped::simulate(c, 0.0, o, t);
  return lumped::oscillation_frequency(trace.time, trace.node_volumes[0]);
}

void sealed_chamber_cases(const lumped::Compressor& device, std::vector<ValidationCase>& cases) {
  const double vd = device.stages.front().dead_volume;
  for (const auto& [scale, name] :
       {std::pair{1.0, "built_in_chamber"}, std::pair{1000.0, "chamber_x1000"}}) {
    const lumped::Compressor c = sealed_chamber(device, scale * vd);
    const double closed = c.stages.front().sealed_chamber_frequency(c.gas);
    cases.push_back(compare(
        fmt::format("dynamic.sealed_{}.coupled_frequency", name),
        "f1 sqrt(1 + Gamma^2 / (k C_gas)), C_gas = V / (n P0)", closed, sealed_ring(c), "Hz",
        Tolerance::relative(1e-4),
        fmt::format("first FE mode ({:.1f} Hz free) in a sealed chamber of {:.3g} m^3, free ring "
                    "timed by its crossings; the gas raises it by {:.4f}",
                    c.stages.front().diaphragm_modes.front().natural_frequency(), scale * vd,
                    closed / c.stages.front().diaphragm_modes.front().natural_frequency())));
  }
}

/// At 10 Hz the modes follow the load: the chamber sees the diaphragm model with
/// the modes' C_E and C_P (stroke, flow), and the zero-flow ratio is the trapped
/// gas's P V^n = P0 (V_d + 2 C_E U_a)^n with V = V_d + C_P (P - P0).
void quasi_static_cases(const lumped::Compressor& device, std::vector<ValidationCase>& cases) {
  lumped::Compressor dynamic = device;
  for (lumped::Stage& s : dynamic.stages) s.frequency = 10.0;
  lumped::Compressor quasi = dynamic;
  lumped::Stage& q = quasi.stages.front();
  q.stroke_model = lumped::StrokeModel::diaphragm;
  q.electrical_compliance = dynamic.stages.front().modal_electrical_compliance();
  q.pressure_compliance = dynamic.stages.front().modal_pressure_compliance();
  const auto a = lumped::solve_periodic(dynamic, 0.0);
  const auto b = lumped::solve_periodic(quasi, 0.0);
  cases.push_back(compare("dynamic.quasi_static_10Hz.stroke_volume",
                          "diaphragm model C_E U(t) + C_P (P - P_ref), the modes' C_E and C_P",
                          b.nodes[0].max_volume - b.nodes[0].min_volume,
                          a.nodes[0].max_volume - a.nodes[0].min_volume, "m^3",
                          Tolerance::relative(1e-3),
                          "dynamic amplification at 10 Hz (f/f1)^2 ~ 5e-6; cycle means to ~100 "
                          "rtol"));
  const lumped::Stage& s = dynamic.stages.front();
  const double p0 = dynamic.gas.ambient_pressure, n = dynamic.gas.polytropic_index;
  const double ce = s.modal_electrical_compliance(), cp = s.modal_pressure_compliance();
  const double v_max = s.dead_volume + 2.0 * std::abs(ce) * s.drive_amplitude;
  double lo = p0, hi = 10.0 * p0;
  for (int i = 0; i < 200; ++i) {
    const double p = 0.5 * (lo + hi);
    (p * std::pow(s.dead_volume + cp * (p - p0), n) > p0 * std::pow(v_max, n) ? hi : lo) = p;
  }
  // ideal sealed check valves: the trapped gas alone (the device's valves rest open
  // and leak, which at 10 Hz empties the chamber between strokes)
  lumped::Compressor ideal = dynamic;
  for (lumped::Valve& v : ideal.valves) {
    v.response = lumped::ValveResponse::ideal;
    v.reverse_leak_coefficient = 0.0;
  }
  const auto max = lumped::max_pressure_rise(ideal);
  cases.push_back(compare("dynamic.quasi_static_10Hz.max_pressure_ratio",
                          "P V^n = P0 (V_d + 2 C_E U_a)^n, V = V_d + C_P (P - P0)", lo / p0,
                          max.max_pressure_ratio, "-", Tolerance::relative(0.005),
                          "ideal check valves at 10 Hz; 0.5% for the drop they still need to "
                          "fill the chamber"));
}

/// Work over a periodic cycle at the device's drive: drive = damping + gas.
void energy_case(const lumped::Compressor& device, std::vector<ValidationCase>& cases) {
  lumped::SolverOptions o;
  o.relative_tolerance = 1e-9;
  o.periodic_tolerance = 1e-7;
  const auto p = lumped::solve_periodic(device, 3000.0, o);
  const lumped::NodeResult& n = p.nodes[0];
  cases.push_back(compare("dynamic.work_balance_3kPa.drive_power",
                          "diaphragm damping + work on the gas over a periodic cycle",
                          n.damping_power + n.gas_power, n.drive_power, "W",
                          Tolerance::relative(1e-5),
                          fmt::format("quadratures of one integration; left: the modal energy's "
                                      "change over the last of {} cycles (periodic tolerance "
                                      "1e-7) and the valve events' restarts",
                                      p.cycles)));
  const lumped::EnergyBalance& e = p.energy;
  cases.push_back(compare(
      "dynamic.energy_balance_3kPa.electrical_power",
      "dielectric loss + diaphragm damping + compression power + flow dissipation + stored change",
      e.dielectric_loss + e.diaphragm_damping + e.compression_power + e.flow_dissipation +
          e.stored_change,
      e.electrical_input, "W", Tolerance::relative(1e-5),
      fmt::format("CVODES quadratures at rtol 1e-9 of one periodic cycle; of {:.4g} W: damping "
                  "{:.3g}, delivered {:.3g} (m h_n(P_out), n = {}), throttled in the valves "
                  "{:.3g}, dielectric {:.3g}, stored change {:.2g}",
                  e.electrical_input, e.diaphragm_damping, e.compression_power,
                  device.gas.polytropic_index, e.flow_dissipation, e.dielectric_loss,
                  e.stored_change)));
  cases.push_back(compare("dynamic.energy_balance_3kPa.valve_plate_pressure_work",
                          "plate damping + seat and stop impact losses + stored change",
                          e.plate_damping + e.impact_loss + e.plate_stored_change,
                          e.plate_pressure_work, "W", Tolerance::relative(1e-5),
                          fmt::format("the valve plates' own balance (their pressure force is "
                                      "not drawn from the gas); damping {:.3g} W, impacts {:.3g} W",
                                      e.plate_damping, e.impact_loss)));
}

/// The piezo layer's capacitance: the FE's reciprocity on a lone free disc.
void capacitance_cases(const Device& device, const lumped::Compressor& c,
                       std::vector<ValidationCase>& cases) {
  const fem::Laminate disc = laminate_of(device);
  const double free_disc = fem::free_capacitance(disc);
  cases.push_back(report_only(
      "dynamic.default_disc.clamped_capacitance", "eps33^T A / t (free, stress-free)", free_disc,
      c.stages.front().clamped_capacitance, "F",
      fmt::format("C0 at zero in-plane strain is (1 - k_p^2) eps33^T A / t, k_p^2 = {:.4f} for "
                  "PZT-5A: the capacitance the FE's mechanical coordinates leave; the bonded "
                  "disc's static capacitance (C0 + f^T K^-1 f) lies between the two",
                  1.0 - c.stages.front().clamped_capacitance / free_disc)));
  fem::Laminate lone = fem::seed_piezo_disc();
  lone.layers.erase(lone.layers.begin());
  lone.layers[0].z_bottom = 0.0;
  lone.layers[0].r_outer = lone.outer_radius = 7.5e-3;
  lone.edge = fem::EdgeCondition::simply_supported;
  const double free = fem::piezo_free_capacitance(lone, 0);
  cases.push_back(compare("dynamic.lone_free_pzt_disc.static_capacitance", "eps33^T A / t", free,
                          fem::AxisymmetricPlate(lone).static_capacitance(), "F",
                          Tolerance::relative(1e-9),
                          "C0 + f^T K^-1 f of the plate FE: a free disc expands uniformly, "
                          "which the FE holds exactly"));
}

/// The built-in device beside Section 6.2's measurement: reported, not judged.
void device_cases(const Device& device, const lumped::Compressor& c,
                  std::vector<ValidationCase>& cases) {
  lumped::SolverOptions survey;
  survey.max_cycles = 400;
  std::vector<double> grid;
  for (double f = 3000.0; f <= 9000.0 + 1.0; f += 1000.0) grid.push_back(f);
  const auto peak =
      lumped::refine_frequency_peak(c, lumped::frequency_sweep(c, grid, survey),
                                    lumped::SweepObjective::pressure_rise, 2, 6, survey);
  const double measured_f = device.measured.frequency_at_max_pressure.value_or(5800.0);
  cases.push_back(report_only(
      "dynamic.single_stage.frequency_of_max_pressure", "Section 6.2 (measured)", measured_f,
      peak.frequency, "Hz",
      fmt::format("survey 3..9 kHz refined at the peak (bracket {:.0f} Hz); the clamped disc "
                  "rings at {:.0f} Hz, the gas spring of the chamber raises the coupled "
                  "resonance, the measured disc on its O-ring mount rang at 4.3 kHz",
                  peak.bracket, c.stages.front().diaphragm_modes.front().natural_frequency())));
  const auto max = lumped::max_pressure_rise(c);
  cases.push_back(
      report_only("dynamic.single_stage.max_pressure_rise_60Vpp", "Section 6.2 (measured)",
                  device.measured.max_pressure_rise.value_or(0), max.max_pressure_rise, "Pa",
                  "at the device's 5.8 kHz drive; derived valve and diaphragm inputs"));
  cases.push_back(report_only("dynamic.single_stage.free_flow_60Vpp", "Section 6.2 (measured)",
                              lumped::kg_per_s_to_sccm(device.measured.max_flow.value_or(0)),
                              lumped::kg_per_s_to_sccm(max.flow_at_zero_back_pressure), "sccm",
                              "at the device's 5.8 kHz drive"));
  const lumped::OperatingPoint& free_flow = max.at_zero_back_pressure;
  cases.push_back(report_only("dynamic.single_stage.electrical_power_60Vpp", "(none measured)", 0.0,
                              free_flow.electrical_power, "W",
                              "mean U I at zero back pressure: the piezo's work on the plate plus "
                              "the dielectric loss of C0"));
  for (double vpp : {20.0, 40.0}) {
    lumped::Compressor v = c;
    v.stages.front().drive_amplitude = vpp / 2.0;
    const auto r = lumped::max_pressure_rise(v);
    cases.push_back(
        report_only(fmt::format("dynamic.single_stage.max_pressure_rise_{:.0f}Vpp", vpp),
                    "Figure 6-3 (measured: rising with the voltage)", 0.0, r.max_pressure_rise,
                    "Pa", "at 5.8 kHz"));
  }
}

/// The fabricated two-stage device at its 4.8 / 5.26 kHz drives (configuration
/// A, Section 6.3) beside its measurement: each periodic solve over whole common
/// periods (240 strokes of stage 1).
void two_stage_cases(std::vector<ValidationCase>& cases) {
  const auto text = embedded_file("validation/devices/le-two-stage.yaml");
  if (!text) throw std::logic_error("le-two-stage.yaml missing from the build");
  const Device device = parse_device(*text, "<built-in le-two-stage.yaml>", {});
  Progress quiet(false);
  ExtractOptions options;
  options.navier_stokes = false;  // C_f from the device file, as the device gives it
  const lumped::Compressor c = derive_lumped_model(device, options, quiet).compressor;
  lumped::SolverOptions o;
  o.max_cycles = 40;
  o.subharmonic_orders = 1;
  const auto max = lumped::max_pressure_rise(c, o);
  const std::string why =
      "derived inputs, stages at 4.8 and 5.26 kHz; C_f from the device file (Navier-Stokes "
      "skipped)";
  cases.push_back(
      report_only("dynamic.two_stage_4800_5260Hz.max_pressure_rise", "Section 6.3 (measured)",
                  device.measured.max_pressure_rise.value_or(0), max.max_pressure_rise, "Pa", why));
  cases.push_back(report_only("dynamic.two_stage_4800_5260Hz.free_flow", "Section 6.3 (measured)",
                              lumped::kg_per_s_to_sccm(device.measured.max_flow.value_or(0)),
                              lumped::kg_per_s_to_sccm(max.flow_at_zero_back_pressure), "sccm",
                              why));
}

std::vector<ValidationCase> dynamic_cases() {
  const Device device = default_device();
  Progress quiet(false);
  const lumped::Compressor c = derive_lumped_model(device, {}, quiet).compressor;
  std::vector<ValidationCase> cases;
  sealed_chamber_cases(c, cases);
  quasi_static_cases(c, cases);
  energy_case(c, cases);
  capacitance_cases(device, c, cases);
  device_cases(device, c, cases);
  two_stage_cases(cases);
  return cases;
}

}  // namespace

void register_dynamic_cases(std::vector<ValidationGroup>& groups) {
  groups.push_back({"dynamic compressor", dynamic_cases});
}

}  // namespace microcomp::pipeline
