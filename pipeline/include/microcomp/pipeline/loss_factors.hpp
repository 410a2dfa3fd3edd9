// Loss-factor tables (Table 3-7 form) regenerated with the axisymmetric
// Navier-Stokes reference: what `microcomp loss-factors` writes and what
// `extract` computes at the device's working gap.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "microcomp/cfd/loss_factors.hpp"
#include "microcomp/fit/loss_factors.hpp"
#include "microcomp/lumped/flow_table.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/results.hpp"

namespace microcomp::pipeline {

/// The valve-gap geometry of a device's valve (Table 3-6 form).
cfd::ValveFlowGeometry valve_gap_geometry(const Valve& valve);

/// Eq. 3-22 fitted to the converged points of one Navier-Stokes row (Ceres,
/// each loss factor with its sigma): the total drop, which the lumped valve
/// model relates, and the gap-alone drop p(r1) - p(r2). Empty below 2
/// converged points (two coefficients).
struct LossFactorRowFit {
  std::optional<fit::LossFactorFit> total, gap;
};

LossFactorRowFit fit_loss_factor_row(const cfd::LossFactorRow& row,
                                     const cfd::ValveFlowGeometry& geometry,
                                     const physics::Gas& gas);
/// One fit per row of the table, in its order.
std::vector<LossFactorRowFit> fit_loss_factor_rows(const cfd::LossFactorTable& table);

/// loss_factors.csv: per height a1, a2, xi1, xi2 (total drop, which the lumped
/// valve model uses) with the sigmas of xi1, xi2, and the gap-alone xi1, xi2,
/// max Re, max Mach, converged and failed points. A height without a fit has
/// NaN coefficients.
Table loss_factor_csv(const cfd::LossFactorTable& table, const std::vector<LossFactorRowFit>& fits);

/// The Navier-Stokes pressure-flow points behind the table (failed ones marked),
/// each with the valve geometry (r1, r2, t_v) and gas (rho, mu) it was computed
/// for: the file a `flow_table` valve reads (read_flow_table in device.cpp).
Table loss_factor_points_csv(const cfd::LossFactorTable& table, const std::string& file_name);

/// The converged points of the table as the lumped valve's flow table (rows of
/// fewer than 2 converged points left out), for the table's gas.
lumped::FlowTable flow_table_of(const cfd::LossFactorTable& table);

/// Table 3-7 as printed (validation/data/loss_factors_table_3_7.csv) in SI, for the
/// overlay on the regenerated table: gap_height [m], xi1 [-], xi2 [-]. Its xi do not
/// follow from its own a1, a2 (docs/models.md); the overlay shows the printed values.
Table published_loss_factors(const std::string& file_name);

}  // namespace microcomp::pipeline
