// meshes benchmarks (Google Benchmark). Target: the default-like tethered valve
// (r2 = 0.8 mm, r1 = 0.5 mm, 3 arms of 0.25 + 1.2 + 0.25 mm, 0.1 mm wide) meshed
// at the automatic size in well under 1 s. Counters: triangles, vertices, the
// smallest angle and the relative area deficit against the analytic area.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "microcomp/meshes/planform.hpp"

namespace mm = microcomp::meshes;

namespace {

// The built-in device's valve (validation/devices/le-single-stage.yaml).
constexpr double kArmWidth = 0.127e-3;

mm::TetheredValvePlanform default_valve() {
  const double w = kArmWidth;
  return mm::TetheredValvePlanform::symmetric(
      0.8e-3, 0.5e-3, 3, {{0.25e-3, w, 0.0}, {1.2e-3, w, 90.0}, {0.25e-3, w, -90.0}});
}

// Disc + 3 arms: w * centreline length per arm plus the root sliver between the
// flat root end and the rim arc (see test_planform.cpp).
double default_valve_area() {
  const double r = 0.8e-3, w = kArmWidth, h = 0.5 * w;
  const double sliver = 2 * h * r - (h * std::sqrt(r * r - h * h) + r * r * std::asin(h / r));
  return std::numbers::pi * r * r + 3 * (w * 1.7e-3 + sliver);
}

void report(benchmark::State& state, const mm::TriangleMesh& m, double exact_area) {
  const mm::MeshQuality q = mm::mesh_quality(m);
  state.counters["triangles"] = q.triangles;
  state.counters["vertices"] = q.vertices;
  state.counters["min_angle_deg"] = q.min_angle_degrees;
  if (exact_area > 0) state.counters["area_deficit_rel"] = (exact_area - q.area) / exact_area;
}

// state.range(0): element size in units of 0.1 um (0 = automatic, 40 um; 200 = 20 um).
void BM_MeshTetheredValve(benchmark::State& state) {
  const auto v = default_valve();
  mm::PlanformMeshOptions o;
  o.element_size = state.range(0) * 1e-7;
  mm::TriangleMesh m;
  for (auto _ : state) {
    m = mm::mesh_tethered_valve(v, o);
    benchmark::DoNotOptimize(m.triangles.data());
  }
  report(state, m, default_valve_area());
  state.SetLabel("validate + domain + CDT + Delaunay refinement");
}
BENCHMARK(BM_MeshTetheredValve)->Arg(0)->Arg(200)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_ExtractSeatLand(benchmark::State& state) {
  const mm::TriangleMesh m = mm::mesh_tethered_valve(default_valve());
  for (auto _ : state) {
    const mm::SubMesh s = mm::extract_submesh(m, {mm::valve_regions::seat_land});
    benchmark::DoNotOptimize(s.mesh.triangles.data());
  }
}
BENCHMARK(BM_ExtractSeatLand)->Unit(benchmark::kMillisecond);

void BM_MeshDiaphragmDiscs(benchmark::State& state) {
  const std::vector<double> radii{7.5e-3, 10e-3};
  mm::TriangleMesh m;
  for (auto _ : state) {
    m = mm::mesh_concentric_discs(radii);
    benchmark::DoNotOptimize(m.triangles.data());
  }
  report(state, m, std::numbers::pi * 1e-4);
}
BENCHMARK(BM_MeshDiaphragmDiscs)->Unit(benchmark::kMillisecond);

}  // namespace
