// `microcomp validate`: every registered case computes a number with the
// project's solvers and compares it with a reference (a published table, a
// closed form) under a stated tolerance. The references come from the CSV files
// in validation/data (compiled in), never from numbers typed into code.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace microcomp::pipeline {

/// How far computed may be from reference.
struct Tolerance {
  enum class Kind { absolute, relative, printed_digits };
  Kind kind = Kind::relative;
  double value = 0.0;  // absolute: in the unit; relative: fraction; printed_digits: decimals

  static Tolerance absolute(double v) { return {Kind::absolute, v}; }
  static Tolerance relative(double v) { return {Kind::relative, v}; }
  /// Half a unit in the last printed digit: "1.44" with 2 decimals -> 0.005.
  static Tolerance printed_digits(int decimals) { return {Kind::printed_digits, double(decimals)}; }

  /// The tolerance as an absolute band around reference.
  double band(double reference) const;
  std::string describe() const;
};

struct ValidationCase {
  std::string name;    // "table_4_1.stages_2.theoretical_ratio"
  std::string source;  // "Table 4-1 / 4-2, Eq. 4-5"
  double reference = 0.0;
  double computed = 0.0;
  std::string unit;            // "-" for dimensionless
  double tolerance = 0.0;      // absolute band, in unit
  std::string tolerance_rule;  // "printed digits (0.005)", "1% relative"
  bool pass = false;
  std::string note;  // why a difference is expected, what is compared
  /// A comparison reported beside a printed or measured value but not judged
  /// (the note says why a difference is expected): no pass/fail, no influence on
  /// the exit code. Made by report_only().
  bool informational = false;
};

/// Builds a case and decides pass: |computed - reference| <= band (and finite).
ValidationCase compare(std::string name, std::string source, double reference, double computed,
                       std::string unit, const Tolerance& tolerance, std::string note = {});

/// A comparison that is reported, not judged (e.g. the model against a
/// measurement it is not expected to match, with the reason in the note).
ValidationCase report_only(std::string name, std::string source, double reference, double computed,
                           std::string unit, std::string note);

/// A group of cases, run together (one topic, one reference table).
struct ValidationGroup {
  std::string name;
  std::function<std::vector<ValidationCase>()> run;
};

/// Every registered group, in a fixed order (theory, diaphragm, lumped, ...).
std::vector<ValidationGroup> validation_groups();

/// How many cases were judged (and of those passed, failed) and how many reported.
struct ValidationSummary {
  int judged = 0;
  int passed = 0;
  int failed = 0;
  int reported = 0;  // informational: compared, not judged
};
ValidationSummary summarize(const std::vector<ValidationCase>& cases);

/// "judged 47: 47 passed, 0 failed; reported, not judged: 32 (their distance from
/// the source below)": the first line of validate and of validation.md.
std::string headline(const ValidationSummary& summary);

/// One line for a reported case: how far it is from its source and why it is not
/// judged ("name: 1.23 kPa vs 4.56 kPa (Section 6.2), -73 %; not judged: <note>").
std::string reported_line(const ValidationCase& reported);

/// Writes validation.md and validation.json ({"cases": [...]}) into folder.
void write_validation_report(const std::vector<ValidationCase>& cases,
                             const std::filesystem::path& folder, const std::string& version);

}  // namespace microcomp::pipeline
