// Fit performance budgets, measured here and not in timed tests:
// the loss-factor table fit over the 8 gap heights of Table 3-7 (20 points
// each, 1% noise) < 10 ms. Also timed: one ring-down fit (8 periods x 50
// samples) and one leak fit, for scale.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "microcomp/fit/leak.hpp"
#include "microcomp/fit/loss_factors.hpp"
#include "microcomp/fit/ring_down.hpp"

namespace mf = microcomp::fit;
namespace physics = microcomp::physics;

namespace {

const physics::RadialGapGeometry kGeometry{0.5e-3, 0.8e-3};  // Table 3-6
const physics::Gas kAir{1.983e-5, 1.225};                    // Appendix B

std::vector<mf::GapPressureFlow> table_curves() {
  const double h[] = {5e-6, 10e-6, 15e-6, 20e-6, 25e-6, 30e-6, 35e-6, 40e-6};
  const double xi1[] = {0.61, 0.97, 0.82, 0.78, 0.76, 0.59, 0.73, 0.62};   // Table 3-7
  const double xi2[] = {8.88, 7.11, 6.40, 7.11, 8.88, 9.59, 8.70, 11.37};  // Table 3-7
  std::mt19937 rng(6u);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<mf::GapPressureFlow> curves;
  for (int k = 0; k < 8; ++k) {
    mf::GapPressureFlow c{h[k], {}};
    const double q_max = 2.0 * xi1[k] *
                         physics::viscous_coefficient(kGeometry, kAir.viscosity, h[k]) /
                         (xi2[k] * physics::inertial_coefficient(kGeometry, kAir.density, h[k]));
    for (int i = 1; i <= 20; ++i) {
      const double q = q_max * i / 20.0;
      const double p = physics::loss_factor_pressure_drop(kGeometry, kAir, h[k], xi1[k], xi2[k], q);
      c.points.push_back({q, p * (1.0 + 0.01 * n01(rng))});
    }
    curves.push_back(c);
  }
  return curves;
}

void BM_LossFactorTable8Heights(benchmark::State& state) {
  const auto curves = table_curves();
  for (auto _ : state) {
    auto table = mf::fit_loss_factor_table(curves, kGeometry, kAir);
    benchmark::DoNotOptimize(table.data());
    if (!table.back().fit.converged) state.SkipWithError("loss-factor fit did not converge");
  }
  state.counters["heights"] = 8;
}
BENCHMARK(BM_LossFactorTable8Heights)->Unit(benchmark::kMillisecond);

void BM_RingDownFit(benchmark::State& state) {
  std::mt19937 rng(7u);
  std::normal_distribution<double> n01(0.0, 1.0);
  mf::RingDownRecord rec;
  for (int i = 0; i <= 400; ++i) {
    const double t = i / (4000.0 * 50);
    rec.time.push_back(t);
    rec.displacement.push_back(mf::damped_sinusoid(t, 10e-6, 0.095, 4000.0, 0.3, 2e-6) +
                               0.01 * 10e-6 * n01(rng));
  }
  for (auto _ : state) {
    auto r = mf::fit_ring_down(rec);
    benchmark::DoNotOptimize(r.damping_ratio.value);
    if (!r.fit.converged) state.SkipWithError("ring-down fit did not converge");
  }
}
BENCHMARK(BM_RingDownFit)->Unit(benchmark::kMillisecond);

void BM_LeakFit(benchmark::State& state) {
  std::vector<mf::LeakPoint> pts;
  for (int i = 1; i <= 20; ++i) pts.push_back({500.0 * i, 5.3e-11 * 500.0 * i * (1.0 + 1e-3 * i)});
  for (auto _ : state) {
    auto r = mf::fit_leak(pts);
    benchmark::DoNotOptimize(r.beta.value);
  }
}
BENCHMARK(BM_LeakFit)->Unit(benchmark::kMicrosecond);

}  // namespace
