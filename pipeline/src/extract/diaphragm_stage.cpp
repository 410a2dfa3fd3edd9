// The piezo unimorph diaphragm (Section 3.1): stroke coefficients C_E, C_P
// (Eq. 3-2) by plate FE with the CLPT closed form beside them, modes, the
// harmonic response at stage 1's drive, and the blocking pressure.
#include "diaphragm_stage.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "microcomp/fem/axisymmetric_plate.hpp"
#include "model_inputs.hpp"

namespace microcomp::pipeline {
namespace {

/// What the diaphragm models computed (the plate FE's characterisation at
/// stage 1's drive amplitude) and the oscillators the dynamic stroke model takes.
struct DiaphragmStageResult {
  fem::DiaphragmOptions options;
  fem::DiaphragmCharacterization plate;
  std::vector<DiaphragmModeShape> oscillators;  // the device's diaphragm.modes lowest
};

DiaphragmStageResult characterize(const Device& device) {
  DiaphragmStageResult d;
  d.options.drive_voltage = device.stages.front().drive.voltage_amplitude;
  d.options.pressure_face = opposing_face();
  d.options.mode_count = 5;
  d.options.damping_ratio = device.diaphragm.damping_ratio.value_or(kDefaultDiaphragmDamping);
  d.options.frequency_points = 400;  // 0.2 f1 .. 2 f1
  d.plate = fem::characterize_diaphragm(laminate_of(device), d.options);
  const fem::AxisymmetricModes& modes = d.plate.modes;
  for (int k = 0; k < device.diaphragm.modes; ++k)
    d.oscillators.push_back({modes.frequency[k], d.plate.modal_force_per_volt[k], modes.volume[k],
                             modes.center_deflection[k]});
  return d;
}

nlohmann::ordered_json fe_settings(const DiaphragmStageResult& d) {
  return {{"model", "axisymmetric laminate plate FE (Kirchhoff, Hermite w, quadratic u)"},
          {"elements", d.plate.elements},
          {"elements_per_region", d.options.fe.mesh.elements_per_region},
          {"mesh_grading", d.options.fe.mesh.grading},
          {"dofs", d.plate.dofs}};
}

/// C_E, C_P and the static deflections per volt and per pascal, CLPT beside each.
void report_stroke_coefficients(const DiaphragmStageResult& d, ExtractOutput& out) {
  const nlohmann::ordered_json settings = fe_settings(d);
  const std::string convention =
      "; + along the voltage bulge (towards the piezo side), pressure opposing it";
  auto with_clpt = [&](double clpt_value) {
    nlohmann::ordered_json s = settings;
    s["clpt_closed_form"] = clpt_value;
    return s;
  };
  const fem::StrokeCoefficients& c = d.plate.fe;
  out.parameters.add("diaphragm.center_deflection_per_volt",
                     {c.center_deflection_per_volt, "m/V", "plate FE, static" + convention,
                      std::nullopt, with_clpt(d.plate.clpt.center_deflection_per_volt)});
  out.parameters.add("diaphragm.center_deflection_per_pascal",
                     {c.center_deflection_per_pascal, "m/Pa", "plate FE, static" + convention,
                      std::nullopt, with_clpt(d.plate.clpt.center_deflection_per_pascal)});
  out.parameters.add("diaphragm.stroke_volume_per_volt",
                     {c.stroke_volume_per_volt, "m^3/V", "C_E of Eq. 3-2, plate FE" + convention,
                      std::nullopt, with_clpt(d.plate.clpt.stroke_volume_per_volt)});
  out.parameters.add("diaphragm.stroke_volume_per_pascal",
                     {c.stroke_volume_per_pascal, "m^3/Pa", "C_P of Eq. 3-2, plate FE" + convention,
                      std::nullopt, with_clpt(d.plate.clpt.stroke_volume_per_pascal)});

  nlohmann::ordered_json drive_settings = settings;
  drive_settings["voltage_amplitude"] = d.options.drive_voltage;
  out.parameters.add("diaphragm.blocking_pressure_at_drive",
                     {d.plate.blocking_pressure_at_drive, "Pa",
                      "pressure opposing the bulge that holds the center deflection at zero "
                      "under the drive amplitude (plate FE, static)",
                      std::nullopt, drive_settings});
  out.parameters.add("diaphragm.stroke_cancelling_pressure_at_drive",
                     {d.plate.stroke_cancelling_pressure_at_drive, "Pa",
                      "pressure at which Eq. 3-2's stroke volume vanishes (plate FE, static)",
                      std::nullopt, drive_settings});
  out.parameters.add("diaphragm.stroke_volume_at_drive",
                     {d.plate.stroke_volume_at_drive, "m^3",
                      "static displaced volume C_E U_a at the drive amplitude (Eq. 3-2, P = 0)",
                      std::nullopt, drive_settings});
}

/// The modes the dynamic stroke model integrates: their drive force and volume
/// per unit modal coordinate, and the compliances they add up to against the FE's.
void report_oscillators(const DiaphragmStageResult& d, nlohmann::ordered_json settings,
                        ExtractOutput& out) {
  settings["normalisation"] = "mass normalised modes, phi^T M phi = 1";
  double ce = 0.0, cp = 0.0;
  for (std::size_t k = 0; k < d.oscillators.size(); ++k) {
    const DiaphragmModeShape& m = d.oscillators[k];
    const double omega2 = std::pow(2.0 * std::numbers::pi * m.frequency, 2);
    ce += m.volume * m.force_per_volt / omega2;
    cp += m.volume * m.volume / omega2;
    out.parameters.add(
        fmt::format("diaphragm.mode{}_force_per_volt", k + 1),
        {m.force_per_volt, "N/(V kg^0.5)", "modal force of a unit drive, theta_k = phi_k^T f(1 V)",
         std::nullopt, settings});
    out.parameters.add(fmt::format("diaphragm.mode{}_volume_per_coordinate", k + 1),
                       {m.volume, "m^2/kg^0.5",
                        "displaced volume of the mode per unit modal coordinate (along the "
                        "voltage bulge)",
                        std::nullopt, settings});
  }
  nlohmann::ordered_json ce_settings = settings;
  ce_settings["modes"] = d.oscillators.size();
  // A passive plate has no static C_E to take a share of.
  if (d.plate.fe.stroke_volume_per_volt != 0.0)
    ce_settings["share_of_fe_static"] = ce / d.plate.fe.stroke_volume_per_volt;
  out.parameters.add("diaphragm.modal_stroke_volume_per_volt",
                     {ce, "m^3/V",
                      "the dynamic stroke model's C_E at zero frequency, sum Gamma_k theta_k / "
                      "omega_k^2 over its modes",
                      std::nullopt, ce_settings});
  nlohmann::ordered_json cp_settings = settings;
  cp_settings["modes"] = d.oscillators.size();
  cp_settings["share_of_fe_static"] = -cp / d.plate.fe.stroke_volume_per_pascal;
  out.parameters.add("diaphragm.modal_stroke_volume_per_pascal",
                     {cp, "m^3/Pa",
                      "the dynamic stroke model's |C_P| at zero frequency, sum Gamma_k^2 / "
                      "omega_k^2 over its modes",
                      std::nullopt, cp_settings});
}

/// The electrodes' capacitances: C0 at zero strain (what the dynamic model's
/// current adds to the motional one), the free eps33^T A/t, and the bonded disc's
/// static capacitance from the FE.
void report_capacitance(const Device& device, const DiaphragmStageResult& d, ExtractOutput& out) {
  if (!device.diaphragm.has_piezo_layer()) {
    out.notes.push_back(
        "diaphragm: a passive plate (no piezo layer): statics under pressure and the modes; "
        "C_E, the blocking pressure and the response to a drive are 0, and it has no "
        "capacitance");
    return;
  }
  if (!d.plate.clamped_capacitance) {
    out.notes.push_back(
        "diaphragm: no permittivity for a piezo layer: the capacitance, the current and the "
        "reactive power are not computed");
    return;
  }
  nlohmann::ordered_json settings = fe_settings(d);
  settings["free_capacitance"] = *d.plate.free_capacitance;
  settings["planar_coupling_squared"] =
      1.0 - *d.plate.clamped_capacitance / *d.plate.free_capacitance;
  out.parameters.add("diaphragm.clamped_capacitance",
                     {*d.plate.clamped_capacitance, "F",
                      "C0 = (eps33^T - 2 d31^2 E/(1 - nu)) A/t summed over the piezo layers: "
                      "the electrodes at zero strain",
                      std::nullopt, settings});
  out.parameters.add("diaphragm.static_capacitance",
                     {*d.plate.static_capacitance, "F",
                      "C0 + f^T K^-1 f: the bonded disc's low-frequency capacitance (plate FE)",
                      std::nullopt, fe_settings(d)});
}

/// The modes and each stage's peak-to-peak stroke at its drive (modal superposition).
void report_dynamics(const Device& device, const DiaphragmStageResult& d, ExtractOutput& out) {
  const nlohmann::ordered_json settings = fe_settings(d);
  nlohmann::ordered_json modal_settings = settings;
  modal_settings["densities"] = nlohmann::ordered_json::array();
  for (const Layer& l : device.diaphragm.layers)
    modal_settings["densities"].push_back(l.material.density);
  for (std::size_t k = 0; k < d.plate.modes.frequency.size(); ++k)
    out.parameters.add(fmt::format("diaphragm.f{}", k + 1),
                       {d.plate.modes.frequency[k], "Hz",
                        "axisymmetric mode, consistent mass from the layer densities", std::nullopt,
                        modal_settings});
  report_oscillators(d, modal_settings, out);
  nlohmann::ordered_json harmonic_settings = settings;
  harmonic_settings["damping_ratio"] = d.options.damping_ratio;
  harmonic_settings["damping_source"] =
      device.diaphragm.damping_ratio ? "device file" : "assumed default (no measured value)";
  for (std::size_t j = 0; j < device.stages.size(); ++j) {
    const Drive& drive = device.stages[j].drive;
    nlohmann::ordered_json s = harmonic_settings;
    s["frequency"] = drive.frequency;
    s["voltage_amplitude"] = drive.voltage_amplitude;
    const std::complex<double> per_volt =
        d.plate.per_volt_receptance.stroke_volume.at(drive.frequency);
    s["phase_deg"] = std::arg(per_volt) * 180.0 / std::numbers::pi;
    out.parameters.add(fmt::format("stage{}.diaphragm_stroke_volume", j + 1),
                       {2.0 * std::abs(per_volt) * drive.voltage_amplitude, "m^3",
                        "peak-to-peak displaced volume at the stage's drive amplitude and "
                        "frequency (plate FE, modal superposition)",
                        std::nullopt, s});
  }
}

/// The static profile per volt and per pascal, and the frequency sweep.
void report_curves(const Device& device, const DiaphragmStageResult& d, ExtractOutput& out) {
  Table profile{"diaphragm_profile.csv", {"r [m]", "w_per_volt [m/V]", "w_per_pascal [m/Pa]"}, {}};
  for (std::size_t i = 0; i < d.plate.per_volt.r.size(); ++i)
    profile.rows.push_back({d.plate.per_volt.r[i], d.plate.per_volt.w[i], d.plate.per_pascal.w[i]});
  out.tables.push_back(std::move(profile));
  out.plots.push_back({"diaphragm_profile",
                       "diaphragm_profile.csv",
                       "Static deflection per volt (pressure opposing the bulge: w per Pa)",
                       "r [m]",
                       "w per volt [m/V]",
                       {{"w per volt", 1, 2, "lines"}},
                       false,
                       false});
  Table response{"diaphragm_frequency_response.csv",
                 {"frequency [Hz]", "center_deflection_amplitude [m]",
                  "center_deflection_phase [deg]", "stroke_volume_amplitude [m^3]"},
                 {}};
  const fem::FrequencyResponse& sweep = d.plate.response;
  for (std::size_t i = 0; i < sweep.frequency.size(); ++i)
    response.rows.push_back({sweep.frequency[i], std::abs(sweep.center_deflection[i]),
                             std::arg(sweep.center_deflection[i]) * 180.0 / std::numbers::pi,
                             std::abs(sweep.stroke_volume[i])});
  out.tables.push_back(std::move(response));
  PlotSpec plot{"diaphragm_frequency_response",
                "diaphragm_frequency_response.csv",
                fmt::format("Center deflection amplitude at {:g} V (zeta = {:g}, {})",
                            d.options.drive_voltage, d.options.damping_ratio,
                            device.diaphragm.damping_ratio ? "device file" : "assumed"),
                "frequency [Hz]",
                "center deflection amplitude [m]",
                {{"plate FE", 1, 2, "lines"}},
                false,
                true};
  for (std::size_t j = 0; j < device.stages.size(); ++j)
    plot.x_markers.push_back(
        {device.stages[j].drive.frequency, fmt::format("stage {} drive", j + 1)});
  out.plots.push_back(std::move(plot));
}

}  // namespace

DiaphragmStroke extract_diaphragm(const Device& device, ExtractOutput& out) {
  const DiaphragmStageResult d = characterize(device);
  report_stroke_coefficients(d, out);
  report_dynamics(device, d, out);
  report_curves(device, d, out);
  report_capacitance(device, d, out);
  return {d.plate.fe.stroke_volume_per_pascal, d.plate.per_volt_receptance.stroke_volume,
          d.oscillators, d.plate.clamped_capacitance};
}

}  // namespace microcomp::pipeline
