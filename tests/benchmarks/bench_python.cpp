// The Python module's overhead on the lumped solves: the same loop of 100
// operating points of the built-in device (back pressures 0, 50, ..., 4950 Pa,
// cold starts, one thread) once in C++ and once from Python through the module,
// on the same lumped model as extract builds it (Reynolds-theory loss factors,
// built once outside the timing). The interpreter is embedded, so both run in one process;
// BM_LumpedLoopPythonOverCpp runs them in turn and gives their ratio.
#include <benchmark/benchmark.h>
#include <pybind11/embed.h>

#include <chrono>
#include <functional>
#include <vector>

#include "microcomp/lumped/compressor.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/progress.hpp"
#include "microcomp/pipeline/stages.hpp"

namespace py = pybind11;
namespace mp = microcomp::pipeline;
namespace ml = microcomp::lumped;

namespace {

constexpr int kPoints = 100;
constexpr double kBackPressureStep = 50.0;  // Pa

const ml::Compressor& built_in_model() {
  static const ml::Compressor model = [] {
    mp::Progress quiet(false);
    mp::ExtractOptions o;
    o.plots = false;
    o.navier_stokes = false;
    return mp::derive_lumped_model(mp::default_device(), o, quiet).compressor;
  }();
  return model;
}

/// The C++ loop: the number of cycles integrated (the same for both loops).
double cpp_loop(const ml::Compressor& model) {
  double cycles = 0.0;
  for (int i = 0; i < kPoints; ++i)
    cycles += ml::solve_periodic(model, kBackPressureStep * i).cycles;
  return cycles;
}

/// The same loop written in Python against the module.
py::object python_loop() {
  py::module_::import("sys").attr("path").attr("insert")(0, MICROCOMP_PYTHON_DIR);
  py::dict scope;
  py::exec(R"(
import microcomp
model = microcomp.lumped_model(microcomp.default_device(), navier_stokes=False)
def loop(points, step):
    cycles = 0
    for i in range(points):
        cycles += microcomp.operating_point(model, step * i).cycles
    return cycles
)",
           scope);
  return scope["loop"];
}

double seconds_of(const std::function<double()>& run, double& cycles) {
  const auto t0 = std::chrono::steady_clock::now();
  cycles = run();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_LumpedLoopCpp(benchmark::State& state) {
  const ml::Compressor& model = built_in_model();
  double cycles = 0.0;
  for (auto _ : state) {
    cycles = cpp_loop(model);
    benchmark::DoNotOptimize(&cycles);
  }
  state.counters["cycles"] = cycles;
}
BENCHMARK(BM_LumpedLoopCpp)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);

void BM_LumpedLoopPython(benchmark::State& state) {
  const py::object loop = python_loop();
  double cycles = 0.0;
  for (auto _ : state) {
    cycles = loop(kPoints, kBackPressureStep).cast<double>();
    benchmark::DoNotOptimize(&cycles);
  }
  state.counters["cycles"] = cycles;  // the same as the C++ loop's: the same solves
}
BENCHMARK(BM_LumpedLoopPython)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);

/// Both loops in turn, the order alternating, so that a drift of the machine's
/// speed (a shared virtual machine's) falls on both alike. The iteration time is
/// the Python loop's; python_over_cpp is the ratio of their summed times.
void BM_LumpedLoopPythonOverCpp(benchmark::State& state) {
  const ml::Compressor& model = built_in_model();
  const py::object loop = python_loop();
  double cpp_seconds = 0.0, python_seconds = 0.0, cycles_cpp = 0.0, cycles_python = 0.0;
  bool cpp_first = true;
  for (auto _ : state) {
    const auto run_cpp = [&] { return seconds_of([&] { return cpp_loop(model); }, cycles_cpp); };
    const auto run_python = [&] {
      return seconds_of([&] { return loop(kPoints, kBackPressureStep).cast<double>(); },
                        cycles_python);
    };
    double t_cpp = 0.0, t_python = 0.0;
    if (cpp_first) {
      t_cpp = run_cpp();
      t_python = run_python();
    } else {
      t_python = run_python();
      t_cpp = run_cpp();
    }
    cpp_first = !cpp_first;
    cpp_seconds += t_cpp;
    python_seconds += t_python;
    state.SetIterationTime(t_python);
  }
  state.counters["cpp_ms"] = 1e3 * cpp_seconds / state.iterations();
  state.counters["python_ms"] = 1e3 * python_seconds / state.iterations();
  state.counters["python_over_cpp"] = python_seconds / cpp_seconds;
  state.counters["same_solves"] = cycles_cpp == cycles_python ? 1.0 : 0.0;
}
BENCHMARK(BM_LumpedLoopPythonOverCpp)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(6);

}  // namespace

int main(int argc, char** argv) {
  py::scoped_interpreter interpreter;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
