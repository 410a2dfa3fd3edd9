// Valve-gap Navier-Stokes on Table 3-6's geometry: the mesh resolves the gap,
// the lubrication limit (h = 5 um, Re < 1) matches the Reynolds solution, the
// flow is conserved, the field is written as VTU, bad input is rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <vector>

#include "microcomp/cfd/navier_stokes.hpp"
#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/radial_reynolds.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/vtu.hpp"

namespace cfd = microcomp::cfd;
namespace mm = microcomp::meshes;

namespace {
const microcomp::physics::Gas kAir{};  // mu = 1.983e-5 Pa s, rho = 1.225 kg/m^3 (Appendix B)

cfd::ValveFlowGeometry table_3_6(double h) {
  cfd::ValveFlowGeometry g;  // r1 = 0.5 mm, r2 = 0.8 mm, t_v = 100 um
  g.gap_height = h;
  return g;
}
}  // namespace

TEST(ValveGapMesh, AtLeastEightElementsAcrossTheGap) {
  for (double h : {5e-6, 40e-6}) {
    const cfd::ValveFlowGeometry g = table_3_6(h);
    const mm::TriangleMesh m = cfd::make_valve_gap_mesh(g);
    // Triangles crossed by the vertical line r = (r1 + r2)/2 inside the gap.
    const double rc = 0.5 * (g.hole_radius + g.plate_radius) + 1.234e-9;
    int crossed = 0;
    double max_edge = 0;
    for (int t = 0; t < m.triangle_count(); ++t) {
      if (m.triangle_region[t] != cfd::valve_region_gap) continue;
      const auto& v = m.triangles[t];
      double lo = 1e9, hi = -1e9;
      for (int i = 0; i < 3; ++i) {
        lo = std::min(lo, m.vertices[v[i]].x), hi = std::max(hi, m.vertices[v[i]].x);
        const auto a = m.vertices[v[i]], b = m.vertices[v[(i + 1) % 3]];
        max_edge = std::max(max_edge, std::hypot(a.x - b.x, a.y - b.y));
      }
      if (lo < rc && rc < hi) ++crossed;
    }
    const mm::MeshQuality q = mm::mesh_quality(m);
    std::printf(
        "h = %g um: %d triangles, %d vertices, min angle %.1f deg, %d triangles across the gap\n",
        h * 1e6, q.triangles, q.vertices, q.min_angle_degrees, crossed);
    EXPECT_GE(crossed, 8);  // the mesher's guarantee: elements_across_gap = 8
    // Size bound h / elements_across_gap in z, times the radial stretch in r.
    EXPECT_LE(max_edge, 4.0 * h / 8 * (1 + 1e-9));
  }
}

TEST(ValveGapFlow, LubricationLimitMatchesReynoldsWithinTwoPercent) {
  // h = 5 um, dp = 500 Pa: Re ~ 0.14 at r1, so inertia is negligible and the gap
  // alone (r1 to r2) must follow the lubrication (Reynolds) relation.
  const cfd::ValveFlowGeometry g = table_3_6(5e-6);
  const std::vector<double> dps = {500.0};
  const cfd::ValveFlowSweep s = cfd::solve_valve_gap_flow(g, kAir, dps);
  const cfd::ValveFlowPoint& p = s.points.at(0);
  ASSERT_TRUE(p.converged) << p.message;
  EXPECT_LT(p.reynolds, 1.0);
  // Reynolds (radial FV solver of radial_reynolds.hpp) driven by the NS gap drop.
  cfd::RadialReynoldsProblem r;
  r.inner_radius = g.hole_radius;
  r.outer_radius = g.plate_radius;
  r.gap_height = [h = g.gap_height](double) { return h; };
  r.inlet_pressure = kAir.ambient_pressure + p.gap_pressure_drop;
  r.outlet_pressure = kAir.ambient_pressure;
  const cfd::RadialReynoldsSolution rs = cfd::solve_radial_reynolds(r, kAir);
  const double dp_reynolds =
      microcomp::physics::viscous_coefficient(g.radial_gap(), kAir.viscosity, g.gap_height) *
      p.volume_flow;
  std::printf(
      "lubrication limit: Re %.3f, NS gap drop %.2f Pa, Reynolds drop for the NS flow %.2f Pa "
      "(%.3f %%), Q_NS %.5e, Q_Reynolds %.5e m^3/s\n",
      p.reynolds, p.gap_pressure_drop, dp_reynolds, 100 * (p.gap_pressure_drop / dp_reynolds - 1),
      p.volume_flow, rs.inlet_volume_flow);
  EXPECT_NEAR(p.gap_pressure_drop / dp_reynolds, 1.0,
              0.02);  // 2 %: entrance/exit losses, absent from the fully developed Reynolds flow
  EXPECT_NEAR(p.volume_flow / rs.inlet_volume_flow, 1.0, 0.02);
  // The gap takes nearly all of the total drop in this limit (hole and exit are cheap).
  EXPECT_GT(p.gap_pressure_drop / p.pressure_drop, 0.95);
  // The hole's Reynolds number 2 rho Q / (pi r1 mu) is twice the gap's at r1 (Eq. 3-8:
  // rho Q / (pi r1 mu)); far below the laminar limit neither is flagged.
  EXPECT_NEAR(p.hole_reynolds, 2.0 * p.reynolds, 1e-12 * p.hole_reynolds);
  EXPECT_FALSE(p.reynolds_warning);
  EXPECT_FALSE(p.mach_warning);
}

TEST(ValveGapFlow, PointsBeyondTheLaminarLimitAreFlagged) {
  cfd::ValveFlowOptions o;
  o.laminar_reynolds = 0.1;  // below this point's Re ~ 0.14 (gap) and 0.28 (hole)
  const cfd::ValveFlowSweep s =
      cfd::solve_valve_gap_flow(table_3_6(5e-6), kAir, std::vector<double>{500.0}, o);
  ASSERT_TRUE(s.points.at(0).converged) << s.points.at(0).message;
  EXPECT_TRUE(s.points[0].reynolds_warning);
  o.laminar_reynolds = 0.2;  // between the two: the hole alone exceeds it
  const cfd::ValveFlowSweep h =
      cfd::solve_valve_gap_flow(table_3_6(5e-6), kAir, std::vector<double>{500.0}, o);
  EXPECT_LT(h.points.at(0).reynolds, 0.2);
  EXPECT_TRUE(h.points[0].reynolds_warning);
}

TEST(ValveGapFlow, MassIsConservedAndTheFieldIsWrittenAsVtu) {
  const cfd::ValveFlowGeometry g = table_3_6(20e-6);
  const std::vector<double> dps = {2000.0};
  const cfd::ValveFlowSweep s = cfd::solve_valve_gap_flow(g, kAir, dps);
  ASSERT_TRUE(s.points.at(0).converged) << s.points.at(0).message;
  // The constant pressure test function makes int div(u) r dA = 0 exactly (the
  // quadratures are exact for these polynomials): in = out to the Newton tolerance.
  const double q_out = cfd::boundary_flux(s.problem, s.last_solution, cfd::valve_outlet);
  EXPECT_NEAR(q_out / s.points[0].volume_flow, 1.0, 1e-7);
  EXPECT_GT(s.points[0].volume_flow, 0.0);
  const auto fields = cfd::flow_vtu_fields(s.problem, s.last_solution);
  std::ostringstream vtu;
  mm::write_vtu(vtu, s.problem.mesh, fields);
  EXPECT_GT(vtu.str().size(), 100000u);
}

TEST(ValveGapFlow, BadInputThrowsInputError) {
  const std::vector<double> dps = {1000.0};
  cfd::ValveFlowGeometry g = table_3_6(0.0);
  EXPECT_THROW(cfd::solve_valve_gap_flow(g, kAir, dps), microcomp::InputError);  // h <= 0
  g = table_3_6(10e-6);
  g.plate_radius = g.hole_radius;
  EXPECT_THROW(cfd::solve_valve_gap_flow(g, kAir, dps), microcomp::InputError);  // r1 >= r2
  const std::vector<double> bad = {1000.0, -5.0};
  EXPECT_THROW(cfd::solve_valve_gap_flow(table_3_6(10e-6), kAir, bad), microcomp::InputError);
}

namespace {

/// The valve problem of Table 3-6 at gap h and drop dp on a labelled base mesh.
struct ValveProblemOnMesh {
  mm::TriangleMesh linear;
  cfd::NavierStokesProblem problem;
};

ValveProblemOnMesh valve_problem(double h, double dp, double density) {
  ValveProblemOnMesh v;
  v.linear = cfd::make_valve_gap_mesh(table_3_6(h));
  mm::label_longest_edges(v.linear);
  v.problem.mesh = mm::make_quadratic(v.linear);
  v.problem.viscosity = kAir.viscosity;
  v.problem.density = density;
  v.problem.boundary_conditions = {
      cfd::pressure_opening(cfd::valve_inlet, dp, true, false), cfd::no_slip_wall(cfd::valve_wall),
      cfd::pressure_opening(cfd::valve_outlet, 0.0), cfd::symmetry_axis(cfd::valve_axis)};
  return v;
}

}  // namespace

TEST(ValveGapFlow, ProlongationReproducesQuadraticVelocityAndLinearPressure) {
  // The refined P2/P1 spaces contain the coarse ones: a field that is exactly
  // quadratic (velocity) and linear (pressure) is reproduced at every refined
  // node, for the uniform and for a local (bisection) refinement.
  const ValveProblemOnMesh v = valve_problem(20e-6, 1000.0, kAir.density);
  const auto ur = [](mm::Point2 p) { return 3e6 * p.x * p.x - 2e6 * p.x * p.y + 5e5 * p.y * p.y; };
  const auto uz = [](mm::Point2 p) { return 1.0 + 4e3 * p.x - 7e6 * p.y * p.y; };
  const auto pr = [](mm::Point2 p) { return 100.0 + 2e5 * p.x - 3e5 * p.y; };
  cfd::NavierStokesSolution coarse;
  for (const mm::Point2& p : v.problem.mesh.nodes) {
    coarse.velocity_r.push_back(ur(p));
    coarse.velocity_z.push_back(uz(p));
  }
  for (int k = 0; k < v.problem.mesh.vertex_count; ++k)
    coarse.pressure.push_back(pr(v.problem.mesh.nodes[k]));
  std::vector<char> every_third(v.linear.triangles.size(), 0);
  for (std::size_t t = 0; t < every_third.size(); t += 3) every_third[t] = 1;
  for (const mm::RefinedTriangleMesh& r :
       {mm::refine_uniformly(v.linear), mm::refine_locally(v.linear, every_third)}) {
    const mm::QuadraticTriangleMesh fine = mm::make_quadratic(r.mesh);
    const cfd::NavierStokesSolution f = cfd::prolong_to_refined(v.problem.mesh, r, fine, coarse);
    double worst = 0.0;
    for (int i = 0; i < fine.node_count(); ++i) {
      worst = std::max(worst, std::abs(f.velocity_r[i] - ur(fine.nodes[i])) / 3.0);
      worst = std::max(worst, std::abs(f.velocity_z[i] - uz(fine.nodes[i])) / 8.0);
    }
    for (int k = 0; k < fine.vertex_count; ++k)
      worst = std::max(worst, std::abs(f.pressure[k] - pr(fine.nodes[k])) / 400.0);
    EXPECT_LT(worst, 1e-12);  // round-off of the area coordinates (|u| ~ 1-8 m/s, |p| ~ 400 Pa)
  }
}

TEST(ValveGapFlow, GoalOrientedContributionsAddUpToTheChangeOfFlow) {
  // Coarse solution, prolonged to the uniform refinement, against the refined
  // solution: the contributions sum to the change of the inlet flux. Exact for
  // Stokes (linear); for Navier-Stokes exact but for the quadrature of the
  // r-weighted convection (degree 6 against the degree-5 rule), which breaks the
  // Galerkin orthogonality of the nested spaces by a small amount.
  for (double density : {0.0, kAir.density}) {
    const ValveProblemOnMesh v = valve_problem(40e-6, 2571.4, density);
    cfd::NavierStokesSolver coarse_solver(v.problem);
    cfd::NavierStokesOptions newton;
    const std::vector<double> ramp = {500.0, 1500.0, 2571.4};
    cfd::NavierStokesSolution coarse;
    for (double dp : ramp) {  // continuation in the drop
      auto bcs = v.problem.boundary_conditions;
      bcs[0] = cfd::pressure_opening(cfd::valve_inlet, dp, true, false);
      coarse_solver.set_boundary_conditions(bcs);
      coarse = coarse_solver.solve(newton, dp == ramp.front() ? nullptr : &coarse);
    }
    const mm::RefinedTriangleMesh r = mm::refine_uniformly(v.linear);
    cfd::NavierStokesProblem fine_problem = coarse_solver.problem();
    fine_problem.mesh = mm::make_quadratic(r.mesh);
    cfd::NavierStokesSolver fine_solver(fine_problem);
    const cfd::NavierStokesSolution start =
        cfd::prolong_to_refined(v.problem.mesh, r, fine_problem.mesh, coarse);
    const cfd::NavierStokesSolution fine = fine_solver.solve(newton, &start);
    const std::vector<double> terms =
        fine_solver.flux_error_contributions(fine, start, cfd::valve_inlet, v.problem.mesh, r);
    double sum = 0.0, magnitude = 0.0;
    for (double t : terms) sum += t, magnitude += std::abs(t);
    const double change = cfd::boundary_flux(fine_problem, fine, cfd::valve_inlet) -
                          cfd::boundary_flux(fine_problem, start, cfd::valve_inlet);
    std::printf("rho %g: flux change %.5e, contributions %.5e (sum of magnitudes %.3e) m^3/s\n",
                density, change, sum, magnitude);
    EXPECT_GE(magnitude, std::abs(sum));
    // A solver that holds no LU factorises for the adjoint itself instead of
    // iterating on Newton's. The iteration stops at 1e-4 of the adjoint's
    // right-hand side; with Newton's LU as preconditioner the adjoint's
    // relative error is of that size, and so is each contribution's. Against
    // the sum of magnitudes (the estimate) the two agree to 1e-3: a margin of
    // 10 for the conditioning of the preconditioned system.
    cfd::NavierStokesSolver fresh(fine_problem);
    const std::vector<double> direct =
        fresh.flux_error_contributions(fine, start, cfd::valve_inlet, v.problem.mesh, r);
    double direct_sum = 0.0, direct_magnitude = 0.0;
    for (double t : direct) direct_sum += t, direct_magnitude += std::abs(t);
    std::printf("  direct adjoint: contributions %.5e (sum of magnitudes %.4e)\n", direct_sum,
                direct_magnitude);
    EXPECT_NEAR(direct_sum, sum, 1e-3 * magnitude);
    EXPECT_NEAR(direct_magnitude, magnitude, 1e-3 * magnitude);
    if (density == 0.0)
      EXPECT_NEAR(sum / change, 1.0, 1e-6);  // Newton's tolerance 1e-9 of the fields
    else
      EXPECT_NEAR(sum / change, 1.0, 5e-3);  // measured 1e-3: the quadrature, see above
  }
}

/// The continuation 500 -> 1500 -> 2571.4 Pa at 40 um on one solver with the
/// given Newton options: the last field, and the factorisations and Newton
/// iterations of the whole ramp.
struct RampRun {
  cfd::NavierStokesSolution last;
  int factorisations = 0;
  int iterations = 0;
  bool every_step_factorised = true;
};
RampRun run_ramp(const ValveProblemOnMesh& v, const cfd::NavierStokesOptions& newton) {
  cfd::NavierStokesSolver solver(v.problem);
  RampRun run;
  bool first = true;
  for (double dp : {500.0, 1500.0, 2571.4}) {
    auto bcs = v.problem.boundary_conditions;
    bcs[0] = cfd::pressure_opening(cfd::valve_inlet, dp, true, false);
    solver.set_boundary_conditions(bcs);
    run.last = solver.solve(newton, first ? nullptr : &run.last);
    first = false;
    run.every_step_factorised =
        run.every_step_factorised && run.last.factorisations == run.last.newton_iterations;
    run.factorisations += run.last.factorisations;
    run.iterations += run.last.newton_iterations;
  }
  return run;
}

/// Two converged ramps end on the same fields within Newton's tolerance (1e-9
/// of max |u|, max |p|): velocities to 10x that, Q to 1e-8.
void expect_same_fields(const ValveProblemOnMesh& v, const RampRun& a, const RampRun& b) {
  double umax = 0.0, du = 0.0;
  for (std::size_t i = 0; i < a.last.velocity_r.size(); ++i) {
    umax = std::max({umax, std::abs(a.last.velocity_r[i]), std::abs(a.last.velocity_z[i])});
    du = std::max({du, std::abs(b.last.velocity_r[i] - a.last.velocity_r[i]),
                   std::abs(b.last.velocity_z[i] - a.last.velocity_z[i])});
  }
  EXPECT_LT(du, 1e-8 * umax);
  const double qa = cfd::boundary_flux(v.problem, a.last, cfd::valve_inlet);
  const double qb = cfd::boundary_flux(v.problem, b.last, cfd::valve_inlet);
  EXPECT_NEAR(qb / qa, 1.0, 1e-8);
}

TEST(ValveGapFlow, KrylovStepsOnHeldFactorsConvergeLikeNewtonWithFewerFactorisations) {
  // A continuation in the drop, once with every Newton step factorised and once
  // with the steps solved by BiCGSTAB on the LU held from the step before (or
  // the drop before), each to 1e-8 of the residual. The iterations are
  // Newton's either way, so both converge to the same fields within Newton's
  // tolerance, in as many iterations; the Krylov run factorises only where its
  // preconditioner has gone stale.
  const ValveProblemOnMesh v = valve_problem(40e-6, 500.0, kAir.density);
  cfd::NavierStokesOptions newton;
  newton.max_forcing = 1e-8;
  newton.krylov_iterations = 0;
  const RampRun direct = run_ramp(v, newton);
  newton.krylov_iterations = 6;
  const RampRun krylov = run_ramp(v, newton);
  std::printf("factorisations %d (every step) vs %d (Krylov), iterations %d vs %d\n",
              direct.factorisations, krylov.factorisations, direct.iterations, krylov.iterations);
  EXPECT_TRUE(direct.every_step_factorised);
  EXPECT_LT(krylov.factorisations, direct.factorisations);
  EXPECT_NEAR(krylov.iterations, direct.iterations, 1);  // the last step may fall either side
  expect_same_fields(v, direct, krylov);
}

TEST(ValveGapFlow, InexactNewtonStepsReachTheSameFieldsWithNoMoreFactorisations) {
  // The same continuation with the Krylov steps solved to 1e-8 of the residual
  // and to the Eisenstat-Walker forcing term (up to 0.1). The loose early steps
  // cost Newton no progress and the late ones are tight, so both end on the
  // same fields within Newton's tolerance, and the loose run's Krylov steps
  // succeed at least as often: it factorises no more.
  const ValveProblemOnMesh v = valve_problem(40e-6, 500.0, kAir.density);
  cfd::NavierStokesOptions newton;
  newton.max_forcing = 1e-8;
  const RampRun exact = run_ramp(v, newton);
  newton.max_forcing = 0.1;
  const RampRun inexact = run_ramp(v, newton);
  std::printf("factorisations %d (forcing 1e-8) vs %d (up to 0.1), iterations %d vs %d\n",
              exact.factorisations, inexact.factorisations, exact.iterations, inexact.iterations);
  EXPECT_LE(inexact.factorisations, exact.factorisations);
  expect_same_fields(v, exact, inexact);
}
