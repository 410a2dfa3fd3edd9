// One chain: extract, simulate and fit performance build the same lumped
// compressor for one device, field by field, and the inputs the solvers derive
// (k_v, m_eff, zeta, force area, C_f, stroke) are the ones it runs on, each
// recorded with its source.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "device_text.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/physics/radial_gap.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/fit_command.hpp"
#include "microcomp/pipeline/loss_factors.hpp"
#include "microcomp/pipeline/progress.hpp"
#include "microcomp/pipeline/simulate.hpp"

namespace mp = microcomp::pipeline;
namespace ml = microcomp::lumped;

namespace {

// The three builds run the same computations in the same order on one thread
// count, so the models agree to the bit: exact comparison is the claim tested.
void expect_same_valve(const ml::Valve& a, const ml::Valve& b, std::size_t i) {
  SCOPED_TRACE("valve " + std::to_string(i));
  EXPECT_EQ(a.response, b.response);
  EXPECT_EQ(a.effective_mass, b.effective_mass);
  EXPECT_EQ(a.stiffness, b.stiffness);
  EXPECT_EQ(a.damping_ratio, b.damping_ratio);
  EXPECT_EQ(a.restitution, b.restitution);
  EXPECT_EQ(a.discharge_coefficient, b.discharge_coefficient);
  EXPECT_EQ(a.face_area, b.face_area);
  EXPECT_EQ(a.flow_model, b.flow_model);
  EXPECT_EQ(a.flow_coefficient, b.flow_coefficient);
  EXPECT_EQ(a.orifice_diameter, b.orifice_diameter);
  EXPECT_EQ(a.inner_radius, b.inner_radius);
  EXPECT_EQ(a.outer_radius, b.outer_radius);
  EXPECT_EQ(a.xi1, b.xi1);
  EXPECT_EQ(a.xi2, b.xi2);
  EXPECT_EQ(a.loss_table.size(), b.loss_table.size());
  EXPECT_EQ(a.reverse_leak_coefficient, b.reverse_leak_coefficient);
  EXPECT_EQ(a.ideal_open_area, b.ideal_open_area);
}

void expect_same_compressor(const ml::Compressor& a, const ml::Compressor& b) {
  EXPECT_EQ(a.gas.ambient_pressure, b.gas.ambient_pressure);
  EXPECT_EQ(a.gas.density, b.gas.density);
  EXPECT_EQ(a.gas.polytropic_index, b.gas.polytropic_index);
  EXPECT_EQ(a.gas.viscosity, b.gas.viscosity);
  ASSERT_EQ(a.stages.size(), b.stages.size());
  for (std::size_t j = 0; j < a.stages.size(); ++j) {
    SCOPED_TRACE("stage " + std::to_string(j));
    const ml::Stage &s = a.stages[j], &t = b.stages[j];
    EXPECT_EQ(s.stroke_volume, t.stroke_volume);
    EXPECT_EQ(s.dead_volume, t.dead_volume);
    EXPECT_EQ(s.frequency, t.frequency);
    EXPECT_EQ(s.phase, t.phase);
    EXPECT_EQ(s.stroke_model, t.stroke_model);
    EXPECT_EQ(s.electrical_compliance, t.electrical_compliance);
    EXPECT_EQ(s.drive_amplitude, t.drive_amplitude);
    EXPECT_EQ(s.pressure_compliance, t.pressure_compliance);
    EXPECT_EQ(s.reference_pressure, t.reference_pressure);
    ASSERT_EQ(s.diaphragm_modes.size(), t.diaphragm_modes.size());
    for (std::size_t k = 0; k < s.diaphragm_modes.size(); ++k) {
      EXPECT_EQ(s.diaphragm_modes[k].modal_mass, t.diaphragm_modes[k].modal_mass);
      EXPECT_EQ(s.diaphragm_modes[k].modal_stiffness, t.diaphragm_modes[k].modal_stiffness);
      EXPECT_EQ(s.diaphragm_modes[k].damping_ratio, t.diaphragm_modes[k].damping_ratio);
      EXPECT_EQ(s.diaphragm_modes[k].force_per_volt, t.diaphragm_modes[k].force_per_volt);
      EXPECT_EQ(s.diaphragm_modes[k].volume_per_coordinate,
                t.diaphragm_modes[k].volume_per_coordinate);
    }
  }
  EXPECT_EQ(a.interconnect_volumes, b.interconnect_volumes);
  ASSERT_EQ(a.valve_count(), b.valve_count());
  for (std::size_t i = 0; i < a.valve_count(); ++i)
    expect_same_valve(a.valve_at(i), b.valve_at(i), i);
}

const nlohmann::ordered_json& input(const nlohmann::ordered_json& inputs,
                                    const std::string& component_start,
                                    const std::string& quantity) {
  for (const auto& i : inputs)
    if (i["component"].get<std::string>().starts_with(component_start) && i["quantity"] == quantity)
      return i;
  ADD_FAILURE() << "no lumped input " << quantity << " of " << component_start;
  static const nlohmann::ordered_json none = nlohmann::ordered_json::object();
  return none;
}

/// The built-in disc and the head of a 0.8 mm SU-8 valve "v" (device-file text).
constexpr const char* kDiscAndValve = R"(  layers:
    - {name: plate, material: brass, thickness: 0.21 mm, radius: 10 mm}
    - {name: piezo, material: PZT-5A, thickness: 0.21 mm, radius: 7.5 mm, piezo: true}
valves:
  - name: v
    seat_hole_radius: 0.5 mm
    plate_radius: 0.8 mm
    plate_thickness: 100 um
    material: SU-8
    initial_gap: 10 um
)";

// A short quiet simulation: a few cycles recorded, Navier-Stokes on or off.
mp::SimulateOptions short_run(int cycles, int samples_per_cycle, bool navier_stokes) {
  mp::SimulateOptions so;
  so.cycles = cycles;
  so.samples_per_cycle = samples_per_cycle;
  so.quiet = true;
  so.navier_stokes = navier_stokes;
  return so;
}

// Appendix B air as a device file's gas block.
constexpr const char* kAppendixBAir = R"(gas: {viscosity: 1.983e-5 Pa s, density: 1.225 kg/m^3,
      polytropic_index: 1.401, ambient_pressure: 101.325 kPa}
)";

// One stage on valve v at 1 kHz with its stroke pinned, and Appendix B air.
const std::string kOneStageAt1kHz = std::string(R"(stages:
  - stroke_volume: 4.8e-9 m^3
    use: [stroke_volume]
    dead_volume: 7.86e-9 m^3
    inlet_valve: v
    outlet_valve: v
    drive: {voltage_amplitude: 30 V, frequency: 1 kHz}
)") + kAppendixBAir;

}  // namespace

TEST(OneChain, ExtractSimulateAndFitPerformanceBuildTheSameCompressor) {
  const mp::Device device = mp::default_device();
  mp::Progress quiet(false);
  mp::ExtractOptions options;
  options.plots = false;
  const mp::ExtractOutput extracted = mp::run_extract(device, options, quiet);
  ASSERT_TRUE(extracted.lumped_model.has_value());
  ASSERT_FALSE(extracted.failure.has_value());

  const mp::SimulateOptions so = short_run(1, 8, true);
  const mp::SimulateResult simulated = mp::run_simulate(device, so);
  expect_same_compressor(*extracted.lumped_model, simulated.compressor);

  const ml::Compressor fitted = mp::fit_performance_base_model(device);
  expect_same_compressor(*extracted.lumped_model, fitted);

  // The derived inputs are the ones it runs on, each saying where it came from.
  const auto& p = extracted.parameters;
  const auto& inputs = extracted.lumped_inputs;
  for (const char* valve : {"valve 1 (", "valve 2 ("}) {
    SCOPED_TRACE(valve);
    for (const auto& [quantity, parameter] :
         {std::pair{"stiffness", "valve.stiffness"},
          std::pair{"effective_mass", "valve.effective_mass"},
          std::pair{"damping_ratio", "valve.damping_ratio"},
          std::pair{"force_area", "valve.film_load_per_pascal"},
          std::pair{"flow_coefficient", "valve.flow_coefficient_navier_stokes"}}) {
      const auto& in = input(inputs, valve, quantity);
      EXPECT_EQ(in["value"].get<double>(), p.at(parameter).value) << quantity;
      EXPECT_TRUE(in["source"].get<std::string>().starts_with(std::string("derived: ") + parameter))
          << in["source"];
    }
    EXPECT_TRUE(
        input(inputs, valve, "restitution")["source"].get<std::string>().starts_with("device: "));
  }
  // The dynamic diaphragm runs on the FE's first mode, as reported.
  for (const auto& [quantity, parameter] :
       {std::pair{"mode1_force_per_volt", "diaphragm.mode1_force_per_volt"},
        std::pair{"mode1_volume_per_coordinate", "diaphragm.mode1_volume_per_coordinate"},
        std::pair{"mode1_frequency", "diaphragm.f1"}}) {
    const auto& in = input(inputs, "stage 1", quantity);
    EXPECT_EQ(in["value"].get<double>(), p.at(parameter).value) << quantity;  // bottom chamber
  }
  EXPECT_EQ(extracted.lumped_model->stages[0].diaphragm_modes.at(0).force_per_volt,
            p.at("diaphragm.mode1_force_per_volt").value);
  EXPECT_EQ(extracted.lumped_model->valve_at(0).face_area *
                extracted.lumped_model->valve_at(0).discharge_coefficient,
            p.at("valve.film_load_per_pascal").value);
}

// Pinned by `use`, the device's values replace the derived ones; what is not
// pinned is still derived.
TEST(OneChain, PinnedValuesReplaceDerivedOnes) {
  const mp::Device device = mp::parse_device(
      std::string("schema: 1\nname: pinned\ndiaphragm:\n") + kDiscAndValve + R"(    tether:
      arms: 3
      segments:
        - {length: 0.25 mm, width: 0.127 mm}
        - {length: 1.2 mm, width: 0.127 mm, turn: 90 deg}
        - {length: 0.25 mm, width: 0.127 mm, turn: -90 deg}
    lumped:
      stiffness: 500 N/m
      effective_mass: 7.49e-7 kg
      flow_coefficient: 0.7
      use: [stiffness, effective_mass, flow_coefficient]
)" + kOneStageAt1kHz,
      "pinned.yaml");
  const mp::SimulateOptions so = short_run(1, 8, false);
  const mp::SimulateResult r = mp::run_simulate(device, so);
  EXPECT_EQ(r.compressor.valve_at(0).stiffness, 500.0);
  EXPECT_EQ(r.compressor.valve_at(0).effective_mass, 7.49e-7);
  EXPECT_EQ(r.compressor.valve_at(0).flow_coefficient, 0.7);
  EXPECT_EQ(r.compressor.stages[0].stroke_volume, 4.8e-9);
  // Not pinned: derived by the ring-down, not the 0.095 a device might type.
  EXPECT_GT(r.compressor.valve_at(0).damping_ratio, 0.0);
  EXPECT_LT(r.compressor.valve_at(0).damping_ratio, 0.05);
}

// The chamber face decides which way the chamber pressure loads the diaphragm:
// flipped, the modal volume per coordinate changes sign against the piezo's
// modal force. A single stage then runs the same cycle half a drive period
// later (q -> -q maps one onto the other), so the flow is the same.
TEST(OneChain, ChamberFaceFlipsThePressureCouplingAgainstTheDrive) {
  const std::string text =
      std::string("schema: 1\nname: faces\ndiaphragm:\n  chamber_face: FACE\n") + kDiscAndValve +
      R"(    lumped:
      stiffness: 473 N/m
      effective_mass: 2.6e-7 kg
      damping_ratio: 0.05
      discharge_coefficient: 0.7
      face_area: 2.01e-6 m^2
      flow_coefficient: 0.7
stages:
  - dead_volume: 7.86e-9 m^3
    inlet_valve: v
    outlet_valve: v
    drive: {voltage_amplitude: 30 V, frequency: 5.8 kHz}
)" + kAppendixBAir;
  auto run = [&](const std::string& face) {
    std::string t = text;
    t.replace(t.find("FACE"), 4, face);
    const mp::SimulateOptions so = short_run(1, 8, false);
    return mp::run_simulate(mp::parse_device(t, face + ".yaml"), so);
  };
  const mp::SimulateResult bottom = run("bottom"), top = run("top");
  const ml::DiaphragmMode& b = bottom.compressor.stages[0].diaphragm_modes.at(0);
  const ml::DiaphragmMode& t = top.compressor.stages[0].diaphragm_modes.at(0);
  EXPECT_EQ(bottom.compressor.stages[0].stroke_model, ml::StrokeModel::dynamic);
  EXPECT_EQ(b.force_per_volt, t.force_per_volt);
  EXPECT_EQ(b.volume_per_coordinate, -t.volume_per_coordinate);
  EXPECT_GT(b.volume_per_coordinate * b.force_per_volt, 0.0);  // the bulge grows a bottom chamber
  const double flow = ml::solve_periodic(bottom.compressor, 1000.0).outlet_mass_flow;
  EXPECT_GT(flow, 0.0);
  // periodic tolerance 1e-5 of the flow scale, cycle means to ~100 rtol: 1e-3
  EXPECT_NEAR(ml::solve_periodic(top.compressor, 1000.0).outlet_mass_flow, flow, 1e-3 * flow);
}

// phase-map moves the fabricated two-stage device to f1 = 1 kHz, f2 = 3 kHz,
// 180 degrees apart; simulate runs the same device written at those
// frequencies. The stroke the diaphragm FE derives at the drive follows the
// frequency in both, so the models agree, and the map's maximum pressure is
// where simulate's flow first crosses zero.
namespace {

void replace(std::string& t, const std::string& a, const std::string& b) {
  const std::size_t at = t.find(a);
  ASSERT_NE(at, std::string::npos) << a;
  t.replace(at, a.size(), b);
}

/// The fabricated two-stage device with the constant stroke and the production
/// plate valve (the same chain, faster than the solid).
std::string two_stage_constant_stroke() {
  std::string text = microcomp::test::slurp(std::filesystem::path(MICROCOMP_SOURCE_DIR) /
                                            "validation/devices/le-two-stage.yaml");
  replace(text, "    model: solid ", "    model: plate ");
  for (std::size_t at = text.find("    dead_volume:"); at != std::string::npos;
       at = text.find("    dead_volume:", at + 40))
    text.insert(at, "    stroke_model: constant\n");
  return text;
}

}  // namespace

TEST(OneChain, PhaseMapAgreesWithSimulateAtTheMapsFrequencies) {
  const std::string text = two_stage_constant_stroke();
  std::string moved = text;
  replace(moved, "frequency: 4.8 kHz", "frequency: 1 kHz");
  replace(moved, "frequency: 5.26 kHz", "frequency: 3 kHz");
  replace(moved, "phase: 0 deg               # not stated", "phase: 0 deg # not stated");
  const std::size_t stage2 = moved.find("name: stage2");
  moved.replace(moved.find("phase: 0 deg", stage2), 12, "phase: 180 deg");

  mp::PhaseMapOptions po;
  po.quiet = true;
  po.frequency_ratios = {3.0};
  po.phases = {std::numbers::pi};
  const mp::SimulateResult map = mp::run_phase_map(mp::parse_device(text, "two.yaml"), po);
  ASSERT_EQ(map.trace.rows.size(), 1u);
  const double rise = map.trace.rows[0][3];

  const mp::SimulateOptions so = short_run(1, 8, true);
  const ml::Compressor at_drive =
      mp::run_simulate(mp::parse_device(text, "two.yaml"), so).compressor;
  const ml::Compressor at_map =
      mp::run_simulate(mp::parse_device(moved, "moved.yaml"), so).compressor;
  // The receptance is a modal sum evaluated in a different order: round-off.
  ml::Compressor shifted = at_drive;
  shifted.stages[0].set_drive(1000.0, 0.0);
  shifted.stages[1].set_drive(3000.0, std::numbers::pi);
  for (std::size_t j = 0; j < 2; ++j) {
    SCOPED_TRACE("stage " + std::to_string(j + 1));
    EXPECT_NEAR(shifted.stages[j].stroke_volume, at_map.stages[j].stroke_volume,
                1e-12 * at_map.stages[j].stroke_volume);
    EXPECT_NEAR(
        std::remainder(shifted.stages[j].phase - at_map.stages[j].phase, 2.0 * std::numbers::pi),
        0.0, 1e-12);
  }
  // Brent stops within 0.5 Pa of the root of cbrt(flow): 0.1 % of ~10 kPa is 10 Pa.
  EXPECT_GT(ml::solve_periodic(at_map, 0.5 * rise).outlet_mass_flow, 0.0);
  EXPECT_GT(ml::solve_periodic(at_map, 0.999 * rise).outlet_mass_flow, 0.0);
  EXPECT_LT(ml::solve_periodic(at_map, 1.001 * rise).outlet_mass_flow, 0.0);
}

// A map point whose search does not converge is kept, marked and named; the
// others are not thrown away with it.
TEST(OneChain, PhaseMapKeepsAndMarksAPointThatDidNotConverge) {
  mp::PhaseMapOptions po;
  po.quiet = true;
  po.frequency_ratios = {1.0};
  po.phases = {0.0, std::numbers::pi};
  po.solver.max_cycles = 3;  // too few for a periodic state from rest
  const mp::SimulateResult map =
      mp::run_phase_map(mp::parse_device(two_stage_constant_stroke(), "two.yaml"), po);
  ASSERT_EQ(map.trace.rows.size(), 2u);
  EXPECT_FALSE(map.complete);
  const std::size_t converged = map.trace.columns.size() - 1;
  EXPECT_EQ(map.trace.columns[converged], "converged [-]");
  int failed = 0;
  for (const auto& row : map.trace.rows) failed += row[converged] == 0.0 ? 1 : 0;
  EXPECT_GE(failed, 1);
  ASSERT_EQ(map.warnings.size(), std::size_t(failed));
  EXPECT_NE(map.warnings[0].find("did not converge"), std::string::npos) << map.warnings[0];
  EXPECT_NE(map.warnings[0].find("max_cycles"), std::string::npos) << map.warnings[0];
}

namespace {

// The one loss law both table tests tabulate: Eq. 3-14 with xi1 = 1.3, xi2 = 4.
constexpr const char* kLossLaw =
    "      flow_model: lubrication\n      loss_factor_viscous: 1.3\n      loss_factor_inertial: 4";

// One stage on valve v, its plate values pinned, with the given lines of its
// lumped flow law (indented for the valve's lumped block).
mp::Device device_with(const std::string& flow_law) {
  return mp::parse_device(std::string("schema: 1\nname: table\ndiaphragm:\n") + kDiscAndValve +
                              R"(    lumped:
      stiffness: 473 N/m
      effective_mass: 7.49e-7 kg
      damping_ratio: 0.1
      face_area: 2e-6 m^2
      discharge_coefficient: 1
      use: [stiffness, effective_mass, damping_ratio, discharge_coefficient]
)" + flow_law + "\n" + kOneStageAt1kHz,
                          "table.yaml");
}

/// Reading the device fails with an InputError at `field`, located at `row` of
/// the table file.
void expect_refused(const std::string& flow_law, const std::string& field, const std::string& row) {
  try {
    device_with(flow_law);
    ADD_FAILURE() << "expected an InputError";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_NE(e.location().find(row), std::string::npos) << e.what();
  }
}

}  // namespace

// A loss-factor table over gaps is what the lumped valve interpolates in its
// gap; a table whose rows all carry one (xi1, xi2) must run the cycle the
// lubrication model runs with that pair, step for step.
TEST(OneChain, AConstantLossTableRunsTheLubricationModelsCycle) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "microcomp-loss-table-test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path table = dir / "loss_factors.csv";
  {
    std::ofstream csv(table);
    csv << "gap_height [um],xi1 [-],xi2 [-]\n5,1.3,4\n20,1.3,4\n40,1.3,4\n";
  }
  const mp::Device tabulated =
      device_with("      flow_model: loss_table\n      loss_table: " + table.string());
  ASSERT_EQ(tabulated.valves[0].lumped.loss_table.size(), 3u);
  EXPECT_DOUBLE_EQ(tabulated.valves[0].lumped.loss_table[1].gap, 20e-6);  // [um] read as SI
  const mp::Device constant = device_with(kLossLaw);
  const mp::SimulateOptions so = short_run(2, 16, false);
  const mp::SimulateResult a = mp::run_simulate(tabulated, so);
  const mp::SimulateResult b = mp::run_simulate(constant, so);
  EXPECT_EQ(a.compressor.valve_at(0).flow_model, ml::ValveFlowModel::loss_table);
  ASSERT_EQ(a.trace.rows.size(), b.trace.rows.size());
  ASSERT_FALSE(a.trace.rows.empty());
  // Interpolating between equal rows returns the row's value exactly, so the
  // two integrations take the same steps: the traces agree to the bit.
  for (std::size_t i = 0; i < a.trace.rows.size(); ++i) EXPECT_EQ(a.trace.rows[i], b.trace.rows[i]);

  // A table that is not increasing in the gap is refused, naming the CSV row.
  {
    std::ofstream csv(table);
    csv << "gap_height [m],xi1 [-],xi2 [-]\n2e-5,1.3,4\n1e-5,1.3,4\n";
  }
  expect_refused("      flow_model: loss_table\n      loss_table: " + table.string(), "gap_height",
                 "row 2");
  std::filesystem::remove_all(dir);
}

// The Navier-Stokes points file (as `loss-factors` writes it) is what a
// flow_table valve interpolates; points of one quadratic loss law over all
// heights must run the cycle the lubrication model runs with that law.
TEST(OneChain, AFlowTableOfOneLossLawRunsTheLubricationModelsCycle) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "microcomp-flow-table-test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "valve_pressure_flow_navier_stokes.csv";
  namespace ph = microcomp::physics;
  microcomp::cfd::LossFactorTable table;  // the valve of kDiscAndValve, Appendix B air
  table.geometry.hole_radius = 0.5e-3;
  table.geometry.plate_radius = 0.8e-3;
  table.geometry.plate_thickness = 100e-6;
  const ph::RadialGapGeometry gap{0.5e-3, 0.8e-3};
  for (double h : {5e-6, 20e-6, 40e-6}) {
    microcomp::cfd::LossFactorRow row;
    row.gap_height = h;
    for (double dp : {500.0, 5000.0, 10000.0, 15000.0}) {
      microcomp::cfd::ValveFlowPoint p;
      p.gap_height = h;
      p.pressure_drop = dp;
      p.converged = dp != 10000.0 || h != 20e-6;  // a failed point is left out
      p.accurate = true;
      p.volume_flow =
          ph::quadratic_loss_flow(1.3 * ph::viscous_coefficient(gap, table.gas.viscosity, h),
                                  4.0 * ph::inertial_coefficient(gap, table.gas.density, h), dp);
      row.points.push_back(p);
    }
    table.rows.push_back(row);
  }
  mp::write_csv(mp::loss_factor_points_csv(table, file.filename().string()), file);
  const mp::Device tabulated =
      device_with("      flow_model: flow_table\n      flow_table: " + file.string());
  const auto& rows = tabulated.valves[0].lumped.flow_table.rows;
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].pressure_drop.size(), 3u);  // the failed point is not interpolated
  const mp::Device constant = device_with(kLossLaw);
  const mp::SimulateOptions so = short_run(1, 8, false);
  const mp::SimulateResult a = mp::run_simulate(tabulated, so);
  const mp::SimulateResult b = mp::run_simulate(constant, so);
  EXPECT_EQ(a.compressor.valve_at(0).flow_model, ml::ValveFlowModel::flow_table);
  EXPECT_EQ(b.compressor.valve_at(0).flow_model, ml::ValveFlowModel::lubrication);
  // The two flow laws agree to round-off, so the periodic states differ by the
  // integration's error control only: integrated to rtol 1e-9 and a periodic
  // criterion of 1e-9, their mean flows agree to 100 rtol of the flow (the
  // amplification of seat-event timing, SolverOptions), where they pump.
  ml::SolverOptions tight;
  tight.relative_tolerance = 1e-9;
  tight.periodic_tolerance = 1e-9;
  const double back_pressure = 2000.0;
  const ml::OperatingPoint pa = ml::solve_periodic(a.compressor, back_pressure, tight);
  const ml::OperatingPoint pb = ml::solve_periodic(b.compressor, back_pressure, tight);
  ASSERT_TRUE(pa.converged) << pa.message;
  ASSERT_TRUE(pb.converged) << pb.message;
  ASSERT_GT(pb.outlet_mass_flow, 0.0);
  EXPECT_NEAR(pa.outlet_mass_flow, pb.outlet_mass_flow,
              100.0 * tight.relative_tolerance * pb.outlet_mass_flow);

  // A table of another valve's geometry is refused, naming the column and row.
  table.geometry.plate_radius = 0.9e-3;
  mp::write_csv(mp::loss_factor_points_csv(table, file.filename().string()), file);
  expect_refused("      flow_model: flow_table\n      flow_table: " + file.string(), "plate_radius",
                 "row 1");
  std::filesystem::remove_all(dir);
}
