// The tethered valve (Sections 3.2.5, 3.2.6, Table 3-10) on its structural model
// (the built-in device's: the 3-D solid) and the fluid-structure coupling (plate FE),
// on the built-in device's default geometry:
//  - judged: the default geometry's FE k_v against the 473 N/m it was sized to
//    (5%), the diaphragm meshed as triangles against the axisymmetric FE (1%),
//    the coupling's rigid plate on a spring against the corrected Eq. 3-26/3-27
//    (1%), the film's squeeze damping of a rigid disc against 3 pi mu R^4/(2 h^3) (1%);
//    The production mesh (coarse_solid) against the reference solid: k_v (2 %) and
//    the piston frequency (1 %);
//  - reported: m_eff, f1, zeta and the loaded frequency beside Table 3-10, the
//    beam formula (Eq. 3-29..3-32) and the plate FE beside the solid.
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "../extract/model_inputs.hpp"
#include "../validation_cases.hpp"
#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/valve_fsi.hpp"
#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/planform_plate.hpp"
#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/pipeline/csv.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/loss_factors.hpp"
#include "microcomp/pipeline/planform_meshes.hpp"
#include "microcomp/pipeline/valve_coupling.hpp"

namespace microcomp::pipeline {
namespace {

double quantity(const CsvTable& t, const std::string& name) { return t.lookup("quantity", name); }

std::vector<ValidationCase> default_valve_cases() {
  const CsvTable t = CsvTable::embedded("validation/data/valve_geometry.csv");
  const Device device = default_device();
  const Valve& valve = device.valves.front();
  // One plate FE for the plate cases and the ring-down, as extract does.
  const ValveStructure structure(device, valve);
  const fem::ValvePlateCharacterization c = characterize_valve(device, valve, &structure);
  std::vector<ValidationCase> cases;
  cases.push_back(
      compare("valve.default_geometry.stiffness", "Section 4.1.3 / Table 3-10 (COMSOL k = 473 N/m)",
              quantity(t, "spring_stiffness_fea"), c.stiffness, "N/m", Tolerance::relative(0.05),
              "the default arm geometry (le-single-stage.yaml) is sized to this k_v on its "
              "structural model (model: solid) with SU-8 at 4.02 GPa; the text gives no arm "
              "dimensions"));
  cases.push_back(
      report_only("valve.default_geometry.f1", "Table 3-10 (static, 5.76 kHz)",
                  quantity(t, "first_mode_static"), c.f1, "Hz",
                  "first (piston) mode of the valve's structural model with SU-8 1145 kg/m^3; the "
                  "dissertation's CAD mass and arm layout are unknown"));
  cases.push_back(report_only(
      "valve.default_geometry.effective_mass", "Table 3-10 (749 ng, read 7.49e-7 kg)",
      quantity(t, "effective_mass"), c.effective_mass, "kg",
      "1 / a_p^2 of the piston mode: 7.49e-7 kg is k / (2 pi 4.0 kHz)^2, i.e. the loaded "
      "frequency; with the unloaded 5.76 kHz Table 3-10's k gives 3.6e-7 kg, so its 'same "
      "mass' for both columns cannot hold"));
  cases.push_back(report_only(
      "valve.default_geometry.beam_formula_stiffness", "Eq. 3-29..3-32 (fixed-guided beams)",
      c.stiffness, c.beam_formula_stiffness, "N/m",
      "computed = beam formula, reference = FE: the formula treats every segment as "
      "fixed-guided; the turned joints twist and the root and anchor are elastic, which the "
      "FE includes"));
  if (c.model == fem::ValveStructureModel::solid) {
    // The same valve on the production mesh and on the plate FE, against the reference.
    const auto on_model = [&device](fem::ValveStructureModel model) {
      Device d = device;
      d.valves.front().structure_model = model;
      return characterize_valve(d, d.valves.front(), nullptr);
    };
    const fem::ValvePlateCharacterization coarse = on_model(fem::ValveStructureModel::coarse_solid);
    // The production mesh has 2.5x the reference's arm elements; halving the reference's
    // moves k_v by 0.33 %, and at the observed second-order rate 2.5x coarser is about
    // 2 % (the corners' stress singularities keep the rate below the smooth h^4).
    cases.push_back(compare(
        "valve.default_geometry.production_model_stiffness",
        "the solid model's k_v on the reference mesh", c.stiffness, coarse.stiffness, "N/m",
        Tolerance::relative(0.02),
        "computed = coarse_solid (one element across the arm, the disc at 4 t), reference = "
        "solid (2.5 across, the disc at t): the discretisation error of the production mesh"));
    cases.push_back(
        compare("valve.default_geometry.production_model_piston_frequency",
                "the solid model's piston mode on the reference mesh", c.piston_mode_frequency,
                coarse.piston_mode_frequency, "Hz", Tolerance::relative(0.01),
                "frequency ~ sqrt(k / m): half of k_v's discretisation error, the modal mass being "
                "the disc's, which both meshes carry alike"));
    cases.push_back(report_only(
        "valve.default_geometry.plate_model_stiffness", "the solid model's k_v (3-D elasticity)",
        c.stiffness, on_model(fem::ValveStructureModel::plate).stiffness, "N/m",
        "computed = plate FE (Saint-Venant torsion on the arms), reference = solid: the "
        "plate omits the transverse shear and the through-thickness flexibility of the joints, "
        "roots and anchors of arms about as wide as thick"));
  }

  // The default valve's ring-down at 7 kPa (planform FE modes + film).
  const ValveRingDown rd = valve_ring_down(device, structure);
  cases.push_back(report_only(
      "valve_fsi.default_valve.damping_ratio", "Table 3-10 (Ansys 2-way FSI, 7 kPa)",
      quantity(t, "damping_ratio_transient"), rd.fit.damping_ratio.value, "-",
      "incompressible squeeze film at the ~29 um lifted gap: c ~ 1/h^3 damps far less than the "
      "printed 0.095, which the text does not derive"));
  cases.push_back(report_only(
      "valve_fsi.default_valve.loaded_frequency", "Table 3-10 (4.0 kHz under load)",
      quantity(t, "first_mode_loaded_transient"), rd.fit.natural_frequency.value, "Hz",
      "a lubrication film at fixed boundary pressures adds damping but no stiffness or mass, so "
      "the loaded frequency stays at the unloaded one; the printed drop to 4.0 kHz needs gas "
      "inertia or compressibility the Reynolds film omits"));
  return cases;
}

/// The piezo diaphragm of the built-in device meshed as triangles against the
/// axisymmetric FE: centre deflection per volt and per pascal.
std::vector<ValidationCase> diaphragm_triangle_cases() {
  const Device device = default_device();
  const fem::Laminate laminate = laminate_of(device);
  const fem::AxisymmetricPlate axisymmetric(laminate);
  const fem::StrokeCoefficients reference = axisymmetric.stroke_coefficients(fem::Face::top);
  const fem::PlanformPlate plate(fem::concentric_laminate_model(laminate));
  std::vector<ValidationCase> cases;
  fem::PlanformLoad volts;
  for (const fem::Layer& l : laminate.layers)
    if (l.piezoelectric) volts.layer_voltage.emplace_back(l.name, 1.0);
  fem::PlanformLoad pascals;
  for (int r : plate.mesh().triangle_region)
    if (std::none_of(pascals.region_pressure.begin(), pascals.region_pressure.end(),
                     [r](const auto& p) { return p.first == r; }))
      pascals.region_pressure.emplace_back(r, -1.0);  // on the top face: along -z
  auto centre = [&](const fem::PlanformLoad& load) {
    const fem::PlanformStaticSolution x = plate.solve_static(load);
    for (int i = 0; i < plate.mesh().vertex_count(); ++i)
      if (std::hypot(plate.mesh().vertices[i].x, plate.mesh().vertices[i].y) < 1e-12) return x.w[i];
    return std::nan("");
  };
  cases.push_back(compare("diaphragm.triangles.center_deflection_per_volt",
                          "axisymmetric plate FE (Table 3-3 checked against CLPT)",
                          reference.center_deflection_per_volt, centre(volts), "m/V",
                          Tolerance::relative(0.01),
                          "DKT + LST triangles on concentric discs, piezo eigenstrain load"));
  cases.push_back(compare("diaphragm.triangles.center_deflection_per_pascal",
                          "axisymmetric plate FE (Table 3-4 checked against CLPT)",
                          reference.center_deflection_per_pascal, centre(pascals), "m/Pa",
                          Tolerance::relative(0.01), "uniform pressure on the top face"));
  return cases;
}

std::vector<ValidationCase> coupling_closed_form_cases() {
  const CsvTable t = CsvTable::embedded("validation/data/valve_geometry.csv");
  const Device device = default_device();
  const Valve& valve = device.valves.front();
  const physics::Gas& gas = device.gas;
  const double k = quantity(t, "spring_stiffness_fea");
  const double p_in = quantity(t, "transient_fsi_inlet_pressure");
  std::vector<ValidationCase> cases;

  // Rigid plate on a spring: the corrected Eq. 3-26 with gap h0 + W/k, and Eq. 3-27.
  const cfd::ValveFilm film =
      cfd::annular_valve_film(valve.seat_hole_radius, valve.plate_radius, valve.initial_gap, 128);
  const cfd::ValveOperatingPoint point =
      cfd::solve_valve_point(film, gas, cfd::rigid_plate_deflection(film, k), p_in);
  const cfd::RadialGap seat{valve.seat_hole_radius, valve.plate_radius, valve.initial_gap};
  const double lift = cfd::lubrication_load(seat, p_in) / k;
  cases.push_back(compare("valve_fsi.rigid_plate.lift_at_7kPa",
                          "corrected Eq. 3-26 (k h2 = W, xi = 1)", lift, point.lift, "m",
                          Tolerance::relative(0.01),
                          "2-D Reynolds film + rigid plate on k = 473 N/m, 128 rim segments"));
  const double q = cfd::lubrication_flow(
      {seat.inner_radius, seat.outer_radius, valve.initial_gap + lift}, gas, p_in);
  cases.push_back(compare("valve_fsi.rigid_plate.flow_at_7kPa", "Eq. 3-27 at the gap h0 + h2", q,
                          point.volume_flow, "m^3/s", Tolerance::relative(0.01), "same coupling"));

  // Squeeze film of a rigid disc: the film force per unit plate velocity.
  const double h = valve.initial_gap, radius = valve.plate_radius;
  const cfd::ValveFilm disc = cfd::disc_film(radius, h, 128);
  const cfd::ModalBasis piston = cfd::rigid_piston_basis(disc, 1.0, k);
  const double c = cfd::film_damping_matrix(disc, gas, piston).front();  // m = 1: c = C_00
  cases.push_back(compare(
      "valve_fsi.squeeze_film.rigid_disc_damping", "closed form c = 3 pi mu R^4 / (2 h^3)",
      physics::disc_squeeze_film_damping(radius, gas.viscosity, h), c, "N s/m",
      Tolerance::relative(0.01), "P1 Reynolds with the squeeze term, 128 rim segments, h = 10 um"));

  return cases;
}

}  // namespace

void register_valve_cases(std::vector<ValidationGroup>& groups) {
  groups.push_back(
      {"default valve (planform FE and fluid-structure, Table 3-10)", default_valve_cases});
  groups.push_back(
      {"diaphragm as triangles (planform FE vs axisymmetric)", diaphragm_triangle_cases});
  groups.push_back({"valve fluid-structure closed forms (Eq. 3-26/3-27, squeeze film)",
                    coupling_closed_form_cases});
}

}  // namespace microcomp::pipeline
