// The valve's loss factors at its working gap from the axisymmetric
// Navier-Stokes reference (Eq. 3-22 to 3-24): what the lumped lubrication valve
// model takes in place of Reynolds theory's xi1 = 1, xi2 = 0.
#include "loss_factor_stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <functional>
#include <memory>

#include "microcomp/cfd/navier_stokes.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/fit/loss_factors.hpp"
#include "microcomp/fit/valve_curve.hpp"
#include "microcomp/meshes/vtu.hpp"
#include "microcomp/pipeline/loss_factors.hpp"
#include "valve_names.hpp"

namespace microcomp::pipeline {

namespace {

/// Pressure drops at the working gap, Pa: the working range of Fig. 4-11.
constexpr std::array<double, 4> kWorkingRangeDrops = {500.0, 2000.0, 4500.0, 7000.0};

/// What the Navier-Stokes reference computed at one valve's working gap.
struct WorkingGapFlow {
  std::vector<double> pressure_drops;          // Pa
  std::shared_ptr<cfd::ValveFlowSweep> sweep;  // the solved points and the last field (VTU)
  cfd::LossFactorTable table;                  // one row, at the working gap
  fit::LossFactorFit loss_factors;             // Ceres: xi1, xi2 with sigma (total drop)
  fit::LossFactorFit gap_alone;                // the same fit to the gap-alone drop
  double curtain_diameter = 0.0;               // m, D of the Bernoulli law
  fit::ValveCurveFit flow_coefficient;         // Ceres: C_f with sigma
};

WorkingGapFlow compute_working_gap_flow(const Device& device, const Valve& valve,
                                        const std::function<void()>& point_done) {
  WorkingGapFlow w;
  cfd::LossFactorOptions options;
  options.flow.point_done = point_done;
  w.pressure_drops = {kWorkingRangeDrops.begin(), kWorkingRangeDrops.end()};
  // One sweep at the working gap: the row of the table and the field for VTU.
  const cfd::ValveFlowGeometry geometry = valve_gap_geometry(valve);
  const physics::Gas& gas = device.gas;
  w.sweep = std::make_shared<cfd::ValveFlowSweep>(
      cfd::solve_valve_gap_flow(geometry, gas, w.pressure_drops, options.flow));
  w.table.geometry = geometry;
  w.table.gas = gas;
  w.table.rows.push_back(cfd::loss_factor_row(*w.sweep, geometry.gap_height));
  const cfd::LossFactorRow& row = w.table.rows.front();
  // Eq. 3-22 by Ceres, which gives each loss factor its sigma (from the
  // scatter of the Navier-Stokes points about the quadratic law).
  const LossFactorRowFit fits = fit_loss_factor_row(row, geometry, gas);
  if (!fits.total)
    throw SolverError(
        "Navier-Stokes loss-factor points at the working gap",
        fmt::format("h = {:g} um: {} of {} points converged ({})", valve.initial_gap * 1e6,
                    row.converged_points, w.pressure_drops.size(), row.message));
  w.loss_factors = *fits.total;
  w.gap_alone = *fits.gap;
  if (!w.loss_factors.fit.converged)
    throw SolverError("loss-factor fit (Eq. 3-22) to the Navier-Stokes points",
                      w.loss_factors.fit.message);
  // The lumped Bernoulli valve's C_f (Eq. 4-12..4-17, curtain area pi D z at the
  // working gap) that best reproduces the resolved flow: how far a viscous gap
  // flow (m ~ dp) is from the orifice law (m ~ sqrt(dp)) shows in its sigma. The
  // curtain diameter is the device's, else the seat hole's (as the lumped model).
  w.curtain_diameter = valve.lumped.orifice_diameter.value_or(2.0 * valve.seat_hole_radius);
  std::vector<fit::OrificeFlowPoint> orifice;
  for (const auto& p : row.points)
    if (p.converged)
      orifice.push_back({p.pressure_drop, row.gap_height, p.volume_flow * device.gas.density, 0.0});
  w.flow_coefficient = fit::fit_flow_coefficient(orifice, w.curtain_diameter, device.gas.density);
  return w;
}

void report_working_gap_flow(const Device& device, const Valve& valve, const WorkingGapFlow& w,
                             ExtractOutput& out) {
  const std::string prefix = valve_prefix(device, valve);
  const cfd::LossFactorRow& row = w.table.rows.front();
  double max_error = 0.0;
  int inaccurate = 0;
  for (const cfd::ValveFlowPoint& p : row.points) {
    if (!p.converged) continue;
    max_error = std::max(max_error, p.volume_flow_error);
    if (!p.accurate) ++inaccurate;
  }
  const nlohmann::ordered_json settings = {
      {"model", "axisymmetric Navier-Stokes (Taylor-Hood P2-P1), fit p = a1 Q + a2 Q^2"},
      {"gap_height", row.gap_height},
      {"pressure_drops", w.pressure_drops},
      {"converged_points", row.converged_points},
      {"fit_rms_residual", w.loss_factors.fit.residual_rms},
      {"velocity_dofs", row.velocity_dofs},
      {"flow_tolerance", cfd::ValveFlowOptions{}.flow_tolerance},
      {"max_volume_flow_error_estimate", max_error},
      {"min_angle_deg", row.mesh_quality.min_angle_degrees},
      {"gap_alone_xi1", w.gap_alone.xi1.value},
      {"gap_alone_xi2", w.gap_alone.xi2.value},
      {"max_reynolds", row.max_reynolds},
      {"max_mach", row.max_mach},
      {"drop", "total: hole entrance to ambient (what the lumped valve model relates)"}};
  nlohmann::ordered_json fitted = settings;
  fitted["fit"] = "Ceres, sigma from the residual variance";
  const fit::LossFactorFit& ceres = w.loss_factors;
  out.parameters.add(
      prefix + "loss_factor_viscous",
      {ceres.xi1.value, "-", "xi1 of Eq. 3-23 at the working gap", ceres.xi1.sigma, fitted});
  out.parameters.add(prefix + "loss_factor_inertial",
                     {ceres.xi2.value, "-",
                      "xi2 of Eq. 3-24 at the working gap (> 0: the Q^2 term adds to the drop)",
                      ceres.xi2.sigma, fitted});
  const fit::ValveCurveFit& cf = w.flow_coefficient;
  if (cf.fit.converged) {
    nlohmann::ordered_json cf_settings = settings;
    cf_settings["orifice_diameter"] = w.curtain_diameter;
    cf_settings["residual_rms"] = cf.fit.residual_rms;
    if (valve.lumped.flow_coefficient)
      cf_settings["device_flow_coefficient"] = *valve.lumped.flow_coefficient;
    out.parameters.add(prefix + "flow_coefficient_navier_stokes",
                       {cf.fit.parameters.front().value, "-",
                        "C_f of the Bernoulli valve fitted (Ceres) to the Navier-Stokes "
                        "mass flow at the working gap",
                        cf.fit.parameters.front().sigma, cf_settings});
  } else {
    out.warnings.push_back(valve.name +
                           ": C_f fit to the Navier-Stokes points failed: " + cf.fit.message);
  }
  if (inaccurate > 0)
    out.warnings.push_back(fmt::format(
        "{}: {} Navier-Stokes point(s) at the working gap above the flow tolerance {:g} "
        "(largest estimate {:.3g}; marked accurate = 0 in valve_pressure_flow_navier_stokes.csv)",
        valve.name, inaccurate, cfd::ValveFlowOptions{}.flow_tolerance, max_error));
  if (row.mach_warning)
    out.warnings.push_back(fmt::format("{}: Navier-Stokes points above Mach {:g}", valve.name,
                                       cfd::LossFactorOptions{}.flow.mach_warning));
  if (row.reynolds_warning)
    out.warnings.push_back(fmt::format(
        "{}: Navier-Stokes points above Re {:g} in the gap or the hole (the laminar model's "
        "limit; marked beyond_laminar in valve_pressure_flow_navier_stokes.csv)",
        valve.name, cfd::LossFactorOptions{}.flow.laminar_reynolds));
  const std::string stem = device.valves.size() == 1 ? std::string("") : valve.name + "_";
  Table summary = loss_factor_csv(w.table, {LossFactorRowFit{w.loss_factors, w.gap_alone}});
  summary.file_name = stem + "loss_factors.csv";
  out.tables.push_back(std::move(summary));
  out.tables.push_back(
      loss_factor_points_csv(w.table, stem + "valve_pressure_flow_navier_stokes.csv"));
  out.plots.push_back({stem + "valve_pressure_flow_navier_stokes",
                       stem + "valve_pressure_flow_navier_stokes.csv",
                       fmt::format("Valve {}: Navier-Stokes pressure-flow at h = {:g} um",
                                   valve.name, row.gap_height * 1e6),
                       "pressure drop [Pa]",
                       "volume flow [m^3/s]",
                       {{"Navier-Stokes", 2, 3, "linespoints"}},
                       false,
                       false});
  // The flow field at the largest drop, for ParaView (velocity and pressure on
  // the P2 mesh of the r-z plane).
  if (w.sweep->points.back().converged)
    out.files.emplace_back(stem + "valve_flow_field.vtu", [sweep = w.sweep](std::ostream& stream) {
      const auto fields = cfd::flow_vtu_fields(sweep->problem, sweep->last_solution);
      meshes::write_vtu(stream, sweep->problem.mesh, fields, {}, cfd::valve_flow_region_names());
    });
}

}  // namespace

void extract_loss_factors(const Device& device, std::vector<ValveDerivation>& valves,
                          ExtractOutput& out, Progress& progress) {
  valves.resize(device.valves.size());
  int total = 0, done = 0;
  for (const Valve& valve : device.valves)
    if (valve.initial_gap > 0.0) total += static_cast<int>(kWorkingRangeDrops.size());
  const auto count = progress.counter("Navier-Stokes points at the working gap");
  for (std::size_t v = 0; v < device.valves.size(); ++v) {
    const Valve& valve = device.valves[v];
    if (!(valve.initial_gap > 0.0)) continue;  // no working gap to evaluate
    const WorkingGapFlow w = compute_working_gap_flow(device, valve, [&] { count(++done, total); });
    report_working_gap_flow(device, valve, w, out);
    valves[v].loss_factors = w.loss_factors;
    if (w.flow_coefficient.fit.converged)
      valves[v].flow_coefficient = w.flow_coefficient.fit.parameters.front();
  }
}

}  // namespace microcomp::pipeline
