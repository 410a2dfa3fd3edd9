// fem benchmarks (Google Benchmark). Budgets: a full diaphragm characterization
// (static, 5 modes, 400-point sweep) at the default mesh under 50 ms, so extract
// stays interactive; the FE solve cost growing about linearly with the element
// count up to 1e5 (a banded factorisation would grow faster); the built-in valve
// (k_v + 6 modes) under 2 s on the production plate and under 60 s on the solid
// reference at its default mesh.
#include <benchmark/benchmark.h>

#include <cmath>

#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/clpt.hpp"
#include "microcomp/fem/planform_plate.hpp"
#include "microcomp/fem/valve_plate.hpp"

namespace mf = microcomp::fem;
namespace mm = microcomp::meshes;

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

// Planform (DKT + LST triangle) plate: the seed piezo disc meshed as concentric
// discs (7.5 / 10 mm) with about 1e5 free DOFs at element_size = 10 mm / 34.
// Budget: assembly + factorisation + one solve under 5 s on 2 cores.
namespace planform {

mf::PlanformPlateModel seed_disc_model(double divisions) {
  microcomp::meshes::PlanformMeshOptions o;
  o.element_size = 10e-3 / divisions;
  return mf::concentric_laminate_model(mf::seed_piezo_disc(), o);
}

mf::PlanformLoad drive_and_pressure() {
  mf::PlanformLoad load;
  load.layer_voltage = {{mf::seed_piezo_disc().layers[1].name, 60.0}};
  load.region_pressure = {{0, 5e3}, {1, 5e3}};
  return load;
}

// Assembly of K and M alone (unconstrained, all DOFs).
void BM_PlanformAssemble(benchmark::State& state) {
  const mf::PlanformPlateModel model = seed_disc_model(static_cast<double>(state.range(0)));
  for (auto _ : state) {
    const mf::PlanformMatrices m = mf::assemble_planform_matrices(model);
    benchmark::DoNotOptimize(m.stiffness.nonZeros());
  }
  state.counters["triangles"] = model.mesh.triangle_count();
}
BENCHMARK(BM_PlanformAssemble)->Arg(34)->Unit(benchmark::kMillisecond);

// PlanformPlate construction: assembly of K, M on the free DOFs + CHOLMOD factorisation.
void BM_PlanformAssembleAndFactor(benchmark::State& state) {
  const mf::PlanformPlateModel model = seed_disc_model(static_cast<double>(state.range(0)));
  int dofs = 0;
  for (auto _ : state) {
    const mf::PlanformPlate plate(model);
    dofs = plate.dof_count();
    benchmark::DoNotOptimize(dofs);
  }
  state.counters["dofs"] = dofs;
}
BENCHMARK(BM_PlanformAssembleAndFactor)->Arg(34)->Unit(benchmark::kMillisecond);

// Load vector + one solve on the reused factor.
void BM_PlanformSolve(benchmark::State& state) {
  const mf::PlanformPlate plate(seed_disc_model(static_cast<double>(state.range(0))));
  const mf::PlanformLoad load = drive_and_pressure();
  for (auto _ : state) benchmark::DoNotOptimize(plate.solve_static(load).w.data());
  state.counters["dofs"] = plate.dof_count();
}
BENCHMARK(BM_PlanformSolve)->Arg(34)->Unit(benchmark::kMillisecond);

// The whole static problem from mesh to solution: mesh + assemble + factor + solve.
void BM_PlanformStaticFromMesh(benchmark::State& state) {
  int dofs = 0;
  for (auto _ : state) {
    const mf::PlanformPlate plate(seed_disc_model(static_cast<double>(state.range(0))));
    benchmark::DoNotOptimize(plate.solve_static(drive_and_pressure()).w.data());
    dofs = plate.dof_count();
  }
  state.counters["dofs"] = dofs;
}
BENCHMARK(BM_PlanformStaticFromMesh)->Arg(34)->Unit(benchmark::kMillisecond);

// The built-in device's valve (validation/devices/le-single-stage.yaml): r2 0.8 mm,
// r1 0.5 mm, 100 um SU-8, three Z-folded arms 0.163 mm wide; k_v and 6 classified
// modes from the planform (meshing included), on each structural model.
void BM_BuiltInValve(benchmark::State& state) {
  const double w = 0.163e-3;
  const auto valve = mm::TetheredValvePlanform::symmetric(
      0.8e-3, 0.5e-3, 3, {{0.25e-3, w, 0.0}, {1.2e-3, w, 90.0}, {0.25e-3, w, -90.0}});
  mf::ValvePlateOptions o;
  o.model = static_cast<mf::ValveStructureModel>(state.range(0));  // each on its own mesh
  double k = 0.0;
  int dofs = 0;
  for (auto _ : state) {
    const auto c = mf::characterize_valve_plate(valve, {4.02e9, 0.22, 1145.0}, 100e-6, o);
    k = c.stiffness;
    dofs = c.dof_count;
  }
  state.counters["k_v_N_per_m"] = k;
  state.counters["dofs"] = dofs;
  state.SetLabel(mf::to_string(o.model));
}
BENCHMARK(BM_BuiltInValve)
    ->Arg(static_cast<int>(mf::ValveStructureModel::coarse_solid))
    ->Arg(static_cast<int>(mf::ValveStructureModel::plate))
    ->Arg(static_cast<int>(mf::ValveStructureModel::solid))
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace planform
