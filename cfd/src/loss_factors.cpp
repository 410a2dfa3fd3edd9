// Loss-factor table generator: Navier-Stokes sweeps per height (OpenMP), fit of
// Eq. 3-22 and the loss factors of Eq. 3-23/3-24.
#include "microcomp/cfd/loss_factors.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"

namespace microcomp::cfd {
namespace {
std::string num(double v) { return format_number(v); }
}  // namespace

void LossFactorOptions::validate() const {
  require(!gap_heights.empty(), "options.gap_heights", "is empty");
  require(!pressure_drops.empty(), "options.pressure_drops", "is empty");
  for (std::size_t k = 0; k < gap_heights.size(); ++k)
    require(std::isfinite(gap_heights[k]) && gap_heights[k] > 0.0,
            "options.gap_heights[" + std::to_string(k) + "]",
            "must be > 0 m, got " + num(gap_heights[k]));
  for (std::size_t k = 0; k < pressure_drops.size(); ++k)
    require(std::isfinite(pressure_drops[k]) && pressure_drops[k] > 0.0,
            "options.pressure_drops[" + std::to_string(k) + "]",
            "must be > 0 Pa, got " + num(pressure_drops[k]));
  require(pressure_drops.size() >= 2, "options.pressure_drops",
          "a loss-factor fit (Eq. 3-22, two coefficients) needs at least 2 pressure drops, got " +
              std::to_string(pressure_drops.size()));
  require(std::is_sorted(pressure_drops.begin(), pressure_drops.end()), "options.pressure_drops",
          "must be increasing (continuation runs from low to high drops)");
  require(threads >= 0, "options.threads", "must be >= 0");
  flow.validate();
}

LossFactorFit fit_loss_factors(const RadialGap& gap, const GasProperties& gas,
                               std::span<const double> q, std::span<const double> p) {
  require(q.size() == p.size(), "volume_flow", "needs one pressure per flow");
  LossFactorFit f;
  f.points = static_cast<int>(q.size());
  if (q.size() < 2) return f;
  // Normal equations of min sum (a1 Q + a2 Q^2 - p)^2, columns scaled by Q_max
  // so the 2 x 2 system is well conditioned.
  double qmax = 0.0;
  for (double v : q) qmax = std::max(qmax, std::abs(v));
  if (qmax == 0.0) return f;
  double s11 = 0, s12 = 0, s22 = 0, b1 = 0, b2 = 0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    const double x1 = q[k] / qmax, x2 = x1 * x1;
    s11 += x1 * x1, s12 += x1 * x2, s22 += x2 * x2, b1 += x1 * p[k], b2 += x2 * p[k];
  }
  const double det = s11 * s22 - s12 * s12;
  if (!(std::abs(det) > 1e-14 * s11 * s22)) return f;
  const double c1 = (b1 * s22 - b2 * s12) / det, c2 = (s11 * b2 - s12 * b1) / det;
  f.a1 = c1 / qmax;
  f.a2 = c2 / (qmax * qmax);
  double ss = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    const double r = f.a1 * q[k] + f.a2 * q[k] * q[k] - p[k];
    ss += r * r;
  }
  f.rms_residual = std::sqrt(ss / static_cast<double>(q.size()));
  f.xi1 = f.a1 / viscous_coefficient(gap, gas);   // Eq. 3-23
  f.xi2 = f.a2 / inertial_coefficient(gap, gas);  // Eq. 3-24
  f.valid = true;
  return f;
}

LossFactorRow loss_factor_row(const ValveFlowSweep& sweep, const ValveGapGeometry& g,
                              const GasProperties& gas) {
  LossFactorRow row;
  row.gap_height = g.gap_height;
  row.points = sweep.points;
  row.mesh_quality = sweep.mesh_quality;
  row.velocity_dofs = sweep.velocity_dofs;
  row.pressure_dofs = sweep.pressure_dofs;
  std::vector<double> q, p_total, p_gap;
  for (const ValveFlowPoint& pt : row.points) {
    if (!pt.converged) {
      ++row.failed_points;
      continue;
    }
    q.push_back(pt.volume_flow);
    p_total.push_back(pt.pressure_drop);
    p_gap.push_back(pt.gap_pressure_drop);
    row.max_reynolds = std::max(row.max_reynolds, pt.reynolds);
    row.max_mach = std::max(row.max_mach, pt.mach);
    row.mach_warning = row.mach_warning || pt.mach_warning;
  }
  row.total = fit_loss_factors(g.radial_gap(), gas, q, p_total);
  row.gap = fit_loss_factors(g.radial_gap(), gas, q, p_gap);
  row.message = "ok";
  return row;
}

LossFactorTable generate_loss_factor_table(const ValveGapGeometry& geometry,
                                           const GasProperties& gas,
                                           const LossFactorOptions& options) {
  geometry.validate();
  validate(gas);
  options.validate();
  LossFactorTable table;
  table.geometry = geometry;
  table.gas = gas;
  const int n = static_cast<int>(options.gap_heights.size());
  table.rows.resize(n);
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();

  // Each iteration owns its row and its solver: no shared scratch.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    LossFactorRow& row = table.rows[i];
    row.gap_height = options.gap_heights[i];
    ValveGapGeometry g = geometry;
    g.gap_height = row.gap_height;
    try {
      row = loss_factor_row(solve_valve_gap_flow(g, gas, options.pressure_drops, options.flow), g,
                            gas);
    } catch (const std::exception& e) {  // keep the other rows; this one says why
      row.message = e.what();
      row.failed_points = static_cast<int>(options.pressure_drops.size());
    }
  }
  table.complete = true;
  for (const LossFactorRow& r : table.rows)
    table.complete = table.complete && r.failed_points == 0 && r.message == "ok";
  return table;
}

}  // namespace microcomp::cfd
