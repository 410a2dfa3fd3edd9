// The chain from the command line: a new design with a planform valve and no
// lumped block runs end to end; a device missing lumped inputs gets one error
// naming them all before any solver runs; a failing lumped stage keeps what was
// computed before it, committed and marked incomplete.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_fixture.hpp"
#include "device_text.hpp"

namespace fs = std::filesystem;
using microcomp::test::CliRun;
using microcomp::test::CliTest;
using microcomp::test::mutate;
using microcomp::test::single_stage_text;
using microcomp::test::slurp;

TEST_F(CliTest, PlanformValveWithoutLumpedBlockRunsEndToEnd) {
  const CliRun r = run("extract '" MICROCOMP_SOURCE_DIR
                       "/validation/devices/planform-no-lumped.yaml' -o out -q --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(slurp(dir_ / "out/parameters.json"));
  EXPECT_TRUE(doc["status"]["complete"].get<bool>());
  EXPECT_TRUE(doc["parameters"].contains("performance.max_pressure_rise"));
  // Nothing came from a lumped block (there is none): device values are the drive
  // phase, the valves' bonded gap and the piezo material's loss tangent only.
  for (const auto& in : doc["lumped_inputs"]) {
    const std::string q = in["quantity"];
    EXPECT_FALSE(in["source"].get<std::string>().starts_with("device: ") && q != "phase" &&
                 q != "rest_gap" && q != "dielectric_loss_tangent")
        << in;
  }
  // simulate takes the same device, which gives no stroke_volume.
  const CliRun sim = run("simulate '" MICROCOMP_SOURCE_DIR
                         "/validation/devices/planform-no-lumped.yaml' -q --cycles 1 "
                         "--samples 20 --trace t.csv");
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
}

// A valve without a planform and without stiffness, effective_mass and
// damping_ratio: one line names all three with their locations, exit 2, and
// nothing was computed (no warnings of the solvers, no folder).
TEST_F(CliTest, MissingLumpedInputsAreNamedTogetherBeforeAnySolver) {
  std::string text = single_stage_text();
  const auto a = text.find("    tether:");
  const auto b = text.find("    lumped:");
  text.erase(a, b - a);
  for (const char* line : {"      stiffness: 473 N/m", "      effective_mass: 7.49e-7 kg",
                           "      damping_ratio: 0.095 "})
    text = mutate(text, line, "      # removed");
  std::ofstream(dir_ / "dev.yaml") << text;
  const std::string where = microcomp::test::location_of(text, "0.8 mm", "dev.yaml");
  const CliRun r = run("extract dev.yaml -o out");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const char* field : {"valves[0].lumped.stiffness", "valves[0].lumped.effective_mass",
                            "valves[0].lumped.damping_ratio"})
    EXPECT_NE(r.err.find(std::string(field) + " at " + where), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3 input(s)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// A valve of 1e-14 kg without damping: its natural frequency (~35 MHz) exhausts
// the integrator's step budget in the lumped stage. Everything before it is kept.
TEST_F(CliTest, FailedLumpedStageKeepsEarlierResultsAndSaysIncomplete) {
  std::string text = mutate(single_stage_text(), "      stiffness: 473 N/m",
                            "      use: [effective_mass, damping_ratio]\n      stiffness: 473 N/m");
  text = mutate(text, "effective_mass: 7.49e-7 kg", "effective_mass: 1e-14 kg");
  text = mutate(text, "damping_ratio: 0.095 ", "damping_ratio: 0.0 ");
  std::ofstream(dir_ / "dev.yaml") << text;
  const CliRun r = run("extract dev.yaml -o out -q --no-plots --no-navier-stokes");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("lumped performance"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("INCOMPLETE"), std::string::npos) << r.out;
  const auto doc = nlohmann::json::parse(slurp(dir_ / "out/parameters.json"));
  EXPECT_FALSE(doc["status"]["complete"].get<bool>());
  EXPECT_EQ(doc["status"]["failed_stage"], "lumped performance");
  for (const char* earlier : {"diaphragm.stroke_volume_per_volt", "valve.stiffness",
                              "valve.damping_ratio", "total.theoretical_pressure_ratio"})
    EXPECT_TRUE(doc["parameters"].contains(earlier)) << earlier;
  EXPECT_TRUE(fs::exists(dir_ / "out/valve_plate.vtu"));
  EXPECT_TRUE(fs::exists(dir_ / "out/manifest.json"));
  // The inputs it ran on are recorded: the pinned mass with its line in the file
  // and the derived mass beside it; the stiffness, not pinned, derived (the built-in
  // valve runs on the solid model).
  const std::string mass_at = microcomp::test::location_of(text, "1e-14 kg", "dev.yaml");
  bool mass_seen = false, stiffness_seen = false;
  for (const auto& in : doc["lumped_inputs"]) {
    if (in["component"].get<std::string>().rfind("valve 1", 0) != 0) continue;
    if (in["quantity"] == "effective_mass") {
      mass_seen = true;
      EXPECT_EQ(in["source"], "device: " + mass_at);
      EXPECT_NE(in["reason"].get<std::string>().find("derived: "), std::string::npos) << in;
      EXPECT_EQ(in["value"].get<double>(), 1e-14);
    }
    if (in["quantity"] == "stiffness") {
      stiffness_seen = true;
      EXPECT_EQ(in["source"], "derived: valve.stiffness (solid model)");
      EXPECT_EQ(in["value"].get<double>(),
                doc["parameters"]["valve.stiffness"]["value"].get<double>());
    }
  }
  EXPECT_TRUE(mass_seen && stiffness_seen);
}
