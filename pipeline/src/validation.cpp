#include "microcomp/pipeline/validation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "microcomp/pipeline/output.hpp"
#include "validation_cases.hpp"

namespace microcomp::pipeline {

double Tolerance::band(double reference) const {
  switch (kind) {
    case Kind::absolute:
      return value;
    case Kind::relative:
      return value * std::abs(reference);
    case Kind::printed_digits:
      // Half a unit in the last printed place, plus a hair for the binary
      // representation of the printed decimal.
      return 0.5 * std::pow(10.0, -value) * (1.0 + 1e-9);
  }
  return 0.0;
}

std::string Tolerance::describe() const {
  switch (kind) {
    case Kind::absolute:
      return fmt::format("absolute {:g}", value);
    case Kind::relative:
      return fmt::format("{:g}% relative", value * 100.0);
    case Kind::printed_digits:
      return fmt::format("to the printed digits (+-{:g})", 0.5 * std::pow(10.0, -value));
  }
  return "";
}

ValidationCase compare(std::string name, std::string source, double reference, double computed,
                       std::string unit, const Tolerance& tolerance, std::string note) {
  ValidationCase c;
  c.name = std::move(name);
  c.source = std::move(source);
  c.reference = reference;
  c.computed = computed;
  c.unit = std::move(unit);
  c.tolerance = tolerance.band(reference);
  c.tolerance_rule = tolerance.describe();
  c.pass = std::isfinite(computed) && std::abs(computed - reference) <= c.tolerance;
  c.note = std::move(note);
  return c;
}

ValidationCase report_only(std::string name, std::string source, double reference, double computed,
                           std::string unit, std::string note) {
  ValidationCase c = compare(std::move(name), std::move(source), reference, computed,
                             std::move(unit), Tolerance::absolute(0.0), std::move(note));
  c.tolerance = std::nan("");
  c.tolerance_rule = "reported, not judged";
  c.pass = false;
  c.informational = true;
  return c;
}

std::vector<ValidationGroup> validation_groups() {
  std::vector<ValidationGroup> groups;
  register_theory_cases(groups);
  register_diaphragm_cases(groups);
  register_gap_flow_cases(groups);
  register_lumped_cases(groups);
  register_dynamic_cases(groups);
  register_valve_cases(groups);
  return groups;
}

ValidationSummary summarize(const std::vector<ValidationCase>& cases) {
  ValidationSummary s;
  for (const ValidationCase& c : cases) {
    if (c.informational) {
      ++s.reported;
      continue;
    }
    ++s.judged;
    (c.pass ? s.passed : s.failed) += 1;
  }
  return s;
}

std::string headline(const ValidationSummary& s) {
  return fmt::format(
      "judged {}: {} passed, {} failed; reported, not judged: {} (each with its distance from "
      "the source and the reason)",
      s.judged, s.passed, s.failed, s.reported);
}

std::string reported_line(const ValidationCase& c) {
  const std::string unit = c.unit == "-" ? "" : " " + c.unit;
  std::string distance;
  if (!std::isfinite(c.computed))
    distance = "not computed";
  else if (c.reference != 0.0)
    distance = fmt::format("{:+.1f} %", 100.0 * (c.computed / c.reference - 1.0));
  else
    distance = fmt::format("{:+.4g}{} from a reference of 0", c.computed, unit);
  return fmt::format("{}: {:.4g}{} vs {:.4g}{} ({}), {}; not judged: {}", c.name, c.computed, unit,
                     c.reference, unit, c.source, distance,
                     c.note.empty() ? "no reason given" : c.note);
}

void write_validation_report(const std::vector<ValidationCase>& cases,
                             const std::filesystem::path& folder, const std::string& version) {
  nlohmann::ordered_json doc;
  doc["version"] = version;
  doc["cases"] = nlohmann::ordered_json::array();
  doc["comparisons"] = nlohmann::ordered_json::array();
  int passed = 0, judged = 0;
  for (const auto& c : cases) {
    if (c.informational) {
      doc["comparisons"].push_back({{"name", c.name},
                                    {"source", c.source},
                                    {"reference", c.reference},
                                    {"computed", c.computed},
                                    {"unit", c.unit},
                                    {"note", c.note}});
      continue;
    }
    ++judged;
    passed += c.pass ? 1 : 0;
    doc["cases"].push_back(
        {{"name", c.name},
         {"source", c.source},
         {"reference", c.reference},
         {"computed", std::isfinite(c.computed) ? nlohmann::ordered_json(c.computed)
                                                : nlohmann::ordered_json(nullptr)},
         {"unit", c.unit},
         {"tolerance", c.tolerance},
         {"tolerance_rule", c.tolerance_rule},
         {"pass", c.pass},
         {"note", c.note}});
  }
  doc["passed"] = passed;
  doc["failed"] = judged - passed;
  write_file(folder / "validation.json", doc.dump(2) + "\n");

  std::ostringstream md;
  const ValidationSummary summary = summarize(cases);
  md << "# microcomp validation\n\n"
     << fmt::format("microcomp {}: {}.\n\n", version, headline(summary))
     << fmt::format("{} of {} judged cases pass.\n\n", passed, judged)
     << "| case | source | reference | computed | unit | tolerance | result |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& c : cases)
    if (!c.informational)
      md << fmt::format("| {} | {} | {:.6g} | {:.6g} | {} | {} | {} |\n", c.name, c.source,
                        c.reference, c.computed, c.unit, c.tolerance_rule,
                        c.pass ? "pass" : "FAIL");
  md << "\n## Comparisons reported, not judged\n\n"
     << "The model beside a printed or measured value it is not expected to match; the "
        "note says why.\n\n";
  for (const auto& c : cases)
    if (c.informational) md << "- " << reported_line(c) << "\n";
  md << "\n"
     << "| comparison | source | reference | computed | unit |\n|---|---|---|---|---|\n";
  for (const auto& c : cases)
    if (c.informational)
      md << fmt::format("| {} | {} | {:.6g} | {:.6g} | {} |\n", c.name, c.source, c.reference,
                        c.computed, c.unit);
  md << "\n## Notes\n\n";
  for (const auto& c : cases)
    if (!c.note.empty()) md << "- **" << c.name << "**: " << c.note << "\n";
  write_file(folder / "validation.md", md.str());
}

}  // namespace microcomp::pipeline
