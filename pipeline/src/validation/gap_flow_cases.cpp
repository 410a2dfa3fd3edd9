// The radial Reynolds solver against the lubrication closed forms on Table
// 3-6's valve (validation/data/valve_geometry.csv), at Section 3.2.6's 7 kPa.
#include <fmt/format.h>

#include "../validation_cases.hpp"
#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/radial_reynolds.hpp"
#include "microcomp/pipeline/csv.hpp"

namespace microcomp::pipeline {
namespace {

double quantity(const CsvTable& t, const std::string& name) { return t.lookup("quantity", name); }

std::vector<ValidationCase> gap_flow_cases() {
  const CsvTable t = CsvTable::embedded("validation/data/valve_geometry.csv");
  const cfd::RadialGap gap{quantity(t, "inlet_radius_r1"), quantity(t, "plate_radius_r2"),
                           quantity(t, "initial_gap_h")};
  cfd::GasProperties gas;
  gas.viscosity = quantity(t, "air_viscosity");
  gas.density = quantity(t, "air_density");
  gas.ambient_pressure = quantity(t, "atmospheric_pressure");
  const double dp = quantity(t, "transient_fsi_inlet_pressure");

  cfd::RadialReynoldsProblem problem{
      gap.inner_radius,          gap.outer_radius,     [h = gap.gap_height](double) { return h; },
      gas.ambient_pressure + dp, gas.ambient_pressure, 0.0};
  const auto s = cfd::solve_radial_reynolds(problem, gas, {});
  const std::string where =
      fmt::format("r1 = {:g} mm, r2 = {:g} mm, h = {:g} um, dp = {:g} kPa (Table 3-6, Sec. 3.2.6)",
                  gap.inner_radius * 1e3, gap.outer_radius * 1e3, gap.gap_height * 1e6, dp / 1e3);
  // The finite-volume flux integrates the log profile exactly: 1e-8 is round-off headroom.
  return {compare("gap_flow.reynolds_fv.fixed_plate_flow", "Eq. 3-21 closed form",
                  cfd::lubrication_flow(gap, gas, dp), s.inlet_volume_flow, "m^3/s",
                  Tolerance::relative(1e-8), "finite-volume radial Reynolds, 200 cells; " + where),
          compare("gap_flow.reynolds_fv.plate_load", "Eq. 3-19 closed form",
                  cfd::lubrication_load(gap, dp), s.load, "N", Tolerance::relative(1e-8),
                  "pressure integrated over hole and gap; " + where)};
}

}  // namespace

void register_gap_flow_cases(std::vector<ValidationGroup>& groups) {
  groups.push_back({"valve gap flow (lubrication)", gap_flow_cases});
}

}  // namespace microcomp::pipeline
