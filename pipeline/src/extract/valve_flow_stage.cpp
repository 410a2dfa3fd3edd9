// Valve-gap flow in the lubrication limit (Section 3.2.3-3.2.4): the fixed-plate
// and flexible-plate pressure-flow curves of the device's valve, from the radial
// Reynolds solver and the closed forms it reproduces (Eq. 3-19 to 3-27).
// Loss factors xi1 = 1, xi2 = 0 here: their Navier-Stokes values come with the
// loss-factor table generator.
#include "valve_flow_stage.hpp"

#include <fmt/format.h>

#include <cmath>

#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/radial_reynolds.hpp"
#include "microcomp/pipeline/loss_factors.hpp"
#include "valve_names.hpp"

namespace microcomp::pipeline {
namespace {

constexpr double kMachWarning = 0.3;  // above it the incompressible model is doubtful

}  // namespace

void extract_valve_flow(const Device& device, ExtractOutput& out) {
  const physics::Gas& gas = device.gas;
  for (const Valve& valve : device.valves) {
    const std::string prefix = valve_prefix(device, valve);
    const std::string file_stem =
        device.valves.size() == 1 ? std::string("valve") : "valve_" + valve.name;
    if (!(valve.initial_gap > 0.0)) {
      out.warnings.push_back(fmt::format(
          "{}: initial_gap is 0, so the fixed-plate lubrication curve is skipped", valve.name));
      continue;
    }
    const cfd::RadialGap gap{valve.seat_hole_radius, valve.plate_radius, valve.initial_gap};
    const nlohmann::ordered_json geometry = {{"seat_hole_radius", gap.inner_radius},
                                             {"plate_radius", gap.outer_radius},
                                             {"gap_height", gap.gap_height},
                                             {"viscosity", gas.viscosity},
                                             {"density", gas.density}};
    out.parameters.add(prefix + "fixed_plate_flow_per_pascal",
                       {cfd::lubrication_flow(gap, gas, 1.0), "m^3/(s Pa)",
                        "radial lubrication, fixed plate at the initial gap, xi1 = 1 (Eq. 3-21)",
                        std::nullopt, geometry});
    out.parameters.add(
        prefix + "lubrication_load_per_pascal",
        {cfd::lubrication_load(gap, 1.0), "m^2",
         "load on the plate incl. the hole per inlet pressure (Eq. 3-19)", std::nullopt, geometry});

    const std::optional<double> k = valve.lumped.stiffness;
    Table curve{file_stem + "_pressure_flow.csv",
                {"pressure_drop [Pa]", "fixed_plate_flow [m^3/s]",
                 "fixed_plate_flow_compressible [m^3/s]", "flexible_plate_gap [m]",
                 "flexible_plate_flow [m^3/s]", "reynolds_at_r1 [-]", "mach_at_r1 [-]"},
                {}};
    double max_mach = 0.0;
    double valid_up_to = 0.0;  // largest pressure drop with Mach <= kMachWarning
    const cfd::ReynoldsOptions compressible{cfd::GasModel::isothermal_compressible, false, 100,
                                            1e-12, 50};
    for (int i = 1; i <= 30; ++i) {
      const double dp = 500.0 * i;  // 0.5 .. 15 kPa, the range of Figures 3-32/4-11
      const double q = cfd::lubrication_flow(gap, gas, dp);
      cfd::RadialReynoldsProblem problem{gap.inner_radius,
                                         gap.outer_radius,
                                         [h = gap.gap_height](double) { return h; },
                                         gas.ambient_pressure + dp,
                                         gas.ambient_pressure,
                                         0.0};
      const double q_c = cfd::solve_radial_reynolds(problem, gas, compressible).inlet_volume_flow;
      // Flexible plate (Eq. 3-26 corrected, 3-27): k h2 = W, the gap measured from the seat.
      double h2 = std::nan(""), q2 = std::nan("");
      if (k) {
        h2 = cfd::equilibrium_gap(gap, dp, *k);
        q2 = cfd::lubrication_flow({gap.inner_radius, gap.outer_radius, h2}, gas, dp);
      }
      const double flexible_or_fixed = k ? q2 : q;
      const double mach =
          cfd::mach_number({gap.inner_radius, gap.outer_radius, k ? h2 : gap.gap_height}, gas,
                           flexible_or_fixed, gap.inner_radius);
      max_mach = std::max(max_mach, mach);
      if (mach <= kMachWarning) valid_up_to = dp;
      curve.rows.push_back(
          {dp, q, q_c, k ? h2 : 0.0, k ? q2 : 0.0,
           cfd::reynolds_number({gap.inner_radius, gap.outer_radius, k ? h2 : gap.gap_height}, gas,
                                flexible_or_fixed, gap.inner_radius),
           mach});
    }
    if (max_mach > kMachWarning)
      out.warnings.push_back(fmt::format(
          "{}: the flexible-plate lubrication curve in {} reaches Mach {:.2f} at the seat hole; "
          "it is within its validity (Mach <= {}) only up to {:.1f} kPa",
          valve.name, curve.file_name, max_mach, kMachWarning, valid_up_to / 1e3));
    if (k)
      out.parameters.add(prefix + "equilibrium_gap_per_pascal",
                         {cfd::equilibrium_gap(gap, 1.0, *k),
                          "m/Pa",
                          "flexible plate, k_v h = W (corrected Eq. 3-26, xi = 1)",
                          std::nullopt,
                          {{"stiffness", *k}}});
    out.plots.push_back({file_stem + "_pressure_flow",
                         curve.file_name,
                         fmt::format("Valve {}: lubrication pressure-flow (xi1 = 1)", valve.name),
                         "pressure drop [Pa]",
                         "volume flow [m^3/s]",
                         {{"fixed plate, incompressible", 1, 2, "lines"},
                          {"fixed plate, isothermal compressible", 1, 3, "lines"},
                          {"flexible plate (Eq. 3-27)", 1, 5, "lines"}},
                         false,
                         true});
    out.tables.push_back(std::move(curve));
  }
}

}  // namespace microcomp::pipeline
