// Loss-factor tables (Table 3-7 form) regenerated with the axisymmetric
// Navier-Stokes reference: what `microcomp loss-factors` writes and what
// `extract` computes at the device's working gap.
#pragma once

#include "microcomp/cfd/loss_factors.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/results.hpp"

namespace microcomp::pipeline {

/// The valve-gap geometry and gas of a device's valve (Table 3-6 form).
cfd::ValveGapGeometry valve_gap_geometry(const Valve& valve);
cfd::GasProperties gas_properties(const Device& device);

/// loss_factors.csv: per height a1, a2, xi1, xi2 (total drop, which the lumped
/// valve model uses) and the gap-alone xi1, xi2, max Re, max Mach, failed points.
Table loss_factor_csv(const cfd::LossFactorTable& table);

/// The Navier-Stokes pressure-flow points behind the table (failed ones marked).
Table loss_factor_points_csv(const cfd::LossFactorTable& table, const std::string& file_name);

}  // namespace microcomp::pipeline
