// Pipeline-level benchmarks: the lumped calibration behind `microcomp fit
// performance` (issue 6 target: under 30 s on 2 cores) on the fabricated single
// stage's measured end points, with stroke and k_v free (beta fixed at 2.45).
#include <benchmark/benchmark.h>

#include <string>

#include "microcomp/pipeline/fit_command.hpp"

namespace mp = microcomp::pipeline;

static void BM_LumpedCalibrationSingleStage(benchmark::State& state) {
  mp::FitCommandArgs args;
  args.kind = "performance";
  args.data = std::string(MICROCOMP_SOURCE_DIR) +
              "/validation/examples/fit/performance_le_single_stage.csv";
  args.free = "stroke,k_v";
  int iterations = 0;
  bool converged = false;
  for (auto _ : state) {
    const auto out = mp::run_fit(args);
    iterations = out.fits.front().result.iterations;
    converged = out.fits.front().result.converged;
    benchmark::DoNotOptimize(out);
  }
  state.counters["fit_iterations"] = iterations;
  state.counters["converged"] = converged ? 1 : 0;
}
BENCHMARK(BM_LumpedCalibrationSingleStage)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
