// cfd benchmarks: the default loss-factor table (8 heights x 8 pressure drops,
// Table 3-6 geometry; every point to 0.2 %), against
// the same table on one mesh without an estimate, and the time of one valve
// Navier-Stokes point against the mesh size. Prints the regenerated table.
// The 7 kPa valve transient (modal plate + squeeze film) through its ring-down.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "../cfd/synthetic_valve_basis.hpp"
#include "microcomp/cfd/loss_factors.hpp"
#include "microcomp/cfd/navier_stokes.hpp"
#include "microcomp/cfd/valve_fsi.hpp"
#include "microcomp/core/memory.hpp"

namespace cfd = microcomp::cfd;

// As `microcomp loss-factors` runs: the threads share one heap (set before any
// thread starts, core/memory.hpp).
static const bool kOneHeap = microcomp::share_one_heap_between_threads();

static void BM_DefaultLossFactorTable(benchmark::State& state) {
  const cfd::ValveFlowGeometry geometry;  // Table 3-6
  const microcomp::physics::Gas air;
  cfd::LossFactorTable table;
  cfd::LossFactorOptions options;
  options.flow.flow_tolerance = 1e-4 * static_cast<double>(state.range(0));
  for (auto _ : state) {
    table = cfd::generate_loss_factor_table(geometry, air, options);
    benchmark::DoNotOptimize(table);
  }
  int failed = 0, inaccurate = 0;
  double worst = 0.0;
  std::printf("\n h_um  maxRe  maxMa  warn failed inaccurate max_error base_vel_dofs\n");
  for (const auto& r : table.rows) {
    failed += r.failed_points;
    inaccurate += r.inaccurate_points;
    worst = std::max(worst, r.max_volume_flow_error);
    std::printf("%5.0f  %6.1f %5.3f  %d    %d      %d       %.2e    %d\n", r.gap_height * 1e6,
                r.max_reynolds, r.max_mach, r.mach_warning ? 1 : 0, r.failed_points,
                r.inaccurate_points, r.max_volume_flow_error, r.velocity_dofs);
  }
  for (const auto& r : table.rows)
    for (const auto& p : r.points)
      std::printf(
          "point h %4.0f um dp %8.1f Pa conv %d Q %.6e m^3/s err %.2e adapt %d unknowns %d "
          "gap_dp %9.2f Pa Re %7.2f Ma %.3f it %d\n",
          r.gap_height * 1e6, p.pressure_drop, p.converged ? 1 : 0, p.volume_flow,
          p.volume_flow_error, p.adaptations, p.unknowns, p.gap_pressure_drop, p.reynolds, p.mach,
          p.newton_iterations);
  state.counters["points"] = 64;
  state.counters["failed"] = failed;
  state.counters["inaccurate"] = inaccurate;
  state.counters["max_error"] = worst;
}
// Arg: the flow tolerance in units of 1e-4 (20: the default 0.2 %; 0: one mesh, no estimate).
BENCHMARK(BM_DefaultLossFactorTable)
    ->Arg(20)
    ->Arg(0)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// One point (h = 10 um, dp = 5 kPa, from rest) against elements across the gap.
static void BM_ValvePointVsMesh(benchmark::State& state) {
  cfd::ValveFlowGeometry geometry;
  geometry.gap_height = 10e-6;
  cfd::ValveFlowOptions options;
  options.mesh.elements_across_gap = static_cast<int>(state.range(0));
  options.flow_tolerance = 0.0;  // the one mesh of the argument, no adaptation
  const std::vector<double> dps = {5000.0};
  cfd::ValveFlowSweep sweep;
  for (auto _ : state) {
    sweep = cfd::solve_valve_gap_flow(geometry, microcomp::physics::Gas{}, dps, options);
    benchmark::DoNotOptimize(sweep);
  }
  state.counters["dofs"] = sweep.velocity_dofs + sweep.pressure_dofs;
  state.counters["newton"] = sweep.points[0].newton_iterations;
  state.counters["Q_m3_s"] = sweep.points[0].volume_flow;
}
BENCHMARK(BM_ValvePointVsMesh)
    ->Arg(4)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

// 7 kPa inlet step of the representative valve (r1 0.5 mm, r2 0.8 mm, h0 10 um) with the
// synthetic 6-mode basis (cfd::synthetic_valve_basis: piston 5.76 kHz, k = 473 N/m),
// 20 piston periods at dt = T/80 (1600 steps), trace kept every step: the record that
// tests/cfd/test_valve_fsi_convergence.cpp fits with fit::fit_ring_down.
// Arg: rim segments of the film mesh.
static void BM_ValveTransient7kPa(benchmark::State& state) {
  const cfd::ValveFilm film =
      cfd::annular_valve_film(0.5e-3, 0.8e-3, 10e-6, static_cast<int>(state.range(0)));
  const cfd::test::SyntheticValvePlate plate;
  const cfd::ModalBasis basis = cfd::test::synthetic_valve_basis(film, plate, 6);
  const double T = 1.0 / plate.piston_frequency;
  cfd::ValveTransientOptions o;
  o.time_step = T / 80;
  o.end_time = 20 * T;
  o.step_pressure = 7000.0;
  cfd::ValveTransient tr;
  for (auto _ : state) {
    tr = cfd::simulate_valve_transient(film, microcomp::physics::Gas{}, basis, o);
    benchmark::DoNotOptimize(tr);
  }
  double peak = 0.0;
  for (const auto& s : tr.samples) peak = std::max(peak, s.lift);
  state.counters["vertices"] = film.mesh.vertex_count();
  state.counters["triangles"] = film.mesh.triangle_count();
  state.counters["steps"] = tr.steps;
  state.counters["factorisations"] = tr.factorisations;
  state.counters["peak_lift_um"] = peak * 1e6;
  state.counters["final_Q_m3_s"] = tr.samples.back().volume_flow;
}
BENCHMARK(BM_ValveTransient7kPa)
    ->Arg(48)
    ->Arg(96)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
