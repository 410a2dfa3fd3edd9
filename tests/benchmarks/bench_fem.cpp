// fem benchmarks (Google Benchmark). Targets (issue 3): a full diaphragm
// characterization (static, 5 modes, 400-point sweep) at the default mesh under
// 50 ms; the FE solve cost growing about linearly with the element count up to 1e5.
#include <benchmark/benchmark.h>

#include <cmath>

#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/clpt.hpp"

namespace mf = microcomp::fem;

namespace {

void BM_CharacterizeSeedDisc(benchmark::State& state) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  mf::DiaphragmOptions o;  // default mesh, 5 modes, 400 points, 10 V, zeta 0.02
  o.pressure = 2e3;
  for (auto _ : state) {
    const auto c = mf::characterize_diaphragm(lam, o);
    benchmark::DoNotOptimize(c.response.center_deflection.data());
  }
  state.SetLabel("assemble + factor + C_P/C_E + CLPT + 5 modes + 400-point sweep");
}
BENCHMARK(BM_CharacterizeSeedDisc)->Unit(benchmark::kMillisecond);

void BM_ClptStrokeCoefficients(benchmark::State& state) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  for (auto _ : state) benchmark::DoNotOptimize(mf::clpt_stroke_coefficients(lam));
}
BENCHMARK(BM_ClptStrokeCoefficients)->Unit(benchmark::kMicrosecond);

// Mesh, assemble, CHOLMOD factorisation and one static solve (voltage + pressure)
// of the seed disc with state.range(0) elements in total. Counter rel_err_vs_clpt:
// the FE error against the closed form (h^4 discretisation error at the small sizes,
// round-off growing like (Ro/h)^2 at the large ones; see axisymmetric_plate.hpp).
void BM_FeStaticSolve(benchmark::State& state) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  mf::PlateFeOptions o;
  o.mesh.elements_per_region = static_cast<int>(state.range(0) / 2);  // two regions
  mf::PlateLoad load = mf::voltage_load(lam, 60.0);
  load.pressure = 5e3;
  double w0 = 0.0;
  for (auto _ : state) {
    const mf::AxisymmetricPlate fe(lam, o);
    w0 = fe.solve_static(load).center_deflection;
    benchmark::DoNotOptimize(w0);
  }
  state.SetComplexityN(state.range(0));
  const double ref = mf::solve_clpt(lam, load).center_deflection();
  state.counters["rel_err_vs_clpt"] = std::abs(w0 / ref - 1.0);
}
BENCHMARK(BM_FeStaticSolve)
    ->Arg(32)
    ->Arg(100)
    ->Arg(300)
    ->Arg(1000)
    ->Arg(3000)
    ->Arg(10000)
    ->Arg(30000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

// Solve only (factorisation reused), the cost of each extra load case.
void BM_FeResolve(benchmark::State& state) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  mf::PlateFeOptions o;
  o.mesh.elements_per_region = static_cast<int>(state.range(0) / 2);
  const mf::AxisymmetricPlate fe(lam, o);
  const mf::PlateLoad load = mf::voltage_load(lam, 60.0);
  for (auto _ : state) benchmark::DoNotOptimize(fe.solve_static(load).center_deflection);
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_FeResolve)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

}  // namespace
