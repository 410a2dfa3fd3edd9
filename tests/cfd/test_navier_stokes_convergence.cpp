// Mesh convergence of the valve Navier-Stokes flow Q at h = 10 and 40 um
// (Table 3-6 geometry): under 0.5 % change at the next refinement. Slow (~20 s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "microcomp/cfd/navier_stokes.hpp"

namespace cfd = microcomp::cfd;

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
