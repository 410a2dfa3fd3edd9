// The default loss-factor table (8 heights x 8 drops, Table 3-6 geometry) checked
// for internal consistency and physics, not against Table 3-7's printed xi
// (they do not follow from its own a1, a2). Slow (~1 min on 2 cores).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "microcomp/cfd/loss_factors.hpp"
#include "microcomp/cfd/radial_gap.hpp"

namespace cfd = microcomp::cfd;

TEST(LossFactorTableDefault, Table3_6GeometryIsConsistentAndPhysical) {
  const cfd::GasProperties air;
  const cfd::LossFactorTable t = cfd::generate_loss_factor_table(cfd::ValveGapGeometry{}, air);
  ASSERT_EQ(t.rows.size(), 8u);
  double previous_a1 = 1e300;
  for (const cfd::LossFactorRow& r : t.rows) {
    SCOPED_TRACE(r.gap_height);
    std::printf(
        "h %2.0f um: total a1 %.3e a2 %.3e xi1 %.3f xi2 %.2f | gap a1 %.3e a2 %.3e xi1 %.3f "
        "xi2 %.2f | Re %.1f Ma %.3f failed %d\n",
        r.gap_height * 1e6, r.total.a1, r.total.a2, r.total.xi1, r.total.xi2, r.gap.a1, r.gap.a2,
        r.gap.xi1, r.gap.xi2, r.max_reynolds, r.max_mach, r.failed_points);
    ASSERT_EQ(r.message, "ok");
    EXPECT_LE(r.failed_points, 2);  // failed points are marked; nearly all converge
    ASSERT_TRUE(r.total.valid);
    for (const cfd::ValveFlowPoint& p : r.points) {
      if (!p.converged) {
        EXPECT_NE(p.message.find("h = "), std::string::npos) << p.message;  // says where it failed
        continue;
      }
      // The two-term fit (Eq. 3-22) reproduces every point to 5 % of the largest
      // drop (at 40 um the low-drop points deviate most: the losses are not
      // exactly linear + quadratic in Q when the Reynolds number changes 10x).
      const double fit = r.total.a1 * p.volume_flow + r.total.a2 * p.volume_flow * p.volume_flow;
      EXPECT_NEAR(fit, p.pressure_drop, 0.05 * 15000.0);
      EXPECT_EQ(p.mach_warning, p.mach > 0.3);
      EXPECT_LT(p.gap_pressure_drop, p.pressure_drop);  // the gap is part of the total drop
    }
    EXPECT_LT(r.total.a1, previous_a1);  // viscous resistance falls with h
    previous_a1 = r.total.a1;
  }
  // Lubrication limit at 5 um: the viscous loss factor of the gap alone is 1
  // within the entrance/exit effects (~1 %), and the total adds the hole.
  EXPECT_NEAR(t.rows[0].gap.xi1, 1.0, 0.03);
  EXPECT_NEAR(t.rows[0].total.xi1, 1.0, 0.05);
  // At 40 um and 15 kPa the flow is beyond Mach 0.3 and flagged.
  EXPECT_TRUE(t.rows[7].mach_warning);
}
