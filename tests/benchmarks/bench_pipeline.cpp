// Pipeline-level benchmarks:
//  - the lumped calibration behind `microcomp fit performance` on the fabricated
//    single stage's measured end points, with stroke and k_v free (beta fixed at
//    2.45);
//  - the valve transient through its ring-down as extract runs it: planform FE,
//    6 modes, the 7 kPa step on the seat-land film, and the damped-sinusoid fit;
//  - the program refusing an output location that cannot hold the result
//    (`extract -o FILE`) and a device missing lumped inputs: the whole process,
//    from start to exit 2, which shows the checks come before any computation.
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "microcomp/lumped/performance.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/fit_command.hpp"
#include "microcomp/pipeline/simulate.hpp"
#include "microcomp/pipeline/valve_coupling.hpp"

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

static void BM_ValveRingDownDefaultDevice(benchmark::State& state) {
  const mp::Device device = mp::default_device();
  double zeta = 0.0, frequency = 0.0;
  int steps = 0, film_vertices = 0, plate_dofs = 0;
  for (auto _ : state) {
    const mp::ValveStructure structure(device, device.valves.front());
    const mp::ValveRingDown rd = mp::valve_ring_down(device, structure);
    zeta = rd.fit.damping_ratio.value;
    frequency = rd.fit.natural_frequency.value;
    steps = rd.transient.steps;
    film_vertices = structure.film().mesh.vertex_count();
    plate_dofs = structure.dof_count();
    benchmark::DoNotOptimize(rd);
  }
  state.counters["zeta"] = zeta;
  state.counters["f_Hz"] = frequency;
  state.counters["steps"] = steps;
  state.counters["film_vertices"] = film_vertices;
  state.counters["plate_dofs"] = plate_dofs;
}
BENCHMARK(BM_ValveRingDownDefaultDevice)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

/// Runs the program with `args` in a fresh folder prepared by `prepare`, once per
/// iteration, and reports its exit code.
template <typename Prepare>
void time_program(benchmark::State& state, const std::string& tag, Prepare prepare,
                  const std::string& args) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("microcomp-bench-" + tag + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  prepare(dir);
  const std::string cmd =
      "cd '" + dir.string() + "' && '" MICROCOMP_EXE "' " + args + " >/dev/null 2>&1";
  int exit_code = -1;
  for (auto _ : state) {
    const int status = std::system(cmd.c_str());
    exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  state.counters["exit_code"] = exit_code;
  std::filesystem::remove_all(dir);
}

static void BM_ExtractRefusesAFileAsOutput(benchmark::State& state) {
  time_program(
      state, "refuse",
      [](const std::filesystem::path& dir) {
        std::ofstream(dir / "notes.txt") << "a file the user keeps";
      },
      "extract -o notes.txt");
}
BENCHMARK(BM_ExtractRefusesAFileAsOutput)->Unit(benchmark::kMillisecond)->UseRealTime();

// A device whose valve has no planform and lacks three lumped values: the one
// error naming all three, from start to exit 2, before any solver runs.
static void BM_ExtractNamesMissingLumpedInputs(benchmark::State& state) {
  time_program(
      state, "missing",
      [](const std::filesystem::path& dir) {
        std::ifstream in(std::string(MICROCOMP_SOURCE_DIR) +
                         "/validation/devices/le-single-stage.yaml");
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        text.erase(text.find("    tether:"), text.find("    lumped:") - text.find("    tether:"));
        for (const std::string key :
             {"      stiffness:", "      effective_mass:", "      damping_ratio:"})
          text.replace(text.find(key), key.size(), "      # removed:");
        std::ofstream(dir / "missing.yaml") << text;
      },
      "extract missing.yaml -o out");
}
BENCHMARK(BM_ExtractNamesMissingLumpedInputs)->Unit(benchmark::kMillisecond)->UseRealTime();

// The built-in device's lumped model as extract derives it (diaphragm modes,
// valves, gaps), built once outside the timing.
namespace {
microcomp::lumped::Compressor derived_compressor(const mp::Device& device) {
  mp::SimulateOptions so;
  so.cycles = 1;
  so.samples_per_cycle = 8;
  so.quiet = true;
  so.navier_stokes = false;
  return mp::run_simulate(device, so).compressor;
}

const microcomp::lumped::Compressor& built_in_compressor() {
  static const microcomp::lumped::Compressor c = derived_compressor(mp::default_device());
  return c;
}

/// The same device with the kinematic constant stroke of the dynamic model's size.
microcomp::lumped::Compressor kinematic(microcomp::lumped::Compressor c) {
  for (auto& s : c.stages) {
    s.stroke_volume = 2.0 * std::abs(s.modal_electrical_compliance()) * s.drive_amplitude;
    s.stroke_model = microcomp::lumped::StrokeModel::constant;
  }
  return c;
}
}  // namespace

// One periodic operating point (zero back pressure, 5.8 kHz, cold start): the
// dynamic diaphragm (Arg 1) against the constant stroke (Arg 0).
static void BM_BuiltInOperatingPoint(benchmark::State& state) {
  const auto c = state.range(0) == 1 ? built_in_compressor() : kinematic(built_in_compressor());
  microcomp::lumped::OperatingPoint p;
  for (auto _ : state) {
    p = microcomp::lumped::solve_periodic(c, 0.0);
    benchmark::DoNotOptimize(&p);
  }
  state.counters["dynamic"] = double(state.range(0));
  state.counters["cycles"] = p.cycles;
  state.counters["steps_per_cycle"] = double(p.stats.steps) / p.cycles;
}
BENCHMARK(BM_BuiltInOperatingPoint)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The 16-point performance curve of the built-in device (dynamic diaphragm),
// zero to 5 kPa, on the OpenMP default thread count.
static void BM_BuiltInPerformanceCurve16(benchmark::State& state) {
  const auto& c = built_in_compressor();
  std::vector<double> bps;
  for (int i = 0; i < 16; ++i) bps.push_back(i * 5000.0 / 15.0);
  std::vector<microcomp::lumped::OperatingPoint> pts;
  for (auto _ : state) {
    pts = microcomp::lumped::performance_curve(c, bps);
    benchmark::DoNotOptimize(&pts);
  }
  long cycles = 0;
  for (const auto& p : pts) cycles += p.cycles;
  state.counters["cycles_per_point"] = double(cycles) / pts.size();
}
BENCHMARK(BM_BuiltInPerformanceCurve16)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The fabricated two-stage device with stage 2 at `stage2_frequency` (Hz): one
/// operating point at zero back pressure from a cold start.
static void two_stage_operating_point(benchmark::State& state, double stage2_frequency) {
  static const microcomp::lumped::Compressor device = derived_compressor(
      mp::load_device(std::string(MICROCOMP_SOURCE_DIR) + "/validation/devices/le-two-stage.yaml"));
  microcomp::lumped::Compressor c = device;
  c.stages[1].frequency = stage2_frequency;
  microcomp::lumped::OperatingPoint p;
  for (auto _ : state) {
    p = microcomp::lumped::solve_periodic(c, 0.0);
    benchmark::DoNotOptimize(&p);
  }
  // strokes of stage 1: counted as such when quasi-periodic, else common periods
  state.counters["strokes"] =
      p.averaging_time > 0.0 ? p.cycles : p.cycles * p.cycle_period * c.stages[0].frequency;
  state.counters["converged"] = p.converged ? 1.0 : 0.0;
  state.counters["sccm"] = p.outlet_mass_flow / 2.15483e-8;
}

// At its 4.8 / 5.26 kHz drives: periodic over whole common periods (50 ms, 240
// strokes of stage 1).
static void BM_TwoStageUnrelatedFrequencies(benchmark::State& state) {
  two_stage_operating_point(state, 5260.0);
}
BENCHMARK(BM_TwoStageUnrelatedFrequencies)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// Stage 2 at 5.2613 kHz: no common period, so the operating point is a running
// mean over windows of 20 strokes (quasi-periodic).
static void BM_TwoStageNoCommonPeriod(benchmark::State& state) {
  two_stage_operating_point(state, 5261.3);
}
BENCHMARK(BM_TwoStageNoCommonPeriod)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
