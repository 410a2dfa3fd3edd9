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

/// Modal damping when the device gives none. An assumption, stated in the
/// settings of every number that depends on it: Table 3-5's resonant 55 um p-p
/// at 20 Vpp over the static 0.87 um per 10 V implies zeta ~ 0.016.
constexpr double kDefaultDamping = 0.02;

nlohmann::ordered_json fe_settings(const fem::AxisymmetricPlate& plate,
                                   const fem::PlateFeOptions& fe) {
  return {{"model", "axisymmetric laminate plate FE (Kirchhoff, Hermite w, quadratic u)"},
          {"elements", plate.mesh().element_count()},
          {"elements_per_region", fe.mesh.elements_per_region},
          {"mesh_grading", fe.mesh.grading},
          {"dofs", plate.dof_count()}};
}

}  // namespace

DiaphragmStroke extract_diaphragm(const Device& device, ExtractOutput& out) {
  DiaphragmStroke derived;
  const fem::Laminate laminate = laminate_of(device);
  const fem::PlateFeOptions fe;
  const fem::AxisymmetricPlate plate(laminate, fe);
  const fem::Face face = opposing_face();
  const fem::StrokeCoefficients c = plate.stroke_coefficients(face);
  derived.volume_per_pascal = c.stroke_volume_per_pascal;
  const fem::StrokeCoefficients clpt = fem::clpt_stroke_coefficients(laminate, face);
  const nlohmann::ordered_json settings = fe_settings(plate, fe);
  const std::string convention =
      "; + along the voltage bulge (towards the piezo side), pressure opposing it";

  auto with_clpt = [&](double clpt_value) {
    nlohmann::ordered_json s = settings;
    s["clpt_closed_form"] = clpt_value;
    return s;
  };
  out.parameters.add("diaphragm.center_deflection_per_volt",
                     {c.center_deflection_per_volt, "m/V", "plate FE, static" + convention,
                      std::nullopt, with_clpt(clpt.center_deflection_per_volt)});
  out.parameters.add("diaphragm.center_deflection_per_pascal",
                     {c.center_deflection_per_pascal, "m/Pa", "plate FE, static" + convention,
                      std::nullopt, with_clpt(clpt.center_deflection_per_pascal)});
  out.parameters.add("diaphragm.stroke_volume_per_volt",
                     {c.stroke_volume_per_volt, "m^3/V", "C_E of Eq. 3-2, plate FE" + convention,
                      std::nullopt, with_clpt(clpt.stroke_volume_per_volt)});
  out.parameters.add("diaphragm.stroke_volume_per_pascal",
                     {c.stroke_volume_per_pascal, "m^3/Pa", "C_P of Eq. 3-2, plate FE" + convention,
                      std::nullopt, with_clpt(clpt.stroke_volume_per_pascal)});

  const Drive& drive = device.stages.front().drive;
  const double amplitude = drive.voltage_amplitude;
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

  // Modes and the harmonic response (modal damping).
  fem::ModalOptions mo;
  mo.count = 5;
  const fem::ModalSolution modes = plate.solve_modes(mo);
  const double zeta = device.diaphragm.damping_ratio.value_or(kDefaultDamping);
  nlohmann::ordered_json modal_settings = settings;
  modal_settings["densities"] = nlohmann::ordered_json::array();
  for (const fem::Layer& l : laminate.layers) modal_settings["densities"].push_back(l.density);
  for (std::size_t k = 0; k < modes.frequency.size(); ++k)
    out.parameters.add(
        fmt::format("diaphragm.f{}", k + 1),
        {modes.frequency[k], "Hz", "axisymmetric mode, consistent mass from the layer densities",
         std::nullopt, modal_settings});

  fem::HarmonicOptions ho;
  ho.damping_ratio = zeta;
  nlohmann::ordered_json harmonic_settings = settings;
  harmonic_settings["damping_ratio"] = zeta;
  harmonic_settings["damping_source"] =
      device.diaphragm.damping_ratio ? "device file" : "assumed default (no measured value)";
  const fem::PlateLoad unit_drive = fem::voltage_load(laminate, 1.0);
  for (std::size_t j = 0; j < device.stages.size(); ++j) {
    const Drive& d = device.stages[j].drive;
    const double f = d.frequency;
    const auto r = plate.harmonic_response(modes, unit_drive, std::span<const double>(&f, 1), ho);
    derived.volume_per_volt_at_drive.push_back(r.stroke_volume[0]);
    nlohmann::ordered_json s = harmonic_settings;
    s["frequency"] = f;
    s["voltage_amplitude"] = d.voltage_amplitude;
    out.parameters.add(fmt::format("stage{}.diaphragm_stroke_volume", j + 1),
                       {2.0 * std::abs(r.stroke_volume[0]) * d.voltage_amplitude, "m^3",
                        "peak-to-peak displaced volume at the stage's drive amplitude and "
                        "frequency (plate FE, modal superposition)",
                        std::nullopt, s});
  }

  // Tables: the static profile per volt and per pascal, and a frequency sweep.
  const fem::StaticSolution per_volt = plate.solve_static(unit_drive);
  const fem::StaticSolution per_pa = plate.solve_static(fem::pressure_load(1.0, face));
  Table profile{"diaphragm_profile.csv", {"r [m]", "w_per_volt [m/V]", "w_per_pascal [m/Pa]"}, {}};
  for (std::size_t i = 0; i < per_volt.r.size(); ++i)
    profile.rows.push_back({per_volt.r[i], per_volt.w[i], per_pa.w[i]});
  out.tables.push_back(std::move(profile));
  out.plots.push_back({"diaphragm_profile",
                       "diaphragm_profile.csv",
                       "Static deflection per volt (pressure opposing the bulge: w per Pa)",
                       "r [m]",
                       "w per volt [m/V]",
                       {{"w per volt", 1, 2, "lines"}},
                       false,
                       false});

  const double f1 = modes.frequency.front();
  std::vector<double> freqs;
  for (int i = 0; i < 400; ++i) freqs.push_back(0.2 * f1 + (2.0 * f1 - 0.2 * f1) * i / 399.0);
  const auto sweep =
      plate.harmonic_response(modes, fem::voltage_load(laminate, amplitude), freqs, ho);
  Table response{"diaphragm_frequency_response.csv",
                 {"frequency [Hz]", "center_deflection_amplitude [m]",
                  "center_deflection_phase [deg]", "stroke_volume_amplitude [m^3]"},
                 {}};
  for (std::size_t i = 0; i < freqs.size(); ++i)
    response.rows.push_back({freqs[i], std::abs(sweep.center_deflection[i]),
                             std::arg(sweep.center_deflection[i]) * 180.0 / std::numbers::pi,
                             std::abs(sweep.stroke_volume[i])});
  out.tables.push_back(std::move(response));
  out.plots.push_back(
      {"diaphragm_frequency_response",
       "diaphragm_frequency_response.csv",
       fmt::format("Center deflection amplitude at {:g} V (zeta = {:g})", amplitude, zeta),
       "frequency [Hz]",
       "center deflection amplitude [m]",
       {{"plate FE", 1, 2, "lines"}},
       false,
       true});
  return derived;
}

}  // namespace microcomp::pipeline
