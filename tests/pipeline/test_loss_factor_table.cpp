// The default loss-factor table (8 heights x 8 drops, Table 3-6 geometry) and
// its Eq. 3-22 fits, checked for internal consistency and physics, not against
// Table 3-7's printed xi (they do not follow from its own a1, a2). Slow (~1 min
// on 2 cores).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "microcomp/cfd/loss_factors.hpp"
#include "microcomp/pipeline/loss_factors.hpp"

namespace cfd = microcomp::cfd;
namespace mp = microcomp::pipeline;

TEST(LossFactorTableDefault, Table3_6GeometryIsConsistentAndPhysical) {
  const microcomp::physics::Gas air;
  // One mesh per height: this checks the table's physics and bookkeeping; the
  // accuracy of adapted points is checked in the cfd suite, its cost in
  // the benchmarks.
  cfd::LossFactorOptions options;
  options.flow.flow_tolerance = 0.0;
  const cfd::LossFactorTable t =
      cfd::generate_loss_factor_table(cfd::ValveFlowGeometry{}, air, options);
  ASSERT_EQ(t.rows.size(), 8u);
  const std::vector<mp::LossFactorRowFit> fits = mp::fit_loss_factor_rows(t);
  double previous_a1 = 1e300;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const cfd::LossFactorRow& r = t.rows[k];
    SCOPED_TRACE(r.gap_height);
    ASSERT_EQ(r.message, "ok");
    EXPECT_LE(r.failed_points, 2);  // failed points are marked; nearly all converge
    ASSERT_TRUE(fits[k].total && fits[k].gap);
    const microcomp::fit::LossFactorFit &total = *fits[k].total, &gap = *fits[k].gap;
    std::printf(
        "h %2.0f um: total a1 %.3e a2 %.3e xi1 %.3f xi2 %.2f | gap a1 %.3e a2 %.3e xi1 %.3f "
        "xi2 %.2f | Re %.1f Ma %.3f failed %d\n",
        r.gap_height * 1e6, total.a1.value, total.a2.value, total.xi1.value, total.xi2.value,
        gap.a1.value, gap.a2.value, gap.xi1.value, gap.xi2.value, r.max_reynolds, r.max_mach,
        r.failed_points);
    for (const cfd::ValveFlowPoint& p : r.points) {
      if (!p.converged) {
        EXPECT_NE(p.message.find("h = "), std::string::npos) << p.message;  // says where it failed
        continue;
      }
      // The two-term fit (Eq. 3-22) reproduces every point to 5 % of the largest
      // drop (at 40 um the low-drop points deviate most: the losses are not
      // exactly linear + quadratic in Q when the Reynolds number changes 10x).
      const double fit =
          total.a1.value * p.volume_flow + total.a2.value * p.volume_flow * p.volume_flow;
      EXPECT_NEAR(fit, p.pressure_drop, 0.05 * 15000.0);
      EXPECT_EQ(p.mach_warning, p.mach > 0.3);
      EXPECT_LT(p.gap_pressure_drop, p.pressure_drop);  // the gap is part of the total drop
    }
    EXPECT_LT(total.a1.value, previous_a1);  // viscous resistance falls with h
    previous_a1 = total.a1.value;
  }
  // Lubrication limit at 5 um: the viscous loss factor of the gap alone is 1
  // within the entrance/exit effects (~1 %), and the total adds the hole.
  EXPECT_NEAR(fits[0].gap->xi1.value, 1.0, 0.03);
  EXPECT_NEAR(fits[0].total->xi1.value, 1.0, 0.05);
  // At 40 um and 15 kPa the flow is beyond Mach 0.3 and flagged.
  EXPECT_TRUE(t.rows[7].mach_warning);
}
