// The loss-factor table generator's bookkeeping: failed Newton points kept and
// marked with h, dp, iteration and residual, thread-count independence, bad
// input. (The Eq. 3-22 fit itself is the fit module's, tested there.)
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "microcomp/cfd/loss_factors.hpp"
#include "microcomp/core/errors.hpp"

namespace cfd = microcomp::cfd;

namespace {
const microcomp::physics::Gas kAir{};
const cfd::ValveFlowGeometry kValve{};  // Table 3-6
}  // namespace

TEST(LossFactorTable, KeepsConvergedPointsAndMarksFailedOnes) {
  cfd::LossFactorOptions o;
  o.gap_heights = {5e-6, 40e-6};
  o.pressure_drops = {500.0, 15000.0};
  o.flow.mesh.elements_across_gap = 4;  // coarse: this test checks bookkeeping, not accuracy
  o.flow.newton.max_newton = 6;  // enough at 5 um (Re < 5), not at 40 um from rest (Re ~ 55+)
  o.flow.max_step_halvings = 0;
  o.flow.flow_tolerance = 0.0;  // one mesh, no adaptation
  const cfd::LossFactorTable t = cfd::generate_loss_factor_table(kValve, kAir, o);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_FALSE(t.complete);
  EXPECT_EQ(t.lumped_model_uses, "total");
  const cfd::LossFactorRow& ok = t.rows[0];
  EXPECT_EQ(ok.failed_points, 0);
  EXPECT_EQ(ok.converged_points, 2);
  EXPECT_GT(ok.points[1].volume_flow, ok.points[0].volume_flow);
  const cfd::LossFactorRow& bad = t.rows[1];
  EXPECT_EQ(bad.failed_points, 2);
  EXPECT_EQ(bad.converged_points, 0);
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
  EXPECT_EQ(s.rows[0].points[1].gap_pressure_drop, ok.points[1].gap_pressure_drop);
}

TEST(LossFactorTable, PointsAboveTheFlowToleranceAreKeptAndCounted) {
  // A tolerance the coarse pair cannot meet, with no adaptation allowed: every
  // point converges, carries its estimate, and is counted as not accurate.
  cfd::LossFactorOptions o;
  o.gap_heights = {5e-6};
  o.pressure_drops = {500.0, 1000.0};
  o.flow.mesh.elements_across_gap = 4;
  o.flow.flow_tolerance = 1e-7;
  o.flow.max_adaptations = 0;
  const cfd::LossFactorTable t = cfd::generate_loss_factor_table(kValve, kAir, o);
  const cfd::LossFactorRow& row = t.rows.at(0);
  EXPECT_TRUE(t.complete);
  EXPECT_FALSE(t.accurate);
  EXPECT_EQ(row.converged_points, 2);
  EXPECT_EQ(row.inaccurate_points, 2);
  for (const cfd::ValveFlowPoint& p : row.points) {
    EXPECT_FALSE(p.accurate);
    EXPECT_GT(p.volume_flow_error, 1e-7);
    // At 5 um the default mesh (8 elements across) estimates 4.7e-4; half as
    // many elements, P2 at least second order, give no more than ~4x that.
    // Above 5 % the estimate itself would be broken.
    EXPECT_LT(p.volume_flow_error, 0.05);
    EXPECT_NE(p.message.find("above the tolerance"), std::string::npos) << p.message;
  }
  EXPECT_EQ(row.max_volume_flow_error,
            std::max(row.points[0].volume_flow_error, row.points[1].volume_flow_error));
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
  cfd::ValveFlowGeometry g = kValve;
  g.plate_radius = 0.4e-3;  // r1 >= r2
  EXPECT_THROW(cfd::generate_loss_factor_table(g, kAir, o), microcomp::InputError);
}
