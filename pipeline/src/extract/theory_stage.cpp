#include "theory_stage.hpp"

#include <fmt/format.h>

#include "microcomp/core/errors.hpp"
#include "microcomp/lumped/theory.hpp"

namespace microcomp::pipeline {
namespace {

lumped::ChamberVolumes chamber_of(const Device& device, std::size_t j) {
  const Stage& s = device.stages[j];
  if (!s.stroke_volume)
    throw InputError(fmt::format("stages[{}].stroke_volume", j),
                     "not given; give it (e.g. '4.8e-9 m^3') until the diaphragm model derives it",
                     device.location_of(fmt::format("stages[{}].dead_volume", j)));
  return {*s.stroke_volume, s.dead_volume};
}

}  // namespace

void extract_theoretical_ratios(const Device& device, ExtractOutput& out) {
  const double n = device.gas.polytropic_index;
  std::vector<lumped::ChamberVolumes> chambers;
  std::vector<double> interconnect_volumes;
  for (std::size_t j = 0; j < device.stages.size(); ++j) chambers.push_back(chamber_of(device, j));
  for (const Interconnect& ic : device.interconnects)
    interconnect_volumes.push_back(ic.config == InterconnectConfig::B ? ic.volume : 0.0);

  const std::vector<double> factors =
      lumped::stage_pressure_ratios_with_interconnects(chambers, interconnect_volumes, n);
  const std::string model =
      "zero flow, zero leak: polytropic compression of the trapped gas, ((Vs+Vd)/Vd)^n "
      "(Eq. 4-1); a config-B plenum counts as dead volume of the stage before it (Eq. 4-24, "
      "corrected with ^n)";

  Table table{"theoretical_ratio.csv",
              {"stage", "stroke_volume [m^3]", "dead_volume [m^3]", "interconnect_volume [m^3]",
               "volume_ratio [-]", "stage_pressure_ratio [-]", "cumulative_pressure_ratio [-]"},
              {}};
  double cumulative = 1.0;
  for (std::size_t j = 0; j < chambers.size(); ++j) {
    const double v_i = j < interconnect_volumes.size() ? interconnect_volumes[j] : 0.0;
    cumulative *= factors[j];
    const std::string prefix = fmt::format("stage{}.", j + 1);
    nlohmann::ordered_json settings = {{"stage", device.stages[j].name},
                                       {"stroke_volume", chambers[j].stroke_volume},
                                       {"dead_volume", chambers[j].dead_volume},
                                       {"interconnect_volume_after", v_i},
                                       {"polytropic_index", n}};
    out.parameters.add(prefix + "volume_ratio", {lumped::volume_ratio(chambers[j]), "-",
                                                 "Vs/(Vs+Vd) (Eq. 4-6)", std::nullopt, settings});
    out.parameters.add(prefix + "theoretical_pressure_ratio",
                       {factors[j], "-", model, std::nullopt, settings});
    table.rows.push_back({double(j + 1), chambers[j].stroke_volume, chambers[j].dead_volume, v_i,
                          lumped::volume_ratio(chambers[j]), factors[j], cumulative});
  }
  out.parameters.add("total.theoretical_pressure_ratio",
                     {cumulative,
                      "-",
                      "product of the stage ratios (Eq. 4-5) " + model,
                      std::nullopt,
                      {{"stages", chambers.size()}, {"polytropic_index", n}}});
  out.tables.push_back(std::move(table));

  // Figure 4-3: what N identical copies of stage 1 would reach.
  Table vs_stages{
      "theoretical_ratio_vs_stages.csv", {"stages [-]", "theoretical_pressure_ratio [-]"}, {}};
  for (int m = 1; m <= 10; ++m)
    vs_stages.rows.push_back(
        {double(m), lumped::total_pressure_ratio(
                        std::vector<lumped::ChamberVolumes>(std::size_t(m), chambers[0]), n)});
  out.tables.push_back(std::move(vs_stages));
  out.plots.push_back({"theoretical_ratio_vs_stages",
                       "theoretical_ratio_vs_stages.csv",
                       "Zero-flow pressure ratio of N copies of stage 1 (Eq. 4-5, Figure 4-3)",
                       "number of stages",
                       "pressure ratio P_out/P_in",
                       {{"theoretical", 1, 2, "linespoints"}},
                       /*log_x=*/false,
                       /*log_y=*/true});
}

}  // namespace microcomp::pipeline
