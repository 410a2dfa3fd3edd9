// Loss-factor table (Section 3.2.3.1.2, Table 3-7) regenerated from
// Navier-Stokes pressure-flow points instead of COMSOL.
//
// For each gap height h the axisymmetric Navier-Stokes solver gives points
// (Q_k, p_k) at the requested pressure drops, with two drops per point: the
// total (hole entrance to ambient, the imposed drop) and the gap alone
// (p(r1) - p(r2), height-averaged, see ValveFlowPoint). The loss factors
//   xi1 = a1 / (6 mu ln(r2/r1) / (pi h^3))        (Eq. 3-23)
//   xi2 = a2 / (rho / (4 pi^2 h^2 (r2 + r1)^2))    (Eq. 3-24)
// of p_L = a1 Q + a2 Q^2 (Eq. 3-22) are fitted to these points by the fit
// module (fit::fit_loss_factors, with sigma), not here.
//
// Which drop the lumped valve model relates: the TOTAL drop. The valve sits
// between two chambers and the lumped model (Eq. 4-12..4-17) relates the flow
// to the chamber-to-chamber pressure difference, which includes the hole, the
// turn into the gap and the exit; `total` is that relation.
//
// Sign convention: xi2 > 0 means the Q^2 term adds to the drop (Eq. 3-22/3-24 as
// printed, physics::loss_factor_pressure_drop).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "microcomp/cfd/navier_stokes.hpp"
#include "microcomp/cfd/radial_gap.hpp"

namespace microcomp::cfd {

struct LossFactorOptions {
  /// Gap heights, m (> 0). Default 5..40 um step 5 (Table 3-7).
  std::vector<double> gap_heights = {5e-6, 10e-6, 15e-6, 20e-6, 25e-6, 30e-6, 35e-6, 40e-6};
  /// Total pressure drops, Pa (> 0), solved in increasing order by continuation.
  /// Default 8 values evenly from 0.5 to 15 kPa.
  std::vector<double> pressure_drops = {500.0,  2571.4,  4642.9,  6714.3,
                                        8785.7, 10857.1, 12928.6, 15000.0};
  ValveFlowOptions flow;  ///< mesh, Newton, continuation, Mach warning level
  int threads = 0;        ///< OpenMP threads over heights; 0 = the OpenMP default
  /// Called with (points done, points in the table) after each point, one call at
  /// a time whatever the thread count (progress reporting).
  std::function<void(int done, int total)> on_point;

  /// Throws InputError ("options.gap_heights[k]", "options.pressure_drops[k]", ...).
  void validate() const;
};

struct LossFactorRow {
  double gap_height = 0.0;  ///< h, m
  std::vector<ValveFlowPoint>
      points;                 ///< one per pressure drop; failed ones have converged = false
  int converged_points = 0;   ///< points a loss-factor fit may use
  int inaccurate_points = 0;  ///< converged, but the estimate of Q above the tolerance
  double max_volume_flow_error = 0.0;  ///< largest estimate of the converged points
  double max_reynolds = 0.0;           ///< over the converged points (Eq. 3-8 at r1)
  double max_mach = 0.0;               ///< over the converged points (Eq. 3-10 at r1)
  bool mach_warning = false;           ///< some point above ValveFlowOptions::mach_warning
  bool reynolds_warning = false;       ///< some point above ValveFlowOptions::laminar_reynolds
  int failed_points = 0;
  meshes::MeshQuality mesh_quality;
  int velocity_dofs = 0;
  int pressure_dofs = 0;
  std::string message = "not solved";  ///< InputError/other failure of the whole row, else "ok"
};

struct LossFactorTable {
  bool complete = false;            ///< every point of every row converged
  bool accurate = false;            ///< ... and met the flow tolerance
  std::vector<LossFactorRow> rows;  ///< one per gap height, in the order of options.gap_heights
  ValveFlowGeometry geometry;
  physics::Gas gas;
  std::string lumped_model_uses = "total";  ///< the fit the lumped valve model takes
};

/// One row from a sweep solved at gap_height (m): the points, max Re and
/// Mach over the converged ones, the failed count.
LossFactorRow loss_factor_row(const ValveFlowSweep& sweep, double gap_height);

/// Builds the table; heights run in parallel (OpenMP, one sweep per thread, each
/// result in its own row: the output does not depend on the thread count).
/// Throws InputError for h <= 0, r1 >= r2, a non-positive pressure or bad
/// options; Newton failures are kept as failed points (never thrown).
LossFactorTable generate_loss_factor_table(const ValveFlowGeometry& geometry,
                                           const physics::Gas& gas,
                                           const LossFactorOptions& options = {});

}  // namespace microcomp::cfd
