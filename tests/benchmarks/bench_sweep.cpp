// A design study across MPI ranks: 64 points of the diaphragm and the lumped
// compressor (the built-in device with a plate-model valve; the Navier-Stokes
// and valve fluid-structure stages skipped), run by `mpirun -np R microcomp
// sweep` on R = 1 and 2 ranks, one point at a time per rank. Reported: the
// wall time, the speed-up of 2 ranks over 1, and the overhead of the store,
// MPI and process start: 1 - (sum of the points' own wall times) / (R x wall).
// Run: build/tests/benchmarks/bench_sweep (about 16 min on 2 cores).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "microcomp/pipeline/csv.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kPoints = 64;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

/// The study folder's inputs: a plate-model valve device and a 64-point grid.
fs::path prepare() {
  const fs::path dir = fs::temp_directory_path() / "microcomp-bench-sweep";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string device =
      replaced(slurp(fs::path(MICROCOMP_SOURCE_DIR) / "validation/devices/le-single-stage.yaml"),
               "    model: solid ", "    model: plate ");
  std::ofstream(dir / "dev.yaml") << device;
  std::ofstream(dir / "study.yaml")
      << "study: 1\nname: bench\ndevice: dev.yaml\nskip: [navier-stokes, valve-fluid-structure]\n"
         "sampling: grid\nvary:\n  - path: diaphragm.layers[0].thickness\n"
         "    range: {from: 0.15 mm, to: 0.3 mm, count: "
      << kPoints << "}\noutputs: [performance.max_pressure_rise, performance.max_flow]\n";
  return dir;
}

void BM_SweepRanks(benchmark::State& state) {
  const int ranks = static_cast<int>(state.range(0));
  const fs::path dir = prepare();
  double wall = 0.0, point_seconds = 0.0;
  for (auto _ : state) {
    fs::remove_all(dir / "out");
    const std::string cmd = "cd '" + dir.string() +
                            "' && " MICROCOMP_MPIEXEC " --allow-run-as-root --oversubscribe -np " +
                            std::to_string(ranks) +
                            " '" MICROCOMP_EXE
                            "' sweep study.yaml -o out --threads 1 -q > /dev/null";
    const auto t0 = std::chrono::steady_clock::now();
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError("the sweep failed");
      return;
    }
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto table = microcomp::pipeline::CsvTable::load((dir / "out/study.csv").string());
    point_seconds = 0.0;
    for (std::size_t r = 0; r < table.rows(); ++r) point_seconds += table.number(r, "wall_seconds");
    state.SetIterationTime(wall);
  }
  state.counters["points"] = kPoints;
  state.counters["seconds_per_point"] = wall / kPoints;
  state.counters["overhead"] = 1.0 - point_seconds / (ranks * wall);
}

}  // namespace

BENCHMARK(BM_SweepRanks)->Arg(1)->Arg(2)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
