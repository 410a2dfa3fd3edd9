// Results layout: parameters.json has the documented schema and a NaN never
// gets in; progress lines. How results reach the disk is test_output.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/progress.hpp"
#include "microcomp/pipeline/results.hpp"

namespace mp = microcomp::pipeline;

TEST(ParametersJson, DocumentedSchema) {
  mp::ParameterSet set;
  set.add("stage1.theoretical_pressure_ratio",
          {1.95, "-", "Eq. 4-1", std::nullopt, {{"n", 1.401}}});
  set.add("valve.stiffness", {473.0, "N/m", "fit", 4.0, {}});
  const auto doc = set.to_json("dev", "0.1.0");
  EXPECT_EQ(doc["device"], "dev");
  EXPECT_EQ(doc["version"], "0.1.0");
  const auto& p = doc["parameters"]["stage1.theoretical_pressure_ratio"];
  EXPECT_DOUBLE_EQ(p["value"].get<double>(), 1.95);
  EXPECT_EQ(p["unit"], "-");
  EXPECT_EQ(p["model"], "Eq. 4-1");
  EXPECT_TRUE(p["sigma"].is_null());
  EXPECT_DOUBLE_EQ(p["settings"]["n"].get<double>(), 1.401);
  EXPECT_DOUBLE_EQ(doc["parameters"]["valve.stiffness"]["sigma"].get<double>(), 4.0);
}

// A non-finite value, sigma or setting is a failed computation naming the result
// (exit 3), never a null in parameters.json; a duplicate name is a programming error.
TEST(ParametersJson, RejectsNonFiniteNumbersAndDuplicates) {
  mp::ParameterSet set;
  EXPECT_THROW(set.add("x", {std::nan(""), "-", "m", std::nullopt, {}}), microcomp::SolverError);
  EXPECT_THROW(set.add("s", {1.0, "-", "m", std::numeric_limits<double>::infinity(), {}}),
               microcomp::SolverError);
  try {
    set.add("t", {1.0, "-", "m", std::nullopt, {{"mesh", {{"h", std::nan("")}}}}});
    ADD_FAILURE() << "a NaN setting was accepted";
  } catch (const microcomp::SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("result t"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mesh.h"), std::string::npos) << e.what();
  }
  set.add("y", {1.0, "-", "m", std::nullopt, {}});
  EXPECT_THROW(set.add("y", {2.0, "-", "m", std::nullopt, {}}), std::logic_error);
}

// A missing value (NaN) is an empty CSV cell; an infinity is a failed computation.
TEST(ResultTables, NanIsAnEmptyCellAndInfinityAnError) {
  const auto dir = std::filesystem::temp_directory_path() / "microcomp-test-csv-cells";
  std::filesystem::create_directories(dir);
  mp::write_csv({"t.csv", {"a [-]", "b [-]"}, {{1.0, std::nan("")}, {2.0, 3.0}}}, dir / "t.csv");
  std::stringstream text;
  text << std::ifstream(dir / "t.csv").rdbuf();
  EXPECT_EQ(text.str(), "a [-],b [-]\n1,\n2,3\n");
  EXPECT_THROW(mp::write_csv({"u.csv", {"a [-]"}, {{std::numeric_limits<double>::infinity()}}},
                             dir / "u.csv"),
               microcomp::SolverError);
  std::filesystem::remove_all(dir);
}

TEST(ProgressReporter, PrintsStagePointAndEtaWhenEnabledOnly) {
  std::FILE* f = std::tmpfile();
  mp::Progress p(true, f);
  p.begin("curve", 4);
  p.update(1);
  p.end();
  std::rewind(f);
  char buf[512] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  const std::string out(buf, n);
  EXPECT_NE(out.find("[curve] point 1/4"), std::string::npos) << out;
  EXPECT_NE(out.find("ETA"), std::string::npos) << out;
  std::fclose(f);

  std::FILE* g = std::tmpfile();
  mp::Progress quiet(false, g);
  quiet.begin("curve", 4);
  quiet.update(1);
  EXPECT_EQ(std::ftell(g), 0L);
  std::fclose(g);
}
