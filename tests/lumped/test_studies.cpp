// Slower studies (label slow): large plenums that fill over thousands of
// cycles, and the Appendix B valve near the quasi-static limit.
#include <gtest/gtest.h>

#include <numbers>

#include "microcomp/lumped/compressor.hpp"
#include "microcomp/lumped/performance.hpp"

namespace ml = microcomp::lumped;

namespace {

constexpr double kTwoStage = 2.085783719003177;  // Eq. 4-5

ml::Compressor config_b(double f, double vi, double phase2) {
  ml::Compressor c;
  ml::Stage s;
  s.frequency = f;
  c.stages = {s, s};
  c.stages[1].phase = phase2;
  c.interconnect_volumes = {vi};
  return c;
}

}  // namespace

TEST(LumpedStudies, LargePlenumReachesEq45NotEq424) {
  // V_I = 1e-4 m^3 (Table 4-3's last row: 10^4 x the chamber): the plenum fills
  // over ~1e4 cycles; the solver must not stop early. At zero flow the plenum
  // sits at stage 1's maximum pressure and the ratio is Eq. 4-5's 2.0858, not the
  // 1.4443 Eq. 4-24 gives. Quasi-static drive (10 Hz); bar 1%: the two stages'
  // compounded valve drops (0.5% each, as in the single-stage quasi-static tests).
  ml::SolverOptions o;
  o.max_cycles = 20000;
  const auto r = ml::max_pressure_rise(config_b(10.0, 1e-4, std::numbers::pi), o);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.max_pressure_ratio, kTwoStage, 0.01 * kTwoStage);
  EXPECT_NEAR(r.at_max_pressure.nodes[1].mean_pressure / 101325.0, 1.4442242620186025,
              0.01 * 1.444);
}

TEST(LumpedStudies, PlenumAccelerationDoesNotBiasThePeriodicState) {
  // V_I = 1e-6 m^3 (77x the chamber) at 1 kHz, 30 kPa: plain cycling needs
  // thousands of cycles;
  // the secant jumps on the plenum pressure must land on the same periodic state
  // (flows to the periodic tolerance: 1e-3 of the flow scale is generous; it is the
  // mass_balance_tolerance a plenum that still fills slowly is allowed)
  ml::SolverOptions fast;
  fast.max_cycles = 2000;
  ml::SolverOptions plain = fast;
  plain.accelerate_plenums = false;
  plain.max_cycles = 20000;
  const auto c = config_b(1000.0, 1e-6, 0.0);
  const auto a = ml::solve_periodic(c, 30000.0, fast);
  const auto b = ml::solve_periodic(c, 30000.0, plain);
  ASSERT_TRUE(a.converged) << a.message;
  ASSERT_TRUE(b.converged) << b.message;
  EXPECT_GT(b.cycles, 5 * a.cycles);
  const double scale = 1.225 * 3e-9 * 1000.0;
  EXPECT_NEAR(a.outlet_mass_flow, b.outlet_mass_flow, 1e-3 * scale);
  // Each state is periodic to periodic_tolerance, 1e-5 of P0 per cycle in the
  // node pressures; the two means may differ by a few such steps, not by 10.
  EXPECT_NEAR(a.nodes[1].mean_pressure, b.nodes[1].mean_pressure, 1e-4 * 101325.0);
}

TEST(LumpedStudies, AppendixBValveAt100HzIsNearQuasiStatic) {
  // 100 Hz is 40x below the valve resonance: the maximum ratio is within 0.5% of
  // Eq. 4-1 (1.44422); at 1 kHz and above the valve lag lowers it (reported)
  ml::Compressor c;
  ml::Stage s;
  s.frequency = 100.0;
  c.stages = {s};
  const auto r = ml::max_pressure_rise(c);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.max_pressure_ratio, 1.4442242620186025, 0.005 * 1.444);
}
