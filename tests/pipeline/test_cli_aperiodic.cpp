// The two-stage device with both stages driven at 4.8 kHz: its valves bounce
// differently each cycle, so no periodic state exists at 1 to 3 drive periods.
// simulate stops once a window of cycles shows that (not at the end of the
// budget) and says why in one line, with the evidence: the scatter of the
// cycle means, no drift, and every node balanced on average.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>

#include "cli_fixture.hpp"
#include "device_text.hpp"

using microcomp::test::CliRun;
using microcomp::test::CliTest;
using microcomp::test::mutate;
using microcomp::test::slurp;

TEST_F(CliTest, EqualFrequencyTwoStageSaysWhyItIsNotPeriodic) {
  const std::string two_stage =
      slurp(std::filesystem::path(MICROCOMP_SOURCE_DIR) / "validation/devices/le-two-stage.yaml");
  std::ofstream(dir_ / "equal.yaml")
      << mutate(two_stage, "frequency: 5.26 kHz", "frequency: 4.8 kHz");
  const CliRun r = run("simulate equal.yaml --no-navier-stokes -q --trace t.csv");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("the response never repeats"), std::string::npos) << r.err;
  std::smatch m;
  // Mass is conserved on average even though no cycle repeats: the window mean
  // of every node's accumulation is below mass_balance_tolerance (1e-3) of its
  // through-flow; the scatter is far above the integration noise (1e-4).
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex(R"(balances on average \(([0-9.e+-]+) )")))
      << r.err;
  EXPECT_LT(std::stod(m[1]), 1e-3);
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex(R"(scatters by ([0-9.e+-]+) )"))) << r.err;
  EXPECT_GT(std::stod(m[1]), 1e-3);
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex(R"(after ([0-9]+) cycles\))"))) << r.err;
  EXPECT_LT(std::stoi(m[1]), 5000) << "stopped before the budget";
  EXPECT_FALSE(std::filesystem::exists(dir_ / "t.csv"));
}
