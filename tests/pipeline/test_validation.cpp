// `microcomp validate` machinery and its foundation cases: the theoretical
// pressure ratios reproduce Tables 4-1/4-2, 4-3 (analytic) and 5-2 to the
// printed digits; the pass rule itself is checked on both sides of the band.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "microcomp/pipeline/validation.hpp"

namespace mp = microcomp::pipeline;

TEST(ValidationCompare, PassRuleOnBothSidesOfTheBand) {
  const auto in = mp::compare("x", "s", 1.44, 1.4449, "-", mp::Tolerance::printed_digits(2));
  const auto out = mp::compare("x", "s", 1.44, 1.4451, "-", mp::Tolerance::printed_digits(2));
  EXPECT_TRUE(in.pass);
  EXPECT_FALSE(out.pass);
  EXPECT_TRUE(mp::compare("r", "s", 100.0, 100.9, "Pa", mp::Tolerance::relative(0.01)).pass);
  EXPECT_FALSE(mp::compare("r", "s", 100.0, 101.1, "Pa", mp::Tolerance::relative(0.01)).pass);
  EXPECT_FALSE(mp::compare("n", "s", 1.0, std::nan(""), "-", mp::Tolerance::absolute(1e9)).pass);
}

TEST(ValidationFoundationCases, TheoreticalRatiosMatchPrintedTables) {
  std::vector<mp::ValidationCase> theory;
  for (const auto& g : mp::validation_groups())
    if (g.name == "theoretical pressure ratios") theory = g.run();
  // Tables 4-1/4-2 (2 rows), 4-3 (4 rows), 5-2 (2 rows): 8 ratios + 4 volume ratios.
  ASSERT_EQ(theory.size(), 12u);
  for (const auto& c : theory) {
    EXPECT_TRUE(c.pass) << c.name << ": reference " << c.reference << ", computed " << c.computed;
  }
}

TEST(ValidationReport, JsonHasTheDocumentedFields) {
  const auto dir = std::filesystem::temp_directory_path() / "microcomp-test-report";
  std::filesystem::create_directories(dir);
  mp::write_validation_report(
      {mp::compare("a", "Table 1", 2.0, 2.001, "-", mp::Tolerance::relative(0.01))}, dir, "0.1.0");
  std::ifstream in(dir / "validation.json");
  const auto doc = nlohmann::json::parse(in);
  const auto& c = doc["cases"][0];
  for (const char* key : {"name", "source", "reference", "computed", "unit", "tolerance", "pass"})
    EXPECT_TRUE(c.contains(key)) << key;
  EXPECT_TRUE(c["pass"].get<bool>());
  EXPECT_TRUE(std::filesystem::exists(dir / "validation.md"));
  std::filesystem::remove_all(dir);
}
