// Loss-factor table generator: Navier-Stokes sweeps per height (OpenMP), fit of
// Eq. 3-22 and the loss factors of Eq. 3-23/3-24.
#include "microcomp/cfd/loss_factors.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numeric>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"

namespace microcomp::cfd {
void LossFactorOptions::validate() const {
  MICROCOMP_REQUIRE(!gap_heights.empty(), "options.gap_heights", "is empty");
  MICROCOMP_REQUIRE(!pressure_drops.empty(), "options.pressure_drops", "is empty");
  for (std::size_t k = 0; k < gap_heights.size(); ++k)
    MICROCOMP_REQUIRE(std::isfinite(gap_heights[k]) && gap_heights[k] > 0.0,
                      "options.gap_heights[" + std::to_string(k) + "]",
                      "must be > 0 m, got " + format_number(gap_heights[k]));
  for (std::size_t k = 0; k < pressure_drops.size(); ++k)
    MICROCOMP_REQUIRE(std::isfinite(pressure_drops[k]) && pressure_drops[k] > 0.0,
                      "options.pressure_drops[" + std::to_string(k) + "]",
                      "must be > 0 Pa, got " + format_number(pressure_drops[k]));
  MICROCOMP_REQUIRE(
      pressure_drops.size() >= 2, "options.pressure_drops",
      "a loss-factor fit (Eq. 3-22, two coefficients) needs at least 2 pressure drops, got " +
          std::to_string(pressure_drops.size()));
  MICROCOMP_REQUIRE(std::is_sorted(pressure_drops.begin(), pressure_drops.end()),
                    "options.pressure_drops",
                    "must be increasing (continuation runs from low to high drops)");
  MICROCOMP_REQUIRE(threads >= 0, "options.threads", "must be >= 0");
  flow.validate();
}

LossFactorRow loss_factor_row(const ValveFlowSweep& sweep, double gap_height) {
  LossFactorRow row;
  row.gap_height = gap_height;
  row.points = sweep.points;
  row.mesh_quality = sweep.mesh_quality;
  row.velocity_dofs = sweep.velocity_dofs;
  row.pressure_dofs = sweep.pressure_dofs;
  for (const ValveFlowPoint& pt : row.points) {
    if (!pt.converged) {
      ++row.failed_points;
      continue;
    }
    ++row.converged_points;
    if (!pt.accurate) ++row.inaccurate_points;
    if (std::isfinite(pt.volume_flow_error))
      row.max_volume_flow_error = std::max(row.max_volume_flow_error, pt.volume_flow_error);
    row.max_reynolds = std::max(row.max_reynolds, pt.reynolds);
    row.max_mach = std::max(row.max_mach, pt.mach);
    row.mach_warning = row.mach_warning || pt.mach_warning;
    row.reynolds_warning = row.reynolds_warning || pt.reynolds_warning;
  }
  row.message = "ok";
  return row;
}

LossFactorTable generate_loss_factor_table(const ValveFlowGeometry& geometry,
                                           const physics::Gas& gas,
                                           const LossFactorOptions& options) {
  geometry.validate();
  gas.validate();
  options.validate();
  LossFactorTable table;
  table.geometry = geometry;
  table.gas = gas;
  const int n = static_cast<int>(options.gap_heights.size());
  table.rows.resize(n);
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  ValveFlowOptions flow = options.flow;
  const int total = n * static_cast<int>(options.pressure_drops.size());
  int done = 0;
  if (options.on_point) {
    flow.point_done = [&options, &done, total, outer = options.flow.point_done] {
      if (outer) outer();
#pragma omp critical(microcomp_loss_factor_progress)
      options.on_point(++done, total);
    };
  }

  // Each iteration owns its row and its solver: no shared scratch. The widest
  // gaps (highest Reynolds number, most mesh adaptations) start first, so the
  // threads finish together.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return options.gap_heights[a] > options.gap_heights[b]; });
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int j = 0; j < n; ++j) {
    const int i = order[j];
    LossFactorRow& row = table.rows[i];
    row.gap_height = options.gap_heights[i];
    ValveFlowGeometry g = geometry;
    g.gap_height = row.gap_height;
    try {
      row =
          loss_factor_row(solve_valve_gap_flow(g, gas, options.pressure_drops, flow), g.gap_height);
    } catch (const std::exception& e) {  // keep the other rows; this one says why
      row.message = e.what();
      row.failed_points = static_cast<int>(options.pressure_drops.size());
    }
  }
  table.complete = true;
  for (const LossFactorRow& r : table.rows)
    table.complete = table.complete && r.failed_points == 0 && r.message == "ok";
  table.accurate = table.complete;
  for (const LossFactorRow& r : table.rows)
    table.accurate = table.accurate && r.inaccurate_points == 0;
  return table;
}

}  // namespace microcomp::cfd
