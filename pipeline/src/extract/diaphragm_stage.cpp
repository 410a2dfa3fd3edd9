// The piezo unimorph diaphragm (Section 3.1): stroke coefficients C_E, C_P
// (Eq. 3-2) by plate FE with the CLPT closed form beside them, modes, the
// harmonic response at stage 1's drive, and the blocking pressure.
#include "diaphragm_stage.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/clpt.hpp"
#include "model_inputs.hpp"

namespace microcomp::pipeline {
namespace {

/// What the diaphragm models computed: the stroke coefficients by plate FE and
/// CLPT, the modes, the volume response per volt at any frequency, the static profiles and
/// a frequency sweep at stage 1's amplitude.
struct DiaphragmCharacterization {
  fem::PlateFeOptions fe;
  int elements = 0, dofs = 0;
  fem::StrokeCoefficients c, clpt;
  fem::ModalSolution modes;
  std::vector<DiaphragmModeShape> oscillators;  // the device's diaphragm.modes lowest
  // electrodes: C0 at zero strain, eps33^T A/t, and the FE's static C0 + f^T K^-1 f
  std::optional<double> clamped_capacitance, free_capacitance, static_capacitance;
  double damping_ratio = kDefaultDiaphragmDamping;
  ModalReceptance volume_per_volt;  // m^3/V at any frequency
  fem::StaticSolution per_volt, per_pascal;
  std::vector<double> sweep_frequencies;  // Hz, 0.2 f1 .. 2 f1
  fem::FrequencyResponse sweep;           // at stage 1's drive amplitude
};

bool has_permittivity(const fem::Laminate& laminate) {
  for (const fem::Layer& l : laminate.layers)
    if (l.piezoelectric && !l.permittivity) return false;
  return true;
}

DiaphragmCharacterization characterize_diaphragm(const Device& device) {
  const fem::Laminate laminate = laminate_of(device);
  DiaphragmCharacterization d;
  const fem::AxisymmetricPlate plate(laminate, d.fe);
  d.elements = plate.mesh().element_count();
  d.dofs = plate.dof_count();
  const fem::Face face = opposing_face();
  d.c = plate.stroke_coefficients(face);
  d.clpt = fem::clpt_stroke_coefficients(laminate, face);
  fem::ModalOptions mo;
  mo.count = 5;
  d.modes = plate.solve_modes(mo);
  const Eigen::VectorXd per_volt_force = plate.load_vector(fem::voltage_load(laminate, 1.0));
  for (int k = 0; k < device.diaphragm.modes; ++k)
    d.oscillators.push_back({d.modes.frequency[k], d.modes.shapes.col(k).dot(per_volt_force),
                             d.modes.volume[k], d.modes.center_deflection[k]});
  if (has_permittivity(laminate)) {
    d.clamped_capacitance = fem::clamped_capacitance(laminate);
    d.free_capacitance = fem::free_capacitance(laminate);
    d.static_capacitance = plate.static_capacitance();
  }
  d.damping_ratio = device.diaphragm.damping_ratio.value_or(kDefaultDiaphragmDamping);
  fem::HarmonicOptions ho;  // modal damping
  ho.damping_ratio = d.damping_ratio;
  const fem::PlateLoad unit_drive = fem::voltage_load(laminate, 1.0);
  d.volume_per_volt = plate.receptances(d.modes, unit_drive, ho).stroke_volume;
  d.per_volt = plate.solve_static(unit_drive);
  d.per_pascal = plate.solve_static(fem::pressure_load(1.0, face));
  const double f1 = d.modes.frequency.front();
  for (int i = 0; i < 400; ++i)
    d.sweep_frequencies.push_back(0.2 * f1 + (2.0 * f1 - 0.2 * f1) * i / 399.0);
  d.sweep = plate.harmonic_response(
      d.modes, fem::voltage_load(laminate, device.stages.front().drive.voltage_amplitude),
      d.sweep_frequencies, ho);
  return d;
}

nlohmann::ordered_json fe_settings(const DiaphragmCharacterization& d) {
  return {{"model", "axisymmetric laminate plate FE (Kirchhoff, Hermite w, quadratic u)"},
          {"elements", d.elements},
          {"elements_per_region", d.fe.mesh.elements_per_region},
          {"mesh_grading", d.fe.mesh.grading},
          {"dofs", d.dofs}};
}

/// C_E, C_P and the static deflections per volt and per pascal, CLPT beside each.
void report_stroke_coefficients(const Device& device, const DiaphragmCharacterization& d,
                                ExtractOutput& out) {
  const nlohmann::ordered_json settings = fe_settings(d);
  const std::string convention =
      "; + along the voltage bulge (towards the piezo side), pressure opposing it";
  auto with_clpt = [&](double clpt_value) {
    nlohmann::ordered_json s = settings;
    s["clpt_closed_form"] = clpt_value;
    return s;
  };
  const fem::StrokeCoefficients& c = d.c;
  out.parameters.add("diaphragm.center_deflection_per_volt",
                     {c.center_deflection_per_volt, "m/V", "plate FE, static" + convention,
                      std::nullopt, with_clpt(d.clpt.center_deflection_per_volt)});
  out.parameters.add("diaphragm.center_deflection_per_pascal",
                     {c.center_deflection_per_pascal, "m/Pa", "plate FE, static" + convention,
                      std::nullopt, with_clpt(d.clpt.center_deflection_per_pascal)});
  out.parameters.add("diaphragm.stroke_volume_per_volt",
                     {c.stroke_volume_per_volt, "m^3/V", "C_E of Eq. 3-2, plate FE" + convention,
                      std::nullopt, with_clpt(d.clpt.stroke_volume_per_volt)});
  out.parameters.add("diaphragm.stroke_volume_per_pascal",
                     {c.stroke_volume_per_pascal, "m^3/Pa", "C_P of Eq. 3-2, plate FE" + convention,
                      std::nullopt, with_clpt(d.clpt.stroke_volume_per_pascal)});

  const double amplitude = device.stages.front().drive.voltage_amplitude;
  nlohmann::ordered_json drive_settings = settings;
  drive_settings["voltage_amplitude"] = amplitude;
  out.parameters.add("diaphragm.blocking_pressure_at_drive",
                     {fem::blocking_pressure(c, amplitude), "Pa",
                      "pressure opposing the bulge that holds the center deflection at zero "
                      "under the drive amplitude (plate FE, static)",
                      std::nullopt, drive_settings});
  out.parameters.add("diaphragm.stroke_cancelling_pressure_at_drive",
                     {fem::stroke_cancelling_pressure(c, amplitude), "Pa",
                      "pressure at which Eq. 3-2's stroke volume vanishes (plate FE, static)",
                      std::nullopt, drive_settings});
  out.parameters.add("diaphragm.stroke_volume_at_drive",
                     {fem::stroke_volume(c, amplitude, 0.0), "m^3",
                      "static displaced volume C_E U_a at the drive amplitude (Eq. 3-2, P = 0)",
                      std::nullopt, drive_settings});
}

/// The modes the dynamic stroke model integrates: their drive force and volume
/// per unit modal coordinate, and the compliances they add up to against the FE's.
void report_oscillators(const DiaphragmCharacterization& d, nlohmann::ordered_json settings,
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
                       {m.volume, "m^3/kg^0.5",
                        "displaced volume of the mode per unit modal coordinate (along the "
                        "voltage bulge)",
                        std::nullopt, settings});
  }
  nlohmann::ordered_json ce_settings = settings;
  ce_settings["modes"] = d.oscillators.size();
  ce_settings["share_of_fe_static"] = ce / d.c.stroke_volume_per_volt;
  out.parameters.add("diaphragm.modal_stroke_volume_per_volt",
                     {ce, "m^3/V",
                      "the dynamic stroke model's C_E at zero frequency, sum Gamma_k theta_k / "
                      "omega_k^2 over its modes",
                      std::nullopt, ce_settings});
  nlohmann::ordered_json cp_settings = settings;
  cp_settings["modes"] = d.oscillators.size();
  cp_settings["share_of_fe_static"] = -cp / d.c.stroke_volume_per_pascal;
  out.parameters.add("diaphragm.modal_stroke_volume_per_pascal",
                     {cp, "m^3/Pa",
                      "the dynamic stroke model's |C_P| at zero frequency, sum Gamma_k^2 / "
                      "omega_k^2 over its modes",
                      std::nullopt, cp_settings});
}

/// The electrodes' capacitances: C0 at zero strain (what the dynamic model's
/// current adds to the motional one), the free eps33^T A/t, and the bonded disc's
/// static capacitance from the FE.
void report_capacitance(const DiaphragmCharacterization& d, ExtractOutput& out) {
  if (!d.clamped_capacitance) {
    out.notes.push_back(
        "diaphragm: no permittivity for a piezo layer: the capacitance, the current and the "
        "reactive power are not computed");
    return;
  }
  nlohmann::ordered_json settings = fe_settings(d);
  settings["free_capacitance"] = *d.free_capacitance;
  settings["planar_coupling_squared"] = 1.0 - *d.clamped_capacitance / *d.free_capacitance;
  out.parameters.add("diaphragm.clamped_capacitance",
                     {*d.clamped_capacitance, "F",
                      "C0 = (eps33^T - 2 d31^2 E/(1 - nu)) A/t summed over the piezo layers: "
                      "the electrodes at zero strain",
                      std::nullopt, settings});
  out.parameters.add("diaphragm.static_capacitance",
                     {*d.static_capacitance, "F",
                      "C0 + f^T K^-1 f: the bonded disc's low-frequency capacitance (plate FE)",
                      std::nullopt, fe_settings(d)});
}

/// The modes and each stage's peak-to-peak stroke at its drive (modal superposition).
void report_dynamics(const Device& device, const DiaphragmCharacterization& d, ExtractOutput& out) {
  const nlohmann::ordered_json settings = fe_settings(d);
  nlohmann::ordered_json modal_settings = settings;
  modal_settings["densities"] = nlohmann::ordered_json::array();
  for (const Layer& l : device.diaphragm.layers)
    modal_settings["densities"].push_back(l.material.density);
  for (std::size_t k = 0; k < d.modes.frequency.size(); ++k)
    out.parameters.add(
        fmt::format("diaphragm.f{}", k + 1),
        {d.modes.frequency[k], "Hz", "axisymmetric mode, consistent mass from the layer densities",
         std::nullopt, modal_settings});
  report_oscillators(d, modal_settings, out);
  nlohmann::ordered_json harmonic_settings = settings;
  harmonic_settings["damping_ratio"] = d.damping_ratio;
  harmonic_settings["damping_source"] =
      device.diaphragm.damping_ratio ? "device file" : "assumed default (no measured value)";
  for (std::size_t j = 0; j < device.stages.size(); ++j) {
    const Drive& drive = device.stages[j].drive;
    nlohmann::ordered_json s = harmonic_settings;
    s["frequency"] = drive.frequency;
    s["voltage_amplitude"] = drive.voltage_amplitude;
    const std::complex<double> per_volt = d.volume_per_volt.at(drive.frequency);
    s["phase_deg"] = std::arg(per_volt) * 180.0 / std::numbers::pi;
    out.parameters.add(fmt::format("stage{}.diaphragm_stroke_volume", j + 1),
                       {2.0 * std::abs(per_volt) * drive.voltage_amplitude, "m^3",
                        "peak-to-peak displaced volume at the stage's drive amplitude and "
                        "frequency (plate FE, modal superposition)",
                        std::nullopt, s});
  }
}

/// The static profile per volt and per pascal, and the frequency sweep.
void report_curves(const Device& device, const DiaphragmCharacterization& d, ExtractOutput& out) {
  Table profile{"diaphragm_profile.csv", {"r [m]", "w_per_volt [m/V]", "w_per_pascal [m/Pa]"}, {}};
  for (std::size_t i = 0; i < d.per_volt.r.size(); ++i)
    profile.rows.push_back({d.per_volt.r[i], d.per_volt.w[i], d.per_pascal.w[i]});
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
  for (std::size_t i = 0; i < d.sweep_frequencies.size(); ++i)
    response.rows.push_back({d.sweep_frequencies[i], std::abs(d.sweep.center_deflection[i]),
                             std::arg(d.sweep.center_deflection[i]) * 180.0 / std::numbers::pi,
                             std::abs(d.sweep.stroke_volume[i])});
  out.tables.push_back(std::move(response));
  out.plots.push_back({"diaphragm_frequency_response",
                       "diaphragm_frequency_response.csv",
                       fmt::format("Center deflection amplitude at {:g} V (zeta = {:g})",
                                   device.stages.front().drive.voltage_amplitude, d.damping_ratio),
                       "frequency [Hz]",
                       "center deflection amplitude [m]",
                       {{"plate FE", 1, 2, "lines"}},
                       false,
                       true});
}

}  // namespace

DiaphragmStroke extract_diaphragm(const Device& device, ExtractOutput& out) {
  const DiaphragmCharacterization d = characterize_diaphragm(device);
  report_stroke_coefficients(device, d, out);
  report_dynamics(device, d, out);
  report_curves(device, d, out);
  report_capacitance(d, out);
  return {d.c.stroke_volume_per_pascal, d.volume_per_volt, d.oscillators, d.clamped_capacitance};
}

}  // namespace microcomp::pipeline
