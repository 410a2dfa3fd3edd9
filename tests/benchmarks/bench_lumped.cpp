// Lumped solver performance budgets, measured here and not in timed
// tests: one maximum-pressure search (single stage, 1 kHz, periodic states
// converged) < 0.1 s; a 16-point performance curve < 0.3 s on 2 cores.
// Counters: RHS evaluations per cycle (incl. the difference-quotient Jacobian),
// cycles per periodic solve, steps per cycle.
#include <benchmark/benchmark.h>

#include <vector>

#include "microcomp/lumped/compressor.hpp"
#include "microcomp/lumped/performance.hpp"

namespace ml = microcomp::lumped;

namespace {

ml::Compressor single_stage_1khz() {
  ml::Compressor c;  // Appendix B valve, V_s = 3e-9, V_d = 1e-8 m^3
  ml::Stage s;
  s.frequency = 1000.0;
  c.stages = {s};
  return c;
}

void BM_MaxPressureSearch(benchmark::State& state) {
  const ml::Compressor c = single_stage_1khz();
  ml::MaxPressureResult r;
  for (auto _ : state) {
    r = ml::max_pressure_rise(c);
    benchmark::DoNotOptimize(&r);  // not the double itself: "+m,r" on a double mangles it
  }
  state.counters["max_rise_kPa"] = r.max_pressure_rise / 1000.0;
  state.counters["converged"] = r.converged ? 1.0 : 0.0;
  state.counters["evaluations"] = r.evaluations;
  state.counters["cycles_per_point"] = double(r.total_cycles) / r.evaluations;
  state.counters["rhs_per_cycle"] = double(r.stats.rhs_evaluations) / r.total_cycles;
  state.counters["steps_per_cycle"] = double(r.stats.steps) / r.total_cycles;
}
BENCHMARK(BM_MaxPressureSearch)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PerformanceCurve16(benchmark::State& state) {
  const ml::Compressor c = single_stage_1khz();
  std::vector<double> bps;
  for (int i = 0; i < 16; ++i) bps.push_back(i * 44000.0 / 15.0);
  const int threads = static_cast<int>(state.range(0));
  std::vector<ml::OperatingPoint> pts;
  for (auto _ : state) {
    pts = ml::performance_curve(c, bps, {}, threads);
    benchmark::DoNotOptimize(&pts);
  }
  long cycles = 0, rhs = 0, steps = 0;
  for (const auto& p : pts) {
    cycles += p.cycles;
    rhs += p.stats.rhs_evaluations;
    steps += p.stats.steps;
  }
  state.counters["threads"] = threads;
  state.counters["cycles_per_point"] = double(cycles) / pts.size();
  state.counters["rhs_per_cycle"] = double(rhs) / cycles;
  state.counters["steps_per_cycle"] = double(steps) / cycles;
}
BENCHMARK(BM_PerformanceCurve16)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
