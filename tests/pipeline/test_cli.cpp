// The microcomp program end to end: extract on the built-in device writes the
// documented results; each kind of bad input exits 2 with one line naming
// file:line:column and field, and leaves no results folder behind.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "cli_fixture.hpp"
#include "device_text.hpp"
#include "microcomp/pipeline/output.hpp"

namespace fs = std::filesystem;

using microcomp::test::CliRun;
using microcomp::test::CliTest;
using microcomp::test::slurp;

TEST_F(CliTest, ExtractDefaultDeviceWritesParametersJson) {
  const CliRun r = run("extract -o out --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Every plot read back from its script: its data file, its axis units.
  const std::vector<std::string> plots = microcomp::test::check_plot_scripts(dir_ / "out");
  for (const char* expected :
       {"diaphragm_frequency_response", "diaphragm_profile", "frequency_sweep_deflection",
        "frequency_sweep_flow", "frequency_sweep_pressure", "performance_curve",
        "theoretical_ratio_vs_stages", "valve_flexible_flow", "valve_flexible_lift",
        "valve_pressure_flow", "valve_pressure_flow_navier_stokes", "valve_ring_down"})
    EXPECT_NE(std::find(plots.begin(), plots.end(), expected), plots.end()) << expected;
  // The drive frequency is marked on the response, the measured end points overlaid.
  EXPECT_NE(slurp(dir_ / "out/diaphragm_frequency_response.gp").find("stage 1 drive"),
            std::string::npos);
  EXPECT_NE(slurp(dir_ / "out/performance_curve.gp").find("performance_measured.csv"),
            std::string::npos);
  const auto doc = nlohmann::json::parse(slurp(dir_ / "out/parameters.json"));
  EXPECT_EQ(doc["device"], "le-single-stage");
  // Table 5-2: 1.95 for the fabricated single stage (Eq. 4-1, n = 1.401), printed to
  // two decimals: half a unit of the last.
  EXPECT_NEAR(doc["parameters"]["total.theoretical_pressure_ratio"]["value"].get<double>(), 1.95,
              0.005);
  EXPECT_TRUE(fs::exists(dir_ / "out/theoretical_ratio.csv"));
  // Eq. 3-21 on Table 3-6's valve: Q/dp = pi h^3 / (6 mu ln(r2/r1)); the same closed
  // form, so round-off.
  const double q_per_pa = std::numbers::pi * 1e-15 / (6 * 1.983e-5 * std::log(0.8 / 0.5));
  EXPECT_NEAR(
      doc["parameters"]["valve.fixed_plate_flow_per_pascal"]["value"].get<double>() / q_per_pa, 1.0,
      1e-12);
  EXPECT_TRUE(fs::exists(dir_ / "out/valve_pressure_flow.csv"));
  // Navier-Stokes at the 10 um working gap (Re ~ 15): the gap-alone drop is in the
  // lubrication limit, xi1 = 1 within 2%; the total includes the hole and the turns.
  const auto& xi1 = doc["parameters"]["valve.loss_factor_viscous"];
  EXPECT_NEAR(xi1["settings"]["gap_alone_xi1"].get<double>(), 1.0, 0.02);
  EXPECT_GT(xi1["value"].get<double>(), xi1["settings"]["gap_alone_xi1"].get<double>());
  EXPECT_TRUE(fs::exists(dir_ / "out/loss_factors.csv"));
  EXPECT_NE(slurp(dir_ / "out/valve_flow_field.vtu").find("velocity_m_s"), std::string::npos);
  // The lumped stage: performance.* present.
  EXPECT_TRUE(doc["parameters"].contains("performance.max_pressure_rise"));
  EXPECT_TRUE(fs::exists(dir_ / "out/frequency_sweep.csv"));
  EXPECT_NE(r.out.find("stage1.theoretical_pressure_ratio"), std::string::npos);
  // The valve plate by planform FE and its fluid-structure ring-down (Table 3-10 form).
  const auto& p = doc["parameters"];
  for (const char* name : {"valve.stiffness", "valve.effective_mass", "valve.f1",
                           "valve.tilt_mode_frequency", "valve.stiffness_beam_formula"})
    EXPECT_GT(p[name]["value"].get<double>(), 0.0) << name;
  // m_eff = 1 / a_p^2 and the piston mode's compliance share k_v a_p^2 / omega_p^2
  // multiply to k_v / omega_p^2: an identity of the printed numbers.
  const double omega =
      2 * std::numbers::pi * p["valve.piston_mode_frequency"]["value"].get<double>();
  EXPECT_NEAR(p["valve.effective_mass"]["value"].get<double>() * omega * omega *
                  p["valve.piston_compliance_share"]["value"].get<double>() /
                  p["valve.stiffness"]["value"].get<double>(),
              1.0, 1e-9);
  EXPECT_GT(p["valve.tilt_mode_frequency"]["value"].get<double>(),
            p["valve.f1"]["value"].get<double>());
  const auto& zeta = p["valve.damping_ratio"];
  EXPECT_GT(zeta["value"].get<double>(), 0.0);
  EXPECT_LT(zeta["value"].get<double>(), 1.0);
  EXPECT_TRUE(zeta.contains("sigma") && zeta["sigma"].get<double>() > 0.0);
  EXPECT_GT(p["valve.loaded_frequency"]["sigma"].get<double>(), 0.0);
  // The flexible-plate model fitted to the coupled curve gives back the FE k_v and the
  // 10 um initial gap, within the plate's own bending and the film's P1 error (2%).
  EXPECT_NEAR(p["valve.flexible_curve_stiffness"]["value"].get<double>() /
                  p["valve.stiffness"]["value"].get<double>(),
              1.0, 0.02);
  EXPECT_NEAR(p["valve.flexible_curve_initial_gap"]["value"].get<double>() / 10e-6, 1.0, 0.02);
  // The lumped stage took the fitted zeta (for both valves, in flow order), not
  // the device file's 0.095, and says where it came from.
  for (const auto& v : p["performance.max_pressure_rise"]["settings"]["valves"]) {
    EXPECT_EQ(v["damping_ratio"].get<double>(), zeta["value"].get<double>());
    EXPECT_TRUE(v["damping_source"].get<std::string>().starts_with("derived: valve.damping_ratio"))
        << v;
  }
  for (const char* file :
       {"valve_plate.vtu", "valve_modes.csv", "valve_ring_down.csv", "valve_flexible_curve.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / file)) << file;
  EXPECT_NE(slurp(dir_ / "out/valve_plate.vtu").find("mode1_"), std::string::npos);
}

// `microcomp mesh`: the planform meshes as VTU with a quality report; the valve
// mesh keeps the 20 degree angle bound of Delaunay refinement.
TEST_F(CliTest, MeshWritesPlanformMeshesAndQuality) {
  const CliRun r = run("mesh -o meshes");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(slurp(dir_ / "meshes/mesh_quality.json"));
  ASSERT_EQ(doc.size(), 2u);  // the valve and the diaphragm
  for (const auto& m : doc) {
    EXPECT_GE(m["min_angle_degrees"].get<double>(), 20.0) << m["mesh"];
    EXPECT_GT(m["triangles"].get<int>(), 100) << m["mesh"];
    EXPECT_TRUE(fs::exists(dir_ / "meshes" / m["file"].get<std::string>()));
  }
  EXPECT_NE(r.out.find("valve su8-tether"), std::string::npos) << r.out;
}

// A valve given as an outline (CAD form) meshes like the arm chains.
TEST_F(CliTest, MeshesAnOutlineValve) {
  std::ofstream(dir_ / "outline.yaml") << microcomp::test::outline_device(0.127, 2.0).text;
  const CliRun r = run("mesh outline.yaml -o meshes");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(slurp(dir_ / "meshes/mesh_quality.json"));
  EXPECT_GE(doc[0]["min_angle_degrees"].get<double>(), 20.0);
}

// A tether arm of zero width: exit 2, one line naming the segment and the file.
TEST_F(CliTest, MeshRejectsBadTetherGeometry) {
  std::string text = microcomp::test::single_stage_text();
  const std::string from = "{length: 1.2 mm, width: 0.163 mm, turn: 90 deg}";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "{length: 1.2 mm, width: 0 mm, turn: 90 deg}");
  std::ofstream(dir_ / "bad.yaml") << text;
  const CliRun r = run("mesh bad.yaml -o meshes");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("segments[1].width"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "meshes"));
}

TEST_F(CliTest, SimulateWritesTraceAndSummary) {
  const CliRun r =
      run("simulate --frequency '1 kHz' --back-pressure '2 kPa' --cycles 1 --samples 50 "
          "--trace t.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("periodic after"), std::string::npos) << r.out;
  const std::string csv = slurp(dir_ / "t.csv");
  // Header + 51 samples (both ends of the recorded cycle).
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 52);
  EXPECT_NE(csv.find("chamber1_pressure [Pa]"), std::string::npos);
  EXPECT_NE(csv.find("chamber1_volume [m^3]"), std::string::npos);
  EXPECT_NE(csv.find("chamber1_drive_voltage [V]"), std::string::npos);
  EXPECT_EQ(run("simulate --frequency '1 kg'").exit_code, 2);
}

TEST_F(CliTest, KilledExtractLeavesNothingThatLooksComplete) {
  // Killed at several moments: the results folder is either absent or complete.
  for (const char* delay : {"0.05", "0.15", "0.3", "0.6"}) {
    fs::remove_all(dir_ / "out");
    run(std::string("--version >/dev/null; timeout -s KILL ") + delay +
        " '" MICROCOMP_EXE "' extract -o out -q --no-plots --no-navier-stokes; true");
    if (fs::exists(dir_ / "out")) {
      EXPECT_TRUE(fs::exists(dir_ / "out/parameters.json")) << delay;
      EXPECT_TRUE(fs::exists(dir_ / "out/performance_curve.csv")) << delay;
    }
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (name.find("partial") != std::string::npos) {
        EXPECT_EQ(name.rfind(".out.partial-", 0), 0u) << name;  // hidden, says partial
      }
    }
  }
}

TEST_F(CliTest, ReadmeFitAndLossFactorExamplesRun) {
  const CliRun fit =
      run("fit ring-down '" MICROCOMP_SOURCE_DIR "/validation/examples/fit/ring_down.csv' -o fit");
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const auto doc = nlohmann::json::parse(slurp(dir_ / "fit/fit.json"));
  EXPECT_EQ(doc["status"], "converged");
  EXPECT_EQ(microcomp::test::check_plot_scripts(dir_ / "fit"),
            std::vector<std::string>{"fit_curve"});
  // Thin gap, low Re: the Navier-Stokes loss factor of the total drop is close
  // to lubrication theory's 1 (hole and turns add a few per cent).
  const CliRun loss = run("loss-factors --heights '5 um' --pressures '0.5 kPa' '1 kPa' -o lf -q");
  ASSERT_EQ(loss.exit_code, 0) << loss.err;
  // Table 3-7 as printed is overlaid on the regenerated loss factors.
  EXPECT_EQ(microcomp::test::check_plot_script(dir_ / "lf/loss_factors.gp"), 5);
  const std::string csv = slurp(dir_ / "lf/loss_factors.csv");
  const auto line = csv.substr(csv.find('\n') + 1);
  double h = 0, a1 = 0, a2 = 0, xi1 = 0;
  ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &h, &a1, &a2, &xi1), 4) << csv;
  EXPECT_NEAR(h, 5e-6, 1e-12);  // the requested height, echoed
  EXPECT_NEAR(xi1, 1.0, 0.05);
}

TEST_F(CliTest, ExtractWithNavierStokesValveFlowAndDiaphragmStroke) {
  std::string text =
      microcomp::test::mutate(microcomp::test::single_stage_text(), "      flow_coefficient: 0.7 ",
                              "      flow_model: navier_stokes\n      flow_coefficient: 0.7 ");
  std::ofstream(dir_ / "dev.yaml") << text;
  const CliRun r = run("extract dev.yaml -o out -q --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(slurp(dir_ / "out/parameters.json"));
  // The device file it ran is kept, byte for byte, and fingerprinted.
  EXPECT_EQ(slurp(dir_ / "out" / doc["device_file_copy"].get<std::string>()), text);
  EXPECT_EQ(doc["device_file_sha256"].get<std::string>(), microcomp::pipeline::sha256_hex(text));
  const auto& rise = doc["parameters"]["performance.max_pressure_rise"];
  EXPECT_EQ(rise["settings"]["valves"][0]["flow_model"],
            "lubrication with loss factors (Eq. 3-14)");
  // It pumps at the device's 5.8 kHz and cannot beat the zero-flow theory.
  EXPECT_GT(rise["value"].get<double>(), 0.0);
  EXPECT_LT(rise["value"].get<double>(),
            (doc["parameters"]["total.theoretical_pressure_ratio"]["value"].get<double>() - 1.0) *
                101325.0);

  // Without the Navier-Stokes stage the valve model has no loss factors: bad input.
  const CliRun skipped = run("extract dev.yaml -o out2 -q --no-plots --no-navier-stokes");
  EXPECT_EQ(skipped.exit_code, 2) << skipped.err;
  EXPECT_NE(skipped.err.find("valves[0].lumped.flow_model"), std::string::npos) << skipped.err;
}

TEST_F(CliTest, LossFactorsNeedTwoPressureDrops) {
  // Eq. 3-22 has two coefficients: one drop cannot fix them (it used to give zeros).
  const CliRun r = run("loss-factors --heights '10 um' --pressures '5 kPa' -o lf -q");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--pressures"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at least 2"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "lf"));
  EXPECT_EQ(run("loss-factors --heights '10 um' --outlet-length '-1 mm' -o lf -q").exit_code, 2);
}

TEST_F(CliTest, PhaseMapOfTheTwoStageDevice) {
  // Section 4.3.4's map is a statement about swept volumes: the constant stroke.
  std::string text = microcomp::test::slurp(std::filesystem::path(MICROCOMP_SOURCE_DIR) /
                                            "validation/devices/le-two-stage.yaml");
  const std::string constant = "    stroke_model: constant\n";
  for (std::size_t at = text.find("    dead_volume:"); at != std::string::npos;
       at = text.find("    dead_volume:", at + constant.size() + 1))
    text.insert(at, constant);
  std::ofstream(dir_ / "two.yaml") << text;
  const CliRun r = run("phase-map two.yaml --f1 '1 kHz' --ratios 1 --phases 0 180 -o map.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = slurp(dir_ / "map.csv");
  double ratio = 0, phase = 0, in_phase = 0, opposed = 0, rise = 0, pumps = 0;
  const auto row1 = csv.substr(csv.find('\n') + 1);
  const auto row2 = row1.substr(row1.find('\n') + 1);
  ASSERT_EQ(
      std::sscanf(row1.c_str(), "%lf,%lf,%lf,%lf,%lf", &ratio, &phase, &in_phase, &rise, &pumps),
      5);
  ASSERT_EQ(
      std::sscanf(row2.c_str(), "%lf,%lf,%lf,%lf,%lf", &ratio, &phase, &opposed, &rise, &pumps), 5);
  // Section 4.3.4: stages in phase at one frequency hardly pass gas between
  // them; 180 degrees apart they do, yet never beyond Table 5-2's 3.8 (Eq. 4-5).
  EXPECT_LT(in_phase, opposed);
  EXPECT_LT(opposed, 3.80229);
  // The map drawn beside its CSV: one curve per frequency ratio, the ratio against
  // the phase (columns 2 and 3), the other ratios' rows left undefined.
  const std::string script = slurp(dir_ / "map.gp");
  EXPECT_NE(script.find("\"map.csv\" using 2:(abs($1 - 1) <= 1e-12 * 1 ? $3 : 1/0)"),
            std::string::npos)
      << script;
  EXPECT_NE(script.find("title \"f2/f1 = 1\""), std::string::npos) << script;
  EXPECT_EQ(run("phase-map -o m.csv").exit_code, 2);  // the built-in device has one stage
}

TEST_F(CliTest, MissingGnuplotWarnsAndStillWritesResults) {
  const CliRun r = run("--version >/dev/null; PATH=/nonexistent '" MICROCOMP_EXE
                       "' extract -o out -q --no-navier-stokes");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: gnuplot not found"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out/parameters.json"));
  EXPECT_TRUE(fs::exists(dir_ / "out/performance_curve.gp"));  // the script, to plot later
  EXPECT_FALSE(fs::exists(dir_ / "out/performance_curve.png"));
}

TEST_F(CliTest, ExtractTwoStageDevice) {
  const CliRun r =
      run("extract '" MICROCOMP_SOURCE_DIR
          "/validation/devices/le-two-stage.yaml' -o out -q --no-plots --no-navier-stokes");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(slurp(dir_ / "out/parameters.json"));
  // Table 5-2: 3.8 for two fabricated stages, printed to one decimal: half a unit.
  EXPECT_NEAR(doc["parameters"]["total.theoretical_pressure_ratio"]["value"].get<double>(), 3.8,
              0.05);
}

TEST_F(CliTest, VersionAndHelp) {
  EXPECT_EQ(run("--version").exit_code, 0);
  const CliRun h = run("help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("extract"), std::string::npos);
  EXPECT_EQ(run("no-such-command").exit_code, 2);
}

TEST_F(CliTest, UnknownKey) {
  const auto at = write_device("      thickness: 0.21 mm   # Table 3-2, T_d",
                               "      thikness: 0.21 mm", "thikness");
  expect_input_error(run("extract dev.yaml -o out"), at, "diaphragm.layers[0].thikness");
}

// Two problems in two blocks: two lines, each the one-line form with its location.
TEST_F(CliTest, EveryProblemOfTheFileOnItsOwnLine) {
  const std::string text = microcomp::test::mutate(
      microcomp::test::mutate(microcomp::test::single_stage_text(), "plate_thickness: 100 um",
                              "plate_thickness: 100 kg"),
      "  viscosity: 1.983e-5 Pa s", "");
  std::ofstream(dir_ / "dev.yaml") << text;
  const auto r = run("extract dev.yaml -o out");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::string first =
      "microcomp: error: " + microcomp::test::location_of(text, "100 kg", "dev.yaml") +
      ": valves[0].plate_thickness: ";
  const std::string second =
      "microcomp: error: " + microcomp::test::location_of(text, "name: air", "dev.yaml") +
      ": gas.viscosity: missing required key\n";
  EXPECT_EQ(r.err.rfind(first, 0), 0u) << r.err;
  EXPECT_NE(r.err.find("\n" + second), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// A valve mesh whose structural model exceeds the solve budget is refused after
// meshing (about a second), before the factorisation that would take minutes.
// The count of unknowns is the plate's: 3 per vertex (DKT) and 2 per vertex and
// edge midpoint (LST), with about V + T edges.
TEST_F(CliTest, StructureOverItsBudgetIsRefusedWithItsCost) {
  const std::string text =
      microcomp::test::mutate(microcomp::test::mutate(microcomp::test::single_stage_text(),
                                                      "    model: solid ", "    model: plate "),
                              "      arms: 3  ", "      mesh_size: 10 um\n      arms: 3  ");
  std::ofstream(dir_ / "dev.yaml") << text;
  const auto r = run("extract dev.yaml -o out -q --no-plots");
  expect_input_error(r, microcomp::test::location_of(text, "10 um\n      arms", "dev.yaml"),
                     "valves[0].tether.mesh_size");
  EXPECT_NE(r.err.find("unknowns, more than the budget of 6e+05"), std::string::npos) << r.err;
}

TEST_F(CliTest, MissingRequiredKey) {
  const auto at = write_device("  viscosity: 1.983e-5 Pa s", "", "name: air");
  expect_input_error(run("extract dev.yaml -o out"), at, "gas.viscosity");
}

TEST_F(CliTest, NegativeThickness) {
  const auto at = write_device("thickness: 0.21 mm", "thickness: -0.2 mm", "-0.2 mm");
  expect_input_error(run("extract dev.yaml -o out"), at, "diaphragm.layers[0].thickness");
}

TEST_F(CliTest, WrongDimension) {
  const auto at = write_device("thickness: 0.21 mm", "thickness: 0.2 kg", "0.2 kg");
  expect_input_error(run("extract dev.yaml -o out"), at, "diaphragm.layers[0].thickness");
}

TEST_F(CliTest, PiezoLargerThanPlate) {
  const auto at = write_device("radius: 7.5 mm", "radius: 12 mm", "12 mm");
  expect_input_error(run("extract dev.yaml -o out"), at, "diaphragm.layers[1].radius");
}

TEST_F(CliTest, YamlSyntaxError) {
  write_device("  edge: clamped", "  edge: [clamped", "edge");
  expect_input_error(run("extract dev.yaml -o out"), "dev.yaml:", "YAML syntax error");
}

TEST_F(CliTest, MissingFile) {
  expect_input_error(run("extract nothere.yaml -o out"), "nothere.yaml", "no such file");
}

namespace {

/// The built-in device with the piezo layer removed: a clamped brass disc.
std::string passive_plate_text() {
  return microcomp::test::mutate(microcomp::test::single_stage_text(),
                                 "    - name: piezo\n"
                                 "      material: PZT-5A     # Table 3-2: E = 63 GPa, d31 = "
                                 "175e-12 C/N; Appendix A: nu = 0.3\n"
                                 "      thickness: 0.21 mm   # Table 3-2, T_p\n"
                                 "      radius: 7.5 mm       # Table 3-2, R_i\n"
                                 "      piezo: true\n",
                                 "");
}

}  // namespace

// A passive plate (no piezo layer) runs for statics and modes when the lumped
// stage, which needs a drive, is skipped by its flag: a clamped isotropic disc
// against its closed forms, w0 = p R^4 / (64 D) and f1 = 10.2158 / (2 pi R^2)
// sqrt(D / (rho t)) (lambda^2 of the clamped circular plate, to its 4 decimals).
// Tolerances: w0 to the O(h^4) error of 16 Hermite elements, (1/16)^4 = 1.5e-5;
// f1 to the FE's rotary inertia, which classical plate theory leaves out and which
// lowers f1 by about (lambda^2 / 24) (t/R)^2 = 1.9e-4 (measured 1.25e-4).
TEST_F(CliTest, APassivePlateRunsStaticsAndModesWithTheLumpedStageSkipped) {
  std::ofstream(dir_ / "dev.yaml") << passive_plate_text();
  const CliRun refused = run("extract dev.yaml -o out -q --no-plots");
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("diaphragm.layers at dev.yaml:"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--skip lumped"), std::string::npos) << refused.err;

  const CliRun r =
      run("extract dev.yaml -o out -q --no-plots --skip lumped --skip navier-stokes "
          "--skip valve-fluid-structure");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(slurp(dir_ / "out/parameters.json"));
  const auto& p = doc["parameters"];
  const double E = 110e9, nu = 0.27, rho = 8500.0, t = 0.21e-3, R = 10e-3;  // brass, Table 3-2
  const double D = E * t * t * t / (12.0 * (1.0 - nu * nu));
  EXPECT_NEAR(std::abs(p["diaphragm.center_deflection_per_pascal"]["value"].get<double>()) /
                  (R * R * R * R / (64.0 * D)),
              1.0, 1.5e-5);
  const double f1 = 10.2158 / (2.0 * std::numbers::pi * R * R) * std::sqrt(D / (rho * t));
  EXPECT_NEAR(p["diaphragm.f1"]["value"].get<double>() / f1, 1.0, 3e-4);
  EXPECT_EQ(p["diaphragm.stroke_volume_per_volt"]["value"].get<double>(), 0.0);
  EXPECT_FALSE(p.contains("performance.max_pressure_rise"));
  EXPECT_FALSE(p.contains("diaphragm.clamped_capacitance"));
}

// initial_gap 0 leaves the fluid-structure stage no film: an input error naming
// the field and the flag, never a stage silently left out; with the flag, the
// valve's zeta and film load come from the device file.
TEST_F(CliTest, AZeroInitialGapNeedsTheFluidStructureStageSkippedByItsFlag) {
  const std::string at =
      write_device("    initial_gap: 10 um ", "    initial_gap: 0 um ", "initial_gap: 0 um");
  const CliRun refused = run("extract dev.yaml -o out -q --no-plots");
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("valves[0].initial_gap at " + at.substr(0, at.rfind(':'))),
            std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("--skip valve-fluid-structure"), std::string::npos) << refused.err;
  const CliRun r =
      run("extract dev.yaml -o out -q --no-plots --skip valve-fluid-structure --skip lumped");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(slurp(dir_ / "out/parameters.json"));
  EXPECT_TRUE(doc["parameters"].contains("valve.stiffness"));
  EXPECT_FALSE(doc["parameters"].contains("valve.damping_ratio"));
}

// The device's frequency_sweep sets extract's survey: three points evenly over
// 5..7 kHz plus the 5.8 kHz drive, no refinement; bounds out of order are an
// input error naming the field.
TEST_F(CliTest, FrequencySweepOfTheDeviceSetsTheSurvey) {
  std::ofstream(dir_ / "sweep.yaml")
      << microcomp::test::single_stage_text()
      << "\nfrequency_sweep: {from: 5 kHz, to: 7 kHz, points: 3, refine_rounds: 0}\n";
  const CliRun r =
      run("extract sweep.yaml -o out -q --no-plots --skip navier-stokes "
          "--skip valve-fluid-structure");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream csv(slurp(dir_ / "out/frequency_sweep.csv"));
  std::string line;
  std::getline(csv, line);  // header
  std::vector<double> frequencies;
  while (std::getline(csv, line)) frequencies.push_back(std::stod(line));
  EXPECT_EQ(frequencies, (std::vector<double>{5000.0, 5800.0, 6000.0, 7000.0}));
  std::ofstream(dir_ / "bad.yaml")
      << microcomp::test::single_stage_text() << "\nfrequency_sweep: {from: 7 kHz, to: 5 kHz}\n";
  const CliRun bad = run("extract bad.yaml -o bad -q");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("frequency_sweep.to"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}
