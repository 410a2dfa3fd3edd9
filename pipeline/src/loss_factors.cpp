#include "microcomp/pipeline/loss_factors.hpp"

#include <limits>

#include "microcomp/pipeline/csv.hpp"

namespace microcomp::pipeline {

cfd::ValveFlowGeometry valve_gap_geometry(const Valve& valve) {
  cfd::ValveFlowGeometry g;
  g.hole_radius = valve.seat_hole_radius;
  g.plate_radius = valve.plate_radius;
  g.gap_height = valve.initial_gap;
  g.plate_thickness = valve.plate_thickness;
  return g;  // hole depth and outlet region: the cfd defaults (not in the device schema)
}

LossFactorRowFit fit_loss_factor_row(const cfd::LossFactorRow& row,
                                     const cfd::ValveFlowGeometry& geometry,
                                     const physics::Gas& gas) {
  LossFactorRowFit f;
  if (row.converged_points < 2) return f;
  std::vector<fit::PressureFlowPoint> total, gap;
  for (const cfd::ValveFlowPoint& p : row.points) {
    if (!p.converged) continue;
    total.push_back({p.volume_flow, p.pressure_drop, 0.0});
    gap.push_back({p.volume_flow, p.gap_pressure_drop, 0.0});
  }
  const physics::RadialGapGeometry radii{geometry.hole_radius, geometry.plate_radius};
  f.total = fit::fit_loss_factors(total, radii, gas, row.gap_height);
  f.gap = fit::fit_loss_factors(gap, radii, gas, row.gap_height);
  return f;
}

std::vector<LossFactorRowFit> fit_loss_factor_rows(const cfd::LossFactorTable& table) {
  std::vector<LossFactorRowFit> fits;
  for (const cfd::LossFactorRow& row : table.rows)
    fits.push_back(fit_loss_factor_row(row, table.geometry, table.gas));
  return fits;
}

Table loss_factor_csv(const cfd::LossFactorTable& table,
                      const std::vector<LossFactorRowFit>& fits) {
  Table t{"loss_factors.csv",
          {"gap_height [m]", "a1 [Pa s/m^3]", "a2 [kg/m^7]", "xi1 [-]", "xi1_sigma [-]", "xi2 [-]",
           "xi2_sigma [-]", "xi1_gap_alone [-]", "xi2_gap_alone [-]", "max_reynolds [-]",
           "max_mach [-]", "converged_points [-]", "failed_points [-]"},
          {}};
  const double none = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    const cfd::LossFactorRow& row = table.rows[k];
    const auto& total = fits[k].total;
    const auto& gap = fits[k].gap;
    t.rows.push_back({row.gap_height, total ? total->a1.value : none,
                      total ? total->a2.value : none, total ? total->xi1.value : none,
                      total ? total->xi1.sigma : none, total ? total->xi2.value : none,
                      total ? total->xi2.sigma : none, gap ? gap->xi1.value : none,
                      gap ? gap->xi2.value : none, row.max_reynolds, row.max_mach,
                      double(row.converged_points), double(row.failed_points)});
  }
  return t;
}

Table loss_factor_points_csv(const cfd::LossFactorTable& table, const std::string& file_name) {
  Table t{file_name,
          {"gap_height [m]",
           "pressure_drop [Pa]",
           "volume_flow [m^3/s]",
           "gap_pressure_drop [Pa]",
           "reynolds [-]",
           "mach [-]",
           "converged [-]",
           "unknowns [-]",
           "newton_iterations [-]",
           "mach_above_0.3 [-]",
           "hole_reynolds [-]",
           "beyond_laminar [-]",
           "volume_flow_error_estimate [-]",
           "mesh_adaptations [-]",
           "accurate [-]",
           "hole_radius [m]",
           "plate_radius [m]",
           "plate_thickness [m]",
           "density [kg/m^3]",
           "viscosity [Pa s]"},
          {}};
  const cfd::ValveFlowGeometry& g = table.geometry;
  for (const auto& row : table.rows)
    for (const auto& p : row.points)
      t.rows.push_back({p.gap_height,
                        p.pressure_drop,
                        p.converged ? p.volume_flow : 0.0,
                        p.converged ? p.gap_pressure_drop : 0.0,
                        p.reynolds,
                        p.mach,
                        p.converged ? 1.0 : 0.0,
                        double(p.unknowns),
                        double(p.newton_iterations),
                        p.mach_warning ? 1.0 : 0.0,
                        p.hole_reynolds,
                        p.reynolds_warning ? 1.0 : 0.0,
                        p.volume_flow_error,
                        double(p.adaptations),
                        p.accurate ? 1.0 : 0.0,
                        g.hole_radius,
                        g.plate_radius,
                        g.plate_thickness,
                        table.gas.density,
                        table.gas.viscosity});
  return t;
}

lumped::FlowTable flow_table_of(const cfd::LossFactorTable& table) {
  lumped::FlowTable out;
  out.density = table.gas.density;
  out.viscosity = table.gas.viscosity;
  for (const auto& row : table.rows) {
    lumped::FlowTableRow r{row.gap_height, {}, {}};
    for (const auto& p : row.points)
      if (p.converged) {
        r.pressure_drop.push_back(p.pressure_drop);
        r.volume_flow.push_back(p.volume_flow);
      }
    if (r.pressure_drop.size() >= 2) out.rows.push_back(std::move(r));
  }
  return out;
}

Table published_loss_factors(const std::string& file_name) {
  const CsvTable printed = CsvTable::embedded("validation/data/loss_factors_table_3_7.csv");
  Table t{file_name, {"gap_height [m]", "xi1 [-]", "xi2 [-]"}, {}};
  for (std::size_t r = 0; r < printed.rows(); ++r)
    t.rows.push_back(
        {printed.number(r, "h_um") * 1e-6, printed.number(r, "xi1"), printed.number(r, "xi2")});
  return t;
}

}  // namespace microcomp::pipeline
