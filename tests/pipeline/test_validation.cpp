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

// The headline counts judged and reported cases apart; a reported case says how far
// it is from its source (relative, or absolute against a zero reference) and why it
// is not judged.
TEST(ValidationReport, HeadlineSeparatesJudgedFromReportedAndSaysHowFar) {
  const std::vector<mp::ValidationCase> cases = {
      mp::compare("a", "Table 1", 2.0, 2.001, "-", mp::Tolerance::relative(0.01)),
      mp::compare("b", "Table 1", 2.0, 3.0, "-", mp::Tolerance::relative(0.01)),
      mp::report_only("m", "Section 6.2 (measured)", 4000.0, 1000.0, "Pa", "no leak model"),
      mp::report_only("z", "Figure 6-3", 0.0, 12.5, "Pa", "")};
  const mp::ValidationSummary s = mp::summarize(cases);
  EXPECT_EQ(s.judged, 2);
  EXPECT_EQ(s.passed, 1);
  EXPECT_EQ(s.failed, 1);
  EXPECT_EQ(s.reported, 2);
  const std::string h = mp::headline(s);
  EXPECT_NE(h.find("judged 2: 1 passed, 1 failed; reported, not judged: 2"), std::string::npos)
      << h;
  EXPECT_EQ(mp::reported_line(cases[2]),
            "m: 1000 Pa vs 4000 Pa (Section 6.2 (measured)), -75.0 %; not judged: no leak model");
  EXPECT_EQ(mp::reported_line(cases[3]),
            "z: 12.5 Pa vs 0 Pa (Figure 6-3), +12.5 Pa from a reference of 0; not judged: no "
            "reason given");
}
