// microcomp design: the stage count written into a device, design files read
// with every problem located, and the search end to end on a fast device: a
// target it meets (the best design rerun by extract gives the same ratio) and
// the 4:1 it cannot (the limits checked against extract's own diaphragm report).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_fixture.hpp"
#include "device_text.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/design.hpp"
#include "microcomp/pipeline/device.hpp"

namespace fs = std::filesystem;
namespace mp = microcomp::pipeline;
using microcomp::test::CliRun;
using microcomp::test::CliTest;
using microcomp::test::fast_device_text;
using microcomp::test::single_stage_text;
using microcomp::test::slurp;

namespace {

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

std::string design_head(const std::string& target) {
  return "design: 1\nname: d\ndevice: dev.yaml\nskip: [navier-stokes, valve-fluid-structure]\n"
         "target: " +
         target +
         "\nvary:\n  - path: stages[*].drive.frequency\n    range: {from: 3 kHz, to: 9 kHz}\n";
}

}  // namespace

// Extra stages copy the last without its inlet valve and are named in order;
// interconnects follow the gaps; the result is a device the reader accepts.
TEST(DesignStages, StageCountWrittenIntoTheDevice) {
  const fs::path dir = fs::path(MICROCOMP_SOURCE_DIR) / "validation/devices";
  const std::string three = mp::with_stage_count(single_stage_text(), 3);
  const YAML::Node y = YAML::Load(three);
  ASSERT_EQ(y["stages"].size(), 3u);
  EXPECT_EQ(y["stages"][2]["name"].as<std::string>(), "stage3");
  EXPECT_TRUE(y["stages"][0]["inlet_valve"]);
  EXPECT_FALSE(y["stages"][1]["inlet_valve"]);
  EXPECT_EQ(mp::parse_device(three, "three.yaml", dir).stages.size(), 3u);

  const std::string two_stage = slurp(dir / "le-two-stage.yaml");
  const YAML::Node four = YAML::Load(mp::with_stage_count(two_stage, 4));
  EXPECT_EQ(four["interconnects"].size(), 3u);
  EXPECT_EQ(four["stages"][3]["drive"]["frequency"].Scalar(), "5.26 kHz");
  const YAML::Node one = YAML::Load(mp::with_stage_count(two_stage, 1));
  EXPECT_EQ(one["stages"].size(), 1u);
  EXPECT_FALSE(one["interconnects"]);
}

// A design input may address a stage that only the larger stage counts have: the
// path is checked against the base device at the largest count, the input sets that
// stage where it exists and changes nothing where it does not; beyond the largest
// count it is an error naming the path.
TEST(DesignStages, InputsMayAddressTheStagesOfTheLargerCounts) {
  const fs::path dir = fs::temp_directory_path() / "microcomp_design_stage_inputs";
  fs::create_directories(dir);
  std::ofstream(dir / "dev.yaml") << fast_device_text();
  const std::string vary =
      "vary:\n  - path: stages[0].drive.frequency\n    range: {from: 3 kHz, to: 9 kHz}\n"
      "  - path: stages[2].drive.phase\n    range: {from: 0 deg, to: 180 deg}\n";
  const std::string head = "design: 1\ndevice: dev.yaml\ntarget: {pressure_ratio: 1.5}\n";
  const mp::Design d = mp::parse_design(head + "stages: [1, 3]\n" + vary, "d.yaml", dir);
  ASSERT_EQ(d.space.inputs.size(), 2u);
  const std::vector<double> si = {7000.0, 2.0};  // 7 kHz, 2 rad
  const YAML::Node one = YAML::Load(mp::candidate_device(d, 1, si));
  ASSERT_EQ(one["stages"].size(), 1u);
  EXPECT_EQ(one["stages"][0]["drive"]["frequency"].Scalar(), "7 kHz");
  const YAML::Node base_one = YAML::Load(fast_device_text());
  EXPECT_EQ(one["stages"][0]["drive"]["phase"].Scalar(),
            base_one["stages"][0]["drive"]["phase"].Scalar());
  const YAML::Node three = YAML::Load(mp::candidate_device(d, 3, si));
  ASSERT_EQ(three["stages"].size(), 3u);
  EXPECT_EQ(three["stages"][0]["drive"]["frequency"].Scalar(), "7 kHz");
  EXPECT_EQ(three["stages"][2]["drive"]["phase"].Scalar(),
            fmt::format("{:.15g} deg", 2.0 * 180.0 / std::acos(-1.0)));
  EXPECT_EQ(three["stages"][1]["drive"]["phase"].Scalar(),
            base_one["stages"][0]["drive"]["phase"].Scalar());  // a copy of the last
  try {
    mp::parse_design(head + "stages: [1, 2]\n" + vary, "d.yaml", dir);
    FAIL() << "stages[2] does not exist with at most two stages";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "vary[1].path");
  }
}

// A design file's problems, all at once, each with its field and line.
TEST(DesignFiles, ProblemsAreLocatedAndReportedTogether) {
  const fs::path dir = fs::temp_directory_path() / "microcomp_design_files";
  fs::create_directories(dir);
  std::ofstream(dir / "dev.yaml") << fast_device_text();
  const std::string text =
      "design: 1\ndevice: dev.yaml\ntarget: {pressure_ratio: 0.8}\n"
      "stages: [1, 40]\nvary:\n  - path: stages[*].drive.frequency\n"
      "    values: [3 kHz]\nsearch: {starts: 2, evaluatons: 3}\n";
  try {
    mp::parse_design(text, "d.yaml", dir);
    FAIL() << "expected InputErrors";
  } catch (const microcomp::InputErrors& many) {
    std::vector<std::string> fields;
    for (const auto& p : many.problems()) fields.push_back(p.field());
    EXPECT_EQ(fields, (std::vector<std::string>{"vary[0]", "target.pressure_ratio", "stages[1]",
                                                "search.evaluatons"}));
    EXPECT_NE(std::string(many.problems()[3].what()).find("did you mean 'evaluations'?"),
              std::string::npos)
        << many.problems()[3].what();
    EXPECT_EQ(many.problems()[1].location(), microcomp::test::location_of(text, "0.8", "d.yaml"));
  }
  fs::remove_all(dir);
}

// A target the device meets: feasible, and the best design's zero-flow ratio is
// what extract's own maximum-pressure search gives for best_device.yaml (the
// same model by another path: to the search's 1 Pa tolerance on the rise).
TEST_F(CliTest, DesignFindsAFeasibleDesignThatExtractConfirms) {
  std::ofstream(dir_ / "dev.yaml") << fast_device_text();
  std::ofstream(dir_ / "f.yaml") << design_head("{pressure_ratio: 1.04}")
                                 << "search: {starts: 2, evaluations: 8}\n";
  const CliRun r = run("design f.yaml -o out --threads 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = read_json(dir_ / "out/design.json");
  ASSERT_TRUE(j["feasible"].get<bool>()) << r.out;
  const double ratio = j["best"]["pressure_ratio"].get<double>();
  EXPECT_GE(ratio, 1.04);
  EXPECT_NE(r.out.find("feasible: 1 stage"), std::string::npos) << r.out;

  // Rerun alone: the device file the design wrote, through extract.
  fs::copy_file(dir_ / "out/best_device.yaml", dir_ / "best.yaml");
  const CliRun e = run("extract best.yaml -o ex -q --skip navier-stokes valve-fluid-structure");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const nlohmann::json p = read_json(dir_ / "ex/parameters.json")["parameters"];
  const double extract_ratio = p["performance.max_pressure_ratio"]["value"].get<double>();
  EXPECT_NEAR(ratio, extract_ratio, 2.0 / 101325.0);
  std::printf("design best ratio %.6f, extract on best_device.yaml %.6f\n", ratio, extract_ratio);
}

// A design whose input addresses the second stage runs at both stage counts: the
// one-stage candidates without it, the two-stage ones with it, from a start whose
// phase is the copy's 0 deg clamped into the range (90 deg).
TEST_F(CliTest, DesignWithAnInputOfALaterStageSearchesEveryCount) {
  std::ofstream(dir_ / "dev.yaml") << fast_device_text();
  std::ofstream(dir_ / "p.yaml") << design_head("{pressure_ratio: 1.04}")
                                 << "  - path: stages[1].drive.phase\n"
                                    "    range: {from: 90 deg, to: 180 deg}\n"
                                    "stages: [1, 2]\nsearch: {starts: 2, evaluations: 2}\n";
  const CliRun r = run("design p.yaml -o out --threads 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = slurp(dir_ / "out/design_evaluations.csv");
  // Columns: stages, start, f [Hz], phase [rad], ratio, flow, margin, ok, error.
  EXPECT_NE(csv.find("stages[1].drive.phase [rad]"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,0,5800,1.570796327,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n2,0,5800,1.570796327,"), std::string::npos) << csv;  // 90 deg
  std::istringstream rows(csv);
  std::string row;
  std::getline(rows, row);                                                   // the header
  while (std::getline(rows, row)) EXPECT_TRUE(row.ends_with(",1,")) << row;  // ok, no error
}

// 4:1 on one stage is out of reach: the answer names the binding limit and what
// it would take; the blocking pressure is C_E U_a / C_P of the lumped model's
// diaphragm modes, which extract reports from the diaphragm stage (modal stroke
// per volt and per pascal, 30 V drive): the two agree to round-off.
TEST_F(CliTest, DesignOutOfReachNamesTheActiveConstraint) {
  std::ofstream(dir_ / "dev.yaml") << fast_device_text();
  std::ofstream(dir_ / "jt.yaml") << design_head("{pressure_ratio: 4}")
                                  << "search: {starts: 1, evaluations: 3}\n";
  const CliRun r = run("design jt.yaml -o out --threads 1 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = read_json(dir_ / "out/design.json");
  EXPECT_FALSE(j["feasible"].get<bool>());
  EXPECT_NE(r.out.find("out of reach"), std::string::npos) << r.out;
  const std::string active = j["active_limit"].get<std::string>();
  EXPECT_NE(active.find("blocking pressure"), std::string::npos) << active;
  // Stages in series at the per-stage ratio reached: ceil(ln 4 / ln r).
  const double ratio = j["best"]["pressure_ratio"].get<double>();
  const int needed = static_cast<int>(std::ceil(std::log(4.0) / std::log(ratio)));
  EXPECT_NE(j["what_it_would_take"][0].get<std::string>().find(std::to_string(needed) + " stages"),
            std::string::npos)
      << j["what_it_would_take"][0];

  const CliRun e =
      run("extract dev.yaml -o ex -q --skip navier-stokes valve-fluid-structure lumped");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const nlohmann::json p = read_json(dir_ / "ex/parameters.json")["parameters"];
  const double per_volt = p["diaphragm.modal_stroke_volume_per_volt"]["value"].get<double>();
  const double per_pascal = p["diaphragm.modal_stroke_volume_per_pascal"]["value"].get<double>();
  const double blocking = j["limits"]["blocking_pressure"][0].get<double>();
  EXPECT_NEAR(blocking / (per_volt * 30.0 / std::abs(per_pascal)), 1.0, 1e-9);
  std::printf("4:1 on one stage: best ratio %.4f, blocking pressure %.1f Pa, %d stages needed\n",
              ratio, blocking, needed);
}
