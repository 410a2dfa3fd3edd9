#include "microcomp/lumped/theory.hpp"

#include <cmath>
#include <string>

#include "microcomp/core/errors.hpp"

namespace microcomp::lumped {
namespace {

void check_chamber(const ChamberVolumes& c, const std::string& field) {
  MICROCOMP_REQUIRE(std::isfinite(c.stroke_volume) && c.stroke_volume >= 0.0,
                    field + ".stroke_volume",
                    "must be >= 0 m^3, got " + std::to_string(c.stroke_volume));
  MICROCOMP_REQUIRE(std::isfinite(c.dead_volume) && c.dead_volume > 0.0, field + ".dead_volume",
                    "must be > 0 m^3 (a zero dead volume gives an infinite ratio), got " +
                        std::to_string(c.dead_volume));
}

void check_index(double n) {
  MICROCOMP_REQUIRE(std::isfinite(n) && n >= 1.0, "polytropic_index",
                    "must be >= 1, got " + std::to_string(n));
}

}  // namespace

double volume_ratio(const ChamberVolumes& chamber) {
  check_chamber(chamber, "chamber");
  return chamber.stroke_volume / (chamber.stroke_volume + chamber.dead_volume);
}

double stage_pressure_ratio(const ChamberVolumes& chamber, double polytropic_index) {
  check_chamber(chamber, "chamber");
  check_index(polytropic_index);
  // Eq. 4-1: trapped gas goes from V_max = V_s + V_d to V_min = V_d.
  return std::pow((chamber.stroke_volume + chamber.dead_volume) / chamber.dead_volume,
                  polytropic_index);
}

std::vector<double> stage_pressure_ratios_with_interconnects(
    const std::vector<ChamberVolumes>& stages, const std::vector<double>& interconnect_volumes,
    double polytropic_index) {
  MICROCOMP_REQUIRE(!stages.empty(), "stages", "at least one stage is needed");
  MICROCOMP_REQUIRE(
      interconnect_volumes.size() + 1 == stages.size() || interconnect_volumes.empty(),
      "interconnect_volumes",
      "needs one entry per gap between stages (" + std::to_string(stages.size() - 1) + "), got " +
          std::to_string(interconnect_volumes.size()));
  check_index(polytropic_index);
  std::vector<double> ratios;
  ratios.reserve(stages.size());
  for (std::size_t j = 0; j < stages.size(); ++j) {
    const std::string field = "stages[" + std::to_string(j) + "]";
    check_chamber(stages[j], field);
    ChamberVolumes effective = stages[j];
    if (j < interconnect_volumes.size()) {
      const double v_i = interconnect_volumes[j];
      MICROCOMP_REQUIRE(std::isfinite(v_i) && v_i >= 0.0,
                        "interconnect_volumes[" + std::to_string(j) + "]",
                        "must be >= 0 m^3, got " + std::to_string(v_i));
      effective.dead_volume += v_i;  // Eq. 4-24: V_I extends stage j's dead volume
    }
    ratios.push_back(stage_pressure_ratio(effective, polytropic_index));
  }
  return ratios;
}

double total_pressure_ratio_with_interconnects(const std::vector<ChamberVolumes>& stages,
                                               const std::vector<double>& interconnect_volumes,
                                               double polytropic_index) {
  double product = 1.0;  // Eq. 4-5
  for (double r :
       stage_pressure_ratios_with_interconnects(stages, interconnect_volumes, polytropic_index))
    product *= r;
  return product;
}

double total_pressure_ratio(const std::vector<ChamberVolumes>& stages, double polytropic_index) {
  return total_pressure_ratio_with_interconnects(stages, {}, polytropic_index);
}

}  // namespace microcomp::lumped
