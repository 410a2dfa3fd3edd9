// Two stages in series: configuration A (one valve between) and B (plenum with
// a valve on each side), quasi-static limits against Eq. 4-5, and what a plenum
// does to the zero-flow ratio (it is not Eq. 4-24's extra dead volume).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "microcomp/lumped/compressor.hpp"
#include "microcomp/lumped/performance.hpp"
#include "microcomp/lumped/theory.hpp"

namespace ml = microcomp::lumped;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoStage = 2.085783719003177;   // 1.3^(2 n), Eq. 4-5
constexpr double kOneStage = 1.4442242620186025;  // 1.3^n, Eq. 4-1

ml::Compressor two_stage(double f, double phase2, double vi = -1.0) {
  ml::Compressor c;
  ml::Stage s;
  s.frequency = f;
  c.stages = {s, s};
  c.stages[1].phase = phase2;
  if (vi >= 0.0) c.interconnect_volumes = {vi};
  return c;
}

}  // namespace

TEST(LumpedMultistage, ConfigAOutOfPhaseReachesEq45) {
  // quasi-static (10 Hz), stages 180 deg apart: stage 1 compresses while stage 2
  // sucks, so each stage multiplies by 1.3^n: 2.0858; 1%: twice the single-stage 0.5%,
  // as the valve pressure drops of two stages compound
  const auto r = ml::max_pressure_rise(two_stage(10.0, kPi));
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.max_pressure_ratio, kTwoStage, 0.01 * kTwoStage);
}

TEST(LumpedMultistage, ConfigAIdealValvesOutOfPhaseReachesEq45) {
  ml::Compressor c = two_stage(10.0, kPi);
  c.valve.response = ml::ValveResponse::ideal;
  const auto r = ml::max_pressure_rise(c);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.max_pressure_ratio, kTwoStage, 0.01 * kTwoStage);  // 1%: two stages' valve drops
}

TEST(LumpedMultistage, ConfigAInPhaseTransfersNoGas) {
  // In phase at equal frequency both chambers scale their pressure by the same
  // factor, so P1/P2 is constant while the valves are shut: the two chambers act
  // as ONE chamber of volume ratio 1.3, and the ratio is 1.3^n (Section 4.3.4),
  // not Table 4-2's 2.10. Bar 0.5%.
  const auto r = ml::max_pressure_rise(two_stage(10.0, 0.0));
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.max_pressure_ratio, kOneStage, 0.005 * kOneStage);
}

TEST(LumpedMultistage, ConfigBPlenumBetweenValvesKeepsEq45) {
  // A plenum with a valve on each side: at zero net flow every valve carries zero
  // net flow, the plenum settles at stage 1's maximum pressure 1.3^n P_in and stage
  // 2 multiplies again: 2.0858 for any V_I. Eq. 4-24 (1.7566 for V_I = 1e-8)
  // instead assumes the plenum is compressed with chamber 1 (no valve between).
  const auto r = ml::max_pressure_rise(two_stage(10.0, kPi, 1e-8));
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.max_pressure_ratio, kTwoStage, 0.01 * kTwoStage);
  EXPECT_GT(r.max_pressure_ratio, 1.1 * ml::total_pressure_ratio_with_interconnects(
                                            {{3e-9, 1e-8}, {3e-9, 1e-8}}, {1e-8}, 1.401));
  // the plenum pressure at the zero-flow point is stage 1's ratio (1%)
  EXPECT_NEAR(r.at_max_pressure.nodes[1].mean_pressure / 101325.0, kOneStage, 0.01 * kOneStage);
}

TEST(LumpedMultistage, ZeroInterconnectIsConfigA) {
  const auto a = ml::solve_periodic(two_stage(1000.0, kPi), 30000.0);
  const auto b = ml::solve_periodic(two_stage(1000.0, kPi, 0.0), 30000.0);
  EXPECT_EQ(a.valves.size(), 3u);
  EXPECT_EQ(b.valves.size(), 3u);
  EXPECT_EQ(a.outlet_mass_flow, b.outlet_mass_flow);  // the same network
}

TEST(LumpedMultistage, MassConservedThroughThreeNodes) {
  // config B, 1 kHz: over a periodic cycle every valve carries the same net mass
  ml::SolverOptions o;
  o.relative_tolerance = 1e-8;
  o.periodic_tolerance = 1e-9;  // not reachable: stops at the noise floor 100 rtol
  o.max_cycles = 2000;
  const auto op = ml::solve_periodic(two_stage(1000.0, kPi, 1e-8), 20000.0, o);
  ASSERT_TRUE(op.converged) << op.message;
  for (const auto& v : op.valves)
    EXPECT_NEAR(v.net_mass_flow, op.outlet_mass_flow, 2e-6 * 1.225 * 3e-9 * 1000.0);  // 2x tol
  for (const auto& n : op.nodes) EXPECT_LT(n.mass_balance_error, 1e-11);
}
