// Two stages in series: configuration A (one valve between) and B (plenum with
// a valve on each side), quasi-static limits against Eq. 4-5, and what a plenum
// does to the zero-flow ratio (it is not Eq. 4-24's extra dead volume).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
  // 2.086 against Eq. 4-24's 1.757: 10 % apart is far outside the 1 % bar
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
    // 2x the noise floor where the solve stops: 100 rtol = 1e-6 of the flow scale rho0 V_s f
    EXPECT_NEAR(v.net_mass_flow, op.outlet_mass_flow, 2e-6 * 1.225 * 3e-9 * 1000.0);  // 2x tol
  // mass form: round-off + Newton tolerance (as for the single stage)
  for (const auto& n : op.nodes) EXPECT_LT(n.mass_balance_error, 1e-11);
}

// Stage drives that share no period (5.2613/4.8 = 52613/48000) never repeat; the
// flows are running means. Against the exactly periodic neighbour 5.26 kHz
// (263/240: a common period of 240 strokes): the frequency moves by 2.5e-4,
// and the flow is smooth in it.
TEST(LumpedMultistage, DrivesWithNoCommonPeriodGiveRunningMeans) {
  ml::Compressor c = two_stage(4800.0, 0.0, 7.86e-9);
  ml::Compressor exact = c;
  c.stages[1].frequency = 5261.3;
  exact.stages[1].frequency = 5260.0;
  EXPECT_FALSE(ml::find_common_period(c.stages).has_value());
  ASSERT_TRUE(ml::find_common_period(exact.stages).has_value());
  const ml::SolverOptions o;
  const ml::OperatingPoint q = ml::solve_periodic(c, 2000.0, o);
  const ml::OperatingPoint p = ml::solve_periodic(exact, 2000.0, o);
  ASSERT_TRUE(q.converged) << q.message;
  ASSERT_TRUE(p.converged) << p.message;
  std::printf("running mean %.6e kg/s over %.4g s (%d strokes; %s); periodic %.6e\n",
              q.outlet_mass_flow, q.averaging_time, q.cycles, q.message.c_str(),
              p.outlet_mass_flow);
  EXPECT_GT(q.averaging_time, 0.0);
  EXPECT_EQ(p.averaging_time, 0.0);
  // The halves of the averaging time agree to running_mean_tolerance of the flow
  // scale rho0 V_s f, so the whole mean is within it; the drive's 2.5e-4 shift
  // moves a flow of this scale by less.
  const double flow_scale = 1.225 * c.stages[1].stroke_volume * c.stages[1].frequency;
  EXPECT_NEAR(q.outlet_mass_flow, p.outlet_mass_flow, o.running_mean_tolerance * flow_scale);
  EXPECT_NEAR(q.inlet_mass_flow, q.outlet_mass_flow, o.mass_balance_tolerance * flow_scale);
}
