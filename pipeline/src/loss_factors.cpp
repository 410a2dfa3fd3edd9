#include "microcomp/pipeline/loss_factors.hpp"

namespace microcomp::pipeline {

cfd::ValveGapGeometry valve_gap_geometry(const Valve& valve) {
  cfd::ValveGapGeometry g;
  g.hole_radius = valve.seat_hole_radius;
  g.plate_radius = valve.plate_radius;
  g.gap_height = valve.initial_gap;
  g.plate_thickness = valve.plate_thickness;
  return g;  // hole depth and outlet region: the cfd defaults (not in the device schema)
}

cfd::GasProperties gas_properties(const Device& device) {
  cfd::GasProperties g;
  g.viscosity = device.gas.viscosity;
  g.density = device.gas.density;
  g.ambient_pressure = device.gas.ambient_pressure;
  return g;  // mean free path and sound speed: air at ~20 degC (cfd defaults)
}

Table loss_factor_csv(const cfd::LossFactorTable& table) {
  Table t{"loss_factors.csv",
          {"gap_height [m]", "a1 [Pa s/m^3]", "a2 [kg/m^7]", "xi1 [-]", "xi2 [-]",
           "xi1_gap_alone [-]", "xi2_gap_alone [-]", "max_reynolds [-]", "max_mach [-]",
           "converged_points [-]", "failed_points [-]"},
          {}};
  for (const auto& row : table.rows)
    t.rows.push_back({row.gap_height, row.total.a1, row.total.a2, row.total.xi1, row.total.xi2,
                      row.gap.xi1, row.gap.xi2, row.max_reynolds, row.max_mach,
                      double(row.total.points), double(row.failed_points)});
  return t;
}

Table loss_factor_points_csv(const cfd::LossFactorTable& table, const std::string& file_name) {
  Table t{file_name,
          {"gap_height [m]", "pressure_drop [Pa]", "volume_flow [m^3/s]", "gap_pressure_drop [Pa]",
           "reynolds [-]", "mach [-]", "converged [-]", "unknowns [-]", "newton_iterations [-]",
           "mach_above_0.3 [-]"},
          {}};
  for (const auto& row : table.rows)
    for (const auto& p : row.points)
      t.rows.push_back({p.gap_height, p.pressure_drop, p.converged ? p.volume_flow : 0.0,
                        p.converged ? p.gap_pressure_drop : 0.0, p.reynolds, p.mach,
                        p.converged ? 1.0 : 0.0, double(p.unknowns), double(p.newton_iterations),
                        p.mach_warning ? 1.0 : 0.0});
  return t;
}

}  // namespace microcomp::pipeline
