// `microcomp validate` end to end: every judged case passes and the reports have
// the documented fields. Slow: it regenerates the whole Table 3-7 by Navier-Stokes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

using microcomp::test::CliRun;
using microcomp::test::CliTest;
using microcomp::test::slurp;
namespace fs = std::filesystem;

TEST_F(CliTest, ValidateWritesReportsAndPasses) {
  const CliRun r = run("validate -o report -q");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  const auto doc = nlohmann::json::parse(slurp(dir_ / "report/validation.json"));
  EXPECT_GE(doc["cases"].size(), 12u);
  EXPECT_TRUE(fs::exists(dir_ / "report/validation.md"));
}
