// Theoretical (zero-flow, zero-leak) pressure ratios against the dissertation's
// tables, from validation/data/lumped_pressure_ratio.csv.
#include <fmt/format.h>

#include "../validation_cases.hpp"
#include "microcomp/lumped/theory.hpp"
#include "microcomp/pipeline/csv.hpp"

namespace microcomp::pipeline {
namespace {

/// Appendix B's polytropic index, from the reference data (valve_geometry.csv).
double appendix_b_polytropic_index() {
  return CsvTable::embedded("validation/data/valve_geometry.csv")
      .lookup("quantity", "polytropic_n");
}

std::vector<ValidationCase> theory_cases() {
  const CsvTable t = CsvTable::embedded("validation/data/lumped_pressure_ratio.csv");
  const double n = appendix_b_polytropic_index();
  std::vector<ValidationCase> cases;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string kind = t.text(r, "case");
    const int stages = static_cast<int>(t.number(r, "stages"));
    const lumped::ChamberVolumes chamber{t.number(r, "stroke_volume_m3"),
                                         t.number(r, "dead_volume_m3")};
    const std::vector<lumped::ChamberVolumes> series(static_cast<std::size_t>(stages), chamber);
    const std::string source = t.text(r, "source");
    const auto printed = [&](const char* col) {
      return Tolerance::printed_digits(t.printed_decimals(r, col));
    };

    if (kind == "config_B") {
      const double v_i = t.number(r, "interconnect_volume_m3");
      const double ratio = lumped::total_pressure_ratio_with_interconnects(series, {v_i}, n);
      cases.push_back(compare(
          fmt::format("theory.config_B.interconnect_{:g}m3.pressure_ratio", v_i),
          source + " analytic, Eq. 4-24 (corrected)", t.number(r, "theoretical_ratio"), ratio, "-",
          printed("theoretical_ratio"),
          fmt::format("n = {} on each stage factor; the printed Eq. 4-24 drops the exponent and "
                      "would give {:.3f}",
                      n,
                      (chamber.stroke_volume + chamber.dead_volume + v_i) /
                          (chamber.dead_volume + v_i) *
                          ((chamber.stroke_volume + chamber.dead_volume) / chamber.dead_volume))));
      continue;
    }
    const std::string tag = fmt::format("theory.{}.stages_{}", kind, stages);
    const double ratio = lumped::total_pressure_ratio(series, n);
    cases.push_back(compare(
        tag + ".pressure_ratio", source + ", Eq. 4-1/4-5", t.number(r, "theoretical_ratio"), ratio,
        "-", printed("theoretical_ratio"), fmt::format("((Vs+Vd)/Vd)^n per stage, n = {}", n)));
    if (!t.text(r, "volume_ratio").empty())
      cases.push_back(compare(tag + ".volume_ratio", source + ", Eq. 4-6",
                              t.number(r, "volume_ratio"), lumped::volume_ratio(chamber), "-",
                              printed("volume_ratio"), "Vs/(Vs+Vd)"));
  }
  return cases;
}

}  // namespace

void register_theory_cases(std::vector<ValidationGroup>& groups) {
  groups.push_back({"theoretical pressure ratios", theory_cases});
}

}  // namespace microcomp::pipeline
