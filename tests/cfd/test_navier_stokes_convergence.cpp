// Mesh convergence of the valve Navier-Stokes flow Q at h = 10 and 40 um
// (Table 3-6 geometry): under 0.5 % change at the next refinement; and the
// adaptive sweep's error estimate against a reference three uniform refinements
// finer, at the widest gap and the largest drop (Re ~ 300). Slow (~4 min).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "microcomp/cfd/navier_stokes.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace cfd = microcomp::cfd;
namespace mm = microcomp::meshes;

namespace {
const microcomp::physics::Gas kAir{};

cfd::ValveFlowGeometry table_3_6(double h) {
  cfd::ValveFlowGeometry g;  // r1 = 0.5 mm, r2 = 0.8 mm, t_v = 100 um
  g.gap_height = h;
  return g;
}
}  // namespace

TEST(ValveGapFlowConvergence, VolumeFlowChangesLessThanHalfAPercentAtTheNextRefinement) {
  // Q at h = 10 and 40 um, dp = 2571 Pa (the second default pressure; Re ~ 5 and
  // ~ 210), on the default mesh and on one refined by 1.5 in every size bound.
  for (double h : {10e-6, 40e-6}) {
    const std::vector<double> dps = {500.0, 2571.4};  // continuation from the first drop
    double q[2];
    int k = 0;
    for (double refinement : {1.0, 1.5}) {
      cfd::ValveFlowOptions o;
      o.mesh.refinement = refinement;
      o.flow_tolerance = 0.0;  // the given mesh only: this is a study of the mesh itself
      const cfd::ValveFlowSweep s = cfd::solve_valve_gap_flow(table_3_6(h), kAir, dps, o);
      ASSERT_TRUE(s.points.at(1).converged) << s.points[1].message;
      q[k++] = s.points[1].volume_flow;
    }
    const double change = std::abs(q[1] / q[0] - 1);
    std::printf("h = %g um: Q %.6e -> %.6e m^3/s at refinement 1 -> 1.5: change %.3f %%\n", h * 1e6,
                q[0], q[1], 100 * change);
    EXPECT_LT(change, 0.005);  // 0.5 %: below the digits Table 3-7 prints its xi to
  }
}

TEST(ValveGapFlowConvergence, AdaptiveEstimateHoldsAgainstAUniformlyRefinedReference) {
  // h = 40 um, up to 15 kPa: the exit jet and the hole corner make Q converge
  // non-monotonically on uniform meshes (+4.3 %, then -1.3 %), the case where a
  // two-mesh estimate can agree by chance. Reference: the base mesh refined
  // uniformly three times (nested, about 64x the unknowns), whose own error is
  // bounded by its last change |Q_3 - Q_2|.
  const cfd::ValveFlowGeometry g = table_3_6(40e-6);
  const std::vector<double> dps = {2000.0, 8000.0, 15000.0};
  const cfd::ValveFlowSweep adaptive = cfd::solve_valve_gap_flow(g, kAir, dps);
  const cfd::ValveFlowPoint& p = adaptive.points.back();
  ASSERT_TRUE(p.converged) << p.message;
  ASSERT_TRUE(p.accurate) << p.message;

  cfd::ValveFlowOptions one_mesh;
  one_mesh.flow_tolerance = 0.0;
  const cfd::ValveFlowSweep base = cfd::solve_valve_gap_flow(g, kAir, dps, one_mesh);
  ASSERT_TRUE(base.points.back().converged) << base.points.back().message;
  mm::TriangleMesh linear = cfd::make_valve_gap_mesh(g);
  mm::label_longest_edges(linear);  // the numbering solve_valve_gap_flow's base mesh has
  cfd::NavierStokesProblem problem = base.problem;
  cfd::NavierStokesSolution field = base.last_solution;
  double q[4] = {base.points.back().volume_flow, 0, 0, 0};
  for (int level = 1; level <= 3; ++level) {
    const mm::RefinedTriangleMesh r = mm::refine_uniformly(linear);
    cfd::NavierStokesProblem fine = problem;
    fine.mesh = mm::make_quadratic(r.mesh);
    const cfd::NavierStokesSolution start =
        cfd::prolong_to_refined(problem.mesh, r, fine.mesh, field);
    cfd::NavierStokesSolver solver(fine);
    cfd::NavierStokesOptions chord;
    chord.reuse_factorisation = true;
    field = solver.solve(chord, &start);
    q[level] = -cfd::boundary_flux(fine, field, cfd::valve_inlet);
    linear = r.mesh;
    problem = std::move(fine);
  }
  const double reference_bound = std::abs(q[3] - q[2]) / q[3];
  std::printf(
      "h = 40 um, 15 kPa: uniform Q %.6e %.6e %.6e %.6e; adaptive Q %.6e (estimate %.3f %%, "
      "%d unknowns); difference to the reference %.3f %% (reference's own bound %.3f %%)\n",
      q[0], q[1], q[2], q[3], p.volume_flow, 100 * p.volume_flow_error, p.unknowns,
      100 * (p.volume_flow / q[3] - 1), 100 * reference_bound);
  EXPECT_LE(std::abs(p.volume_flow / q[3] - 1), p.volume_flow_error + reference_bound);
}
