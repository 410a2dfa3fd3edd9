// Loss-factor fit (Eq. 3-22..3-24) and the table generator's bookkeeping: exact
// recovery of known coefficients, failed Newton points kept and marked with h,
// dp, iteration and residual, thread-count independence, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "microcomp/cfd/loss_factors.hpp"
#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/core/errors.hpp"

namespace cfd = microcomp::cfd;

namespace {
const cfd::GasProperties kAir{};
const cfd::ValveGapGeometry kValve{};  // Table 3-6
}  // namespace

TEST(LossFactorFit, RecoversKnownCoefficientsAndLossFactors) {
  const cfd::RadialGap gap{0.5e-3, 0.8e-3, 20e-6};
  const double a1 = 4e9, a2 = 5e14;  // Table 3-7's h = 20 um row
  std::vector<double> q, p;
  for (int k = 1; k <= 8; ++k) {
    q.push_back(k * 1e-6);
    p.push_back(a1 * q.back() + a2 * q.back() * q.back());
  }
  const cfd::LossFactorFit f = cfd::fit_loss_factors(gap, kAir, q, p);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.a1 / a1, 1.0, 1e-10);  // exact data: only round-off of a scaled 2x2 solve
  EXPECT_NEAR(f.a2 / a2, 1.0, 1e-10);
  EXPECT_NEAR(f.xi1, a1 / cfd::viscous_coefficient(gap, kAir), 1e-9);   // Eq. 3-23
  EXPECT_NEAR(f.xi2, a2 / cfd::inertial_coefficient(gap, kAir), 1e-9);  // Eq. 3-24
  // Table 3-7's printed xi for this row are 0.78 and 7.11; its own a1, a2 give:
  EXPECT_NEAR(f.xi1, 1.798, 0.005);  // 4e9 / 2.225e9 (so the printed 0.78 is off by ~2.3x)
  EXPECT_NEAR(f.xi2, 10.89, 0.01);   // 5e14 / 4.590e13 (printed 7.11: off by ~1.5x)
  EXPECT_FALSE(cfd::fit_loss_factors(gap, kAir, std::vector<double>{1e-6}, std::vector<double>{1.0})
                   .valid);  // one point cannot fix two coefficients
}

TEST(LossFactorTable, KeepsConvergedPointsAndMarksFailedOnes) {
  cfd::LossFactorOptions o;
  o.gap_heights = {5e-6, 40e-6};
  o.pressure_drops = {500.0, 15000.0};
  o.flow.mesh.elements_across_gap = 4;  // coarse: this test checks bookkeeping, not accuracy
  o.flow.newton.max_newton = 6;  // enough at 5 um (Re < 5), not at 40 um from rest (Re ~ 55+)
  o.flow.max_step_halvings = 0;
  const cfd::LossFactorTable t = cfd::generate_loss_factor_table(kValve, kAir, o);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_FALSE(t.complete);
  EXPECT_EQ(t.lumped_model_uses, "total");
  const cfd::LossFactorRow& ok = t.rows[0];
  EXPECT_EQ(ok.failed_points, 0);
  ASSERT_TRUE(ok.total.valid);
  EXPECT_GT(ok.points[1].volume_flow, ok.points[0].volume_flow);
  // Two points determine the two coefficients exactly.
  EXPECT_LT(ok.total.rms_residual, 1e-6 * 15000.0);
  const cfd::LossFactorRow& bad = t.rows[1];
  EXPECT_EQ(bad.failed_points, 2);
  EXPECT_FALSE(bad.total.valid);
  const std::string m = bad.points[0].message;
  EXPECT_FALSE(bad.points[0].converged);
  EXPECT_NE(m.find("h = 40 um"), std::string::npos) << m;
  EXPECT_NE(m.find("dp = 500 Pa"), std::string::npos) << m;
  EXPECT_NE(m.find("iteration"), std::string::npos) << m;
  EXPECT_NE(m.find("residual"), std::string::npos) << m;

  // The same table on one thread: identical numbers (each row is independent).
  cfd::LossFactorOptions serial = o;
  serial.threads = 1;
  serial.gap_heights = {5e-6};
  const cfd::LossFactorTable s = cfd::generate_loss_factor_table(kValve, kAir, serial);
  EXPECT_EQ(s.rows[0].points[1].volume_flow, ok.points[1].volume_flow);
  EXPECT_EQ(s.rows[0].total.a1, ok.total.a1);
}

TEST(LossFactorTable, BadInputThrowsInputError) {
  cfd::LossFactorOptions o;
  o.gap_heights = {10e-6, 0.0};
  EXPECT_THROW(cfd::generate_loss_factor_table(kValve, kAir, o), microcomp::InputError);
  o = {};
  o.pressure_drops = {500.0, 0.0};
  EXPECT_THROW(cfd::generate_loss_factor_table(kValve, kAir, o), microcomp::InputError);
  o = {};
  o.pressure_drops = {5000.0};  // one drop cannot fix a1 and a2
  EXPECT_THROW(cfd::generate_loss_factor_table(kValve, kAir, o), microcomp::InputError);
  o = {};
  cfd::ValveGapGeometry g = kValve;
  g.plate_radius = 0.4e-3;  // r1 >= r2
  EXPECT_THROW(cfd::generate_loss_factor_table(g, kAir, o), microcomp::InputError);
}
