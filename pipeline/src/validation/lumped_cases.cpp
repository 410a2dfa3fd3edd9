// The lumped compressor against its limits and the dissertation's setups: the
// quasi-static ratios (Eq. 4-1/4-5 closed forms), the Appendix B valve's step
// response (Eq. 4-18, Figure 4-10), mass conservation, and the fabricated single
// stage beside its measurement (reported, not judged: the model does not pump
// forward there, see the note).
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "../validation_cases.hpp"
#include "microcomp/lumped/performance.hpp"
#include "microcomp/lumped/theory.hpp"
#include "microcomp/lumped/units.hpp"
#include "microcomp/lumped/valve_response.hpp"
#include "microcomp/pipeline/csv.hpp"

namespace microcomp::pipeline {
namespace {

/// Appendix B / Table 3-10 valve and air, from validation/data/valve_geometry.csv.
struct AppendixB {
  lumped::Gas gas;
  lumped::Valve valve;
};

AppendixB appendix_b() {
  const CsvTable t = CsvTable::embedded("validation/data/valve_geometry.csv");
  auto q = [&](const char* name) { return t.lookup("quantity", name); };
  AppendixB b;
  b.gas.ambient_pressure = q("atmospheric_pressure");
  b.gas.density = q("air_density");
  b.gas.polytropic_index = q("polytropic_n");
  b.gas.viscosity = q("air_viscosity");
  b.valve.effective_mass = q("effective_mass");
  b.valve.stiffness = q("spring_stiffness_fea");
  b.valve.damping_ratio = q("damping_ratio_transient");
  b.valve.restitution = q("restitution_coefficient");
  b.valve.discharge_coefficient = q("flow_coefficient_Cd");
  b.valve.flow_coefficient = q("flow_coefficient_Cd");
  b.valve.face_area = q("valve_face_area_Aosurf");
  b.valve.orifice_diameter = q("inlet_port_diameter");
  b.valve.inner_radius = q("inlet_radius_r1");
  b.valve.outer_radius = q("plate_radius_r2");
  return b;
}

lumped::Compressor compressor(const AppendixB& b, int stages, double vs, double vd,
                              double frequency) {
  lumped::Compressor c;
  c.gas = b.gas;
  c.valve = b.valve;
  for (int j = 0; j < stages; ++j) {
    lumped::Stage s;
    s.stroke_volume = vs;
    s.dead_volume = vd;
    s.frequency = frequency;
    s.phase = j % 2 == 0 ? 0.0 : std::numbers::pi;  // alternate stages 180 degrees apart
    c.stages.push_back(s);
  }
  c.interconnect_volumes.assign(static_cast<std::size_t>(stages - 1), 0.0);
  return c;
}

std::vector<ValidationCase> lumped_cases() {
  const AppendixB b = appendix_b();
  const CsvTable ratios = CsvTable::embedded("validation/data/lumped_pressure_ratio.csv");
  std::vector<ValidationCase> cases;
  const double n = b.gas.polytropic_index;

  // Quasi-static: at 10 Hz the 4 kHz valve follows the pressure instantly, so the
  // zero-flow ratio is the closed form of Eq. 4-1/4-5.
  for (std::size_t r = 0; r < ratios.rows(); ++r) {
    if (ratios.text(r, "case") != "design") continue;
    const int stages = static_cast<int>(ratios.number(r, "stages"));
    const double vs = ratios.number(r, "stroke_volume_m3"), vd = ratios.number(r, "dead_volume_m3");
    const auto result = lumped::max_pressure_rise(compressor(b, stages, vs, vd, 10.0));
    const double theory = lumped::total_pressure_ratio(
        std::vector<lumped::ChamberVolumes>(std::size_t(stages), {vs, vd}), n);
    cases.push_back(
        compare(fmt::format("lumped.quasi_static.stages_{}.max_pressure_ratio", stages),
                "Eq. 4-1/4-5 closed form (Table 4-1)", theory, result.max_pressure_ratio, "-",
                Tolerance::relative(stages == 1 ? 0.005 : 0.01),
                fmt::format("Appendix B valve at 10 Hz{}, {} periodic solves; Table 4-2 prints {} "
                            "'simulated'",
                            stages > 1 ? ", stages 180 degrees apart (config A)" : "",
                            result.evaluations, ratios.text(r, "simulated_ratio"))));
  }

  // Valve alone under a 7 kPa step (Section 4.1.4, Figure 4-10): it settles at
  // C_d A_v dp / k_v.
  const CsvTable geometry = CsvTable::embedded("validation/data/valve_geometry.csv");
  const double dp = geometry.lookup("quantity", "transient_fsi_inlet_pressure");
  lumped::ValveTraceOptions vo;
  vo.duration = 5e-3;  // ~20 periods of the 4 kHz plate: the ring-down has decayed to 1e-5
  vo.samples = 500;
  const auto step = lumped::valve_response({b.valve}, b.gas, {dp, 0.0, 0.0}, vo);
  cases.push_back(compare(
      "lumped.valve_step_7kPa.settled_lift", "C_d A_v dp / k_v (Eq. 4-18)",
      b.valve.static_lift(dp) * 1e6, step.lift[0].back() * 1e6, "um", Tolerance::relative(0.01),
      fmt::format("Figure 4-10 shows ~{:g} um",
                  1e6 * geometry.lookup("quantity", "step_response_gap_at_7kPa"))));
  cases.push_back(report_only(
      "lumped.valve_step_7kPa.mass_flow", "Section 4.1.4 (Figure 4-10)",
      geometry.lookup("quantity", "step_response_mass_flow_at_7kPa"), step.mass_flow[0].back(),
      "kg/s",
      "Bernoulli orifice with C_f = 0.7 and D = 0.5 mm at the settled lift; the dissertation "
      "tuned C_f to its COMSOL run, which this value does not use"));

  // Mass conservation over one periodic cycle at rtol 1e-8 (1 kHz, 20 kPa).
  lumped::SolverOptions tight;
  tight.relative_tolerance = 1e-8;
  const auto point = lumped::solve_periodic(compressor(b, 1, 3e-9, 1e-8, 1000.0), 20e3, tight);
  cases.push_back(
      compare("lumped.mass_conservation.rtol_1e-8", "inlet = outlet mass per cycle", 0.0,
              point.inlet_outlet_mismatch, "-", Tolerance::absolute(1e-6),
              fmt::format("|M_in - M_out| / M_in over the last of {} cycles", point.cycles)));

  // The fabricated single stage (Table 5-1 volumes, beta fitted in Section 5.3.3,
  // 5.8 kHz) beside its measurement.
  const CsvTable device = CsvTable::embedded("validation/data/device_performance.csv");
  auto measured = [&](const char* quantity) {
    for (std::size_t r = 0; r < device.rows(); ++r)
      if (device.text(r, "device") == "single_stage" && device.text(r, "quantity") == quantity)
        return device.number(r, "value");
    throw std::logic_error(std::string("device_performance.csv: no single_stage ") + quantity);
  };
  AppendixB fab = b;
  fab.valve.reverse_leak_coefficient = lumped::sccm_per_kpa_to_si(measured("beta_fitted_to_curve"));
  double vs = 0.0, vd = 0.0;
  for (std::size_t r = 0; r < ratios.rows(); ++r)
    if (ratios.text(r, "case") == "fabricated") {
      vs = ratios.number(r, "stroke_volume_m3");
      vd = ratios.number(r, "dead_volume_m3");
    }
  const auto fabricated =
      lumped::max_pressure_rise(compressor(fab, 1, vs, vd, measured("frequency_at_max_pressure")));
  const std::string why =
      "the Appendix B valve (k_v = 473 N/m, m_eff = 7.49e-7 kg) resonates at 4.0 kHz, below the "
      "5.8 kHz drive: its plates move out of phase with the chamber and the pump runs backwards "
      "(`microcomp simulate` shows the lift phases); the measured device must have stiffer or "
      "lighter valves or a smaller effective stroke";
  cases.push_back(report_only("lumped.fabricated_single_stage.max_pressure_rise",
                              "Section 6.2 (measured)", measured("max_pressure_rise_zero_flow"),
                              fabricated.max_pressure_rise, "Pa", why));
  cases.push_back(report_only("lumped.fabricated_single_stage.max_flow", "Section 6.2 (measured)",
                              measured("max_flow_zero_back_pressure"),
                              lumped::kg_per_s_to_sccm(fabricated.flow_at_zero_back_pressure),
                              "sccm", why));
  return cases;
}

}  // namespace

void register_lumped_cases(std::vector<ValidationGroup>& groups) {
  groups.push_back({"lumped compressor", lumped_cases});
}

}  // namespace microcomp::pipeline
