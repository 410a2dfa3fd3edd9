// The radial Reynolds solver against the lubrication closed forms on Table
// 3-6's valve (validation/data/valve_geometry.csv), at Section 3.2.6's 7 kPa.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>

#include "../validation_cases.hpp"
#include "microcomp/cfd/loss_factors.hpp"
#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/radial_reynolds.hpp"
#include "microcomp/lumped/flow_table.hpp"
#include "microcomp/physics/radial_gap.hpp"
#include "microcomp/pipeline/csv.hpp"
#include "microcomp/pipeline/loss_factors.hpp"

namespace microcomp::pipeline {
namespace {

double quantity(const CsvTable& t, const std::string& name) { return t.lookup("quantity", name); }

std::vector<ValidationCase> gap_flow_cases() {
  const CsvTable t = CsvTable::embedded("validation/data/valve_geometry.csv");
  const cfd::RadialGap gap{quantity(t, "inlet_radius_r1"), quantity(t, "plate_radius_r2"),
                           quantity(t, "initial_gap_h")};
  physics::Gas gas;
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

/// The largest relative error of the flow table at the points of `table` left
/// out one at a time: every interior drop of a row (interpolated in the drop)
/// or every point of an interior height (interpolated in the gap).
struct LeftOut {
  double error = 0.0, reference = 0.0, interpolated = 0.0, gap = 0.0, drop = 0.0;
  int points = 0;  // predicted
};

void keep_worst(LeftOut& worst, const lumped::FlowTable& without, double h, double dp, double q) {
  const double qi = without.volume_flow(h, dp, without.density, without.viscosity);
  const int points = worst.points + 1;
  if (std::abs(qi / q - 1.0) > std::abs(worst.error)) worst = {qi / q - 1.0, q, qi, h, dp, 0};
  worst.points = points;
}

LeftOut leave_one_drop_out(const lumped::FlowTable& table) {
  LeftOut worst;
  for (std::size_t i = 0; i < table.rows.size(); ++i)
    for (std::size_t j = 1; j + 1 < table.rows[i].pressure_drop.size(); ++j) {
      lumped::FlowTable without = table;
      auto& row = without.rows[i];
      row.pressure_drop.erase(row.pressure_drop.begin() + long(j));
      row.volume_flow.erase(row.volume_flow.begin() + long(j));
      keep_worst(worst, without, row.gap, table.rows[i].pressure_drop[j],
                 table.rows[i].volume_flow[j]);
    }
  return worst;
}

LeftOut leave_one_gap_out(const lumped::FlowTable& table) {
  LeftOut worst;
  for (std::size_t i = 1; i + 1 < table.rows.size(); ++i) {
    lumped::FlowTable without = table;
    without.rows.erase(without.rows.begin() + long(i));
    const lumped::FlowTableRow& row = table.rows[i];
    for (std::size_t j = 0; j < row.pressure_drop.size(); ++j)
      keep_worst(worst, without, row.gap, row.pressure_drop[j], row.volume_flow[j]);
  }
  return worst;
}

/// How far the lumped valve's flow table can be trusted between its points:
/// each Navier-Stokes point predicted from the table without it. Leaving a
/// point out doubles the spacing there, so the interpolation error of the
/// whole table is about a quarter of these (second order). Reported, not
/// judged: the figure measures the table's spacing, not a model to a reference.
std::vector<ValidationCase> flow_table_cases(const cfd::LossFactorTable& table) {
  const lumped::FlowTable ft = flow_table_of(table);
  std::vector<ValidationCase> cases;
  const auto add = [&](const char* name, const char* how, const LeftOut& w) {
    cases.push_back(report_only(
        fmt::format("gap_flow.flow_table.leave_one_{}_out", name), "Navier-Stokes point",
        w.reference, w.interpolated, "m^3/s",
        fmt::format("largest error {:+.3f} % of the {} points interpolated {} with the point left "
                    "out, at h = {:g} um, dp = {:g} Pa; the full table's spacing is half as wide "
                    "(error about a quarter, second order)",
                    100.0 * w.error, w.points, how, w.gap * 1e6, w.drop)));
  };
  add("drop", "in the drop", leave_one_drop_out(ft));
  add("gap", "in the gap", leave_one_gap_out(ft));
  return cases;
}

/// Navier-Stokes on Table 3-6's valve, the full Table 3-7 grid (8 heights x 8
/// drops, ~35 s on 2 cores): the lubrication limit at 5 um and the fit quality
/// (judged), and the regenerated loss factors beside Table 3-7 (reported). One
/// mesh per height, no adaptation: these cases judge the model (its limit and
/// its loss law; at 10 um the base mesh's Q is within 0.03 % of that of its
/// uniform refinement). The accuracy of the adapted points is checked against
/// uniformly refined references by the test suite.
std::vector<ValidationCase> navier_stokes_cases() {
  const CsvTable t = CsvTable::embedded("validation/data/valve_geometry.csv");
  const CsvTable printed = CsvTable::embedded("validation/data/loss_factors_table_3_7.csv");
  cfd::ValveFlowGeometry geometry;
  geometry.hole_radius = quantity(t, "inlet_radius_r1");
  geometry.plate_radius = quantity(t, "plate_radius_r2");
  geometry.plate_thickness = quantity(t, "plate_thickness_tv");
  physics::Gas gas;
  gas.viscosity = quantity(t, "air_viscosity");
  gas.density = quantity(t, "air_density");
  gas.ambient_pressure = quantity(t, "atmospheric_pressure");
  cfd::LossFactorOptions options;  // Table 3-7's heights 5..40 um, 0.5..15 kPa
  options.flow.flow_tolerance = 0.0;
  const cfd::LossFactorTable table = cfd::generate_loss_factor_table(geometry, gas, options);
  const std::vector<LossFactorRowFit> fits = fit_loss_factor_rows(table);
  const auto value = [](const std::optional<fit::LossFactorFit>& f, auto member) {
    return f ? (*f).*member : fit::Estimate{"", "", std::nan(""), 0.0};
  };

  std::vector<ValidationCase> cases = flow_table_cases(table);
  const cfd::LossFactorRow& thin = table.rows.front();
  cases.push_back(compare(
      "gap_flow.navier_stokes.lubrication_limit_5um.xi1_gap_alone", "Reynolds theory: xi1 = 1", 1.0,
      value(fits.front().gap, &fit::LossFactorFit::xi1).value, "-", Tolerance::relative(0.02),
      fmt::format("axisymmetric Taylor-Hood Navier-Stokes, h = 5 um, max Re {:.2g}: the gap-alone "
                  "drop p(r1) - p(r2) must follow lubrication theory; {} of {} points converged",
                  thin.max_reynolds, thin.converged_points, options.pressure_drops.size())));
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    const cfd::LossFactorRow& row = table.rows[k];
    const auto& total = fits[k].total;
    const auto& gap_alone = fits[k].gap;
    const double h_um = row.gap_height * 1e6;
    const double rms = total ? total->fit.residual_rms : std::numeric_limits<double>::quiet_NaN();
    // Internal consistency: Eq. 3-22 describes the points it was fitted to. The
    // worst height (40 um, Re 10x along the curve) stays within 5% of 15 kPa.
    cases.push_back(compare(fmt::format("gap_flow.loss_factors.{:g}um.fit_rms_residual", h_um),
                            "Eq. 3-22 fit to its own points", 0.0, rms, "Pa",
                            Tolerance::absolute(0.05 * options.pressure_drops.back()),
                            fmt::format("{} of {} points converged (failed ones kept, marked)",
                                        row.converged_points, options.pressure_drops.size())));
    for (std::size_t r = 0; r < printed.rows(); ++r) {
      if (std::abs(printed.number(r, "h_um") - h_um) > 1e-9) continue;
      const double xi1_from_printed_a1 =
          printed.number(r, "a1") /
          physics::viscous_coefficient({geometry.hole_radius, geometry.plate_radius}, gas.viscosity,
                                       row.gap_height);
      const std::string why = fmt::format(
          "Table 3-7's xi do not follow from its own a1, a2 with r1 = 0.5 mm, r2 = 0.8 mm "
          "(its a1 gives xi1 = {:.2f}, above the lubrication limit 1 even at Re < 5); "
          "regenerated from the total drop (hole entrance to ambient), which the lumped valve "
          "uses; gap alone: xi1 = {:.3f}, xi2 = {:.3f}",
          xi1_from_printed_a1, value(gap_alone, &fit::LossFactorFit::xi1).value,
          value(gap_alone, &fit::LossFactorFit::xi2).value);
      cases.push_back(report_only(fmt::format("gap_flow.loss_factors.{:g}um.xi1", h_um),
                                  "Table 3-7", printed.number(r, "xi1"),
                                  value(total, &fit::LossFactorFit::xi1).value, "-", why));
      cases.push_back(report_only(fmt::format("gap_flow.loss_factors.{:g}um.xi2", h_um),
                                  "Table 3-7", printed.number(r, "xi2"),
                                  value(total, &fit::LossFactorFit::xi2).value, "-", why));
      cases.push_back(report_only(fmt::format("gap_flow.loss_factors.{:g}um.a1", h_um), "Table 3-7",
                                  printed.number(r, "a1"),
                                  value(total, &fit::LossFactorFit::a1).value, "Pa s/m^3", why));
    }
  }
  return cases;
}

}  // namespace

void register_gap_flow_cases(std::vector<ValidationGroup>& groups) {
  groups.push_back({"valve gap flow (lubrication)", gap_flow_cases});
  groups.push_back({"valve gap flow (Navier-Stokes)", navier_stokes_cases});
}

}  // namespace microcomp::pipeline
