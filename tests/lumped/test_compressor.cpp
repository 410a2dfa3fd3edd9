// Single-stage compressor: quasi-static limit against Eq. 4-1, mass
// conservation over a periodic cycle, traces, stroke model (b), and the OpenMP
// curve against a serial run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "microcomp/lumped/compressor.hpp"
#include "microcomp/lumped/performance.hpp"
#include "microcomp/lumped/theory.hpp"
#include "microcomp/lumped/units.hpp"

namespace ml = microcomp::lumped;

namespace {

constexpr double kN = 1.401;

ml::Compressor single(double f) {
  ml::Compressor c;
  ml::Stage s;  // V_s = 3e-9, V_d = 1e-8 m^3 (Section 4.1.1)
  s.frequency = f;
  c.stages = {s};
  return c;
}

}  // namespace

TEST(LumpedCompressor, SccmConversion) {
  // 1 sccm = 1e-6 m^3/min of air at 0 degC, 101.325 kPa (1.2929 kg/m^3) = 2.15483e-8 kg/s
  EXPECT_NEAR(ml::sccm_to_kg_per_s(1.0), 2.15483e-8, 1e-13);                   // 6 printed digits
  EXPECT_NEAR(ml::kg_per_s_to_sccm(ml::sccm_to_kg_per_s(32.0)), 32.0, 1e-12);  // round trip
  // beta 2.45 sccm/kPa in kg/(s Pa); 2e-6 relative: 2.15483e-8 is rounded (exact
  // 1.2929e-6 / 60 = 2.1548333e-8, 1.5e-6 above it)
  EXPECT_NEAR(ml::sccm_per_kpa_to_si(2.45), 2.45 * 2.15483e-8 / 1000.0, 2e-6 * 5.28e-11);
}

TEST(LumpedCompressor, QuasiStaticDynamicValveReachesEq41) {
  // 10 Hz is 400x below the valve's 4 kHz resonance: the plate follows the
  // pressure, the chamber fills to P_in at V_max and the zero-flow ratio is
  // ((V_s + V_d)/V_d)^n = 1.44422 (Eq. 4-1); 0.5% for the small pressure drop the
  // valves still need to fill the chamber at 10 Hz
  const auto r = ml::max_pressure_rise(single(10.0));
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.max_pressure_ratio, ml::stage_pressure_ratio({3e-9, 1e-8}, kN), 0.005 * 1.44422);
}

TEST(LumpedCompressor, QuasiStaticIdealValveReachesEq41) {
  ml::Compressor c = single(10.0);
  c.valve.response = ml::ValveResponse::ideal;
  const auto r = ml::max_pressure_rise(c);
  ASSERT_TRUE(r.converged) << r.message;
  // 0.5%: the finite open area still needs a small pressure drop to fill the chamber.
  EXPECT_NEAR(r.max_pressure_ratio, 1.4442242620, 0.005 * 1.44422);
}

TEST(LumpedCompressor, MassConservedOverPeriodicCycle) {
  // Over one periodic cycle the inlet and outlet masses agree (the chamber holds
  // the same gas at both ends). Mass form (Eq. 4-7, default): BDF preserves the
  // linear invariant, so only the periodicity residual is left.
  ml::SolverOptions o;
  o.relative_tolerance = 1e-8;
  o.periodic_tolerance = 1e-10;
  o.max_cycles = 500;
  const auto op = ml::solve_periodic(single(1000.0), 20000.0, o);
  ASSERT_TRUE(op.converged) << op.message;
  EXPECT_LT(op.inlet_outlet_mismatch, 1e-6);         // 100 rtol: seat-event timing scatter
  EXPECT_LT(op.nodes[0].mass_balance_error, 1e-11);  // round-off + Newton tolerance
  // Pressure form (Eq. 4-10): mass conserved only to the integration error,
  // which falls with rtol (measured 5e-4, 1e-5, 3e-8 at 1e-6, 1e-8, 1e-10)
  std::vector<double> err;
  for (double rt : {1e-6, 1e-8, 1e-10}) {
    ml::SolverOptions p = o;
    p.chamber_state = ml::ChamberState::pressure;
    p.relative_tolerance = rt;
    p.max_cycles = 30;  // the mass error floor, not periodicity, is measured here
    p.min_cycles = 30;
    err.push_back(ml::solve_periodic(single(1000.0), 20000.0, p).nodes[0].mass_balance_error);
  }
  EXPECT_GT(err[0], 10.0 * err[1]);
  EXPECT_GT(err[1], 10.0 * err[2]);
  EXPECT_LT(err[2], 1e-6);
}

// Above the maximum pressure the outlet valve stays shut and, without a leak,
// nothing leaves the chamber: the periodic state has no net inflow either. The
// inlet valve still breathes (gas in and out each cycle) while the chamber
// fills ever more slowly, so the change per cycle alone falls below its
// tolerance long before the chamber stops gaining gas.
TEST(LumpedCompressor, APeriodicStateTakesInNoGasThatNeverLeaves) {
  const ml::Compressor c = single(1000.0);
  const double bp = 60e3;  // Eq. 4-1 gives 44.6 kPa at most
  const ml::OperatingPoint op = ml::solve_periodic(c, bp);
  ASSERT_TRUE(op.converged) << op.message;
  EXPECT_EQ(op.outlet_mass_flow, 0.0);
  ASSERT_GT(op.valves[0].forward_mass_flow, 0.0);  // the inlet valve breathes
  // The chamber exchanges less than 1e-2 of the flow scale rho0 V_s f, so its
  // net gain is held to periodic_tolerance (1e-5) of the flow scale.
  const double flow_scale = 1.225 * 3e-9 * 1000.0;
  EXPECT_LE(op.mass_residual, 1e-3);  // the criterion: mass_balance_tolerance 1e-3
  EXPECT_LE(std::abs(op.inlet_mass_flow), 1e-5 * flow_scale);

  // The change per cycle alone (the mass criterion switched off) accepts a
  // chamber still taking in twice that: 0.85 % of what its inlet valve passes.
  ml::SolverOptions change_only;
  change_only.mass_balance_tolerance = 1e9;
  const ml::OperatingPoint loose = ml::solve_periodic(c, bp, change_only);
  ASSERT_TRUE(loose.converged) << loose.message;
  EXPECT_GT(std::abs(loose.inlet_mass_flow), 1.5e-5 * flow_scale);
  EXPECT_LT(loose.cycles, op.cycles);
}

// A budget too small for the periodic state: the message says the state is
// still drifting (the first cycles from rest fill the chamber), not that it
// never repeats.
TEST(LumpedCompressor, ABudgetTooSmallIsReportedAsADrift) {
  const ml::Compressor c = single(1000.0);
  const double bp = 60e3;  // beyond zero flow: the chamber settles slowly
  ml::SolverOptions o;
  o.subharmonic_orders = 1;
  const ml::OperatingPoint full = ml::solve_periodic(c, bp, o);
  ASSERT_TRUE(full.converged) << full.message;
  ASSERT_GE(full.cycles, 40) << "the case needs a slow approach to test a drift";
  o.max_cycles = full.cycles / 2;
  const ml::OperatingPoint op = ml::solve_periodic(c, bp, o);
  ASSERT_FALSE(op.converged);
  EXPECT_NE(
      op.message.find("still drifting: over the last " + std::to_string(o.max_cycles) + " cycles"),
      std::string::npos)
      << op.message;
}

TEST(LumpedCompressor, BothChamberFormsAgree) {
  // Eq. 4-7 (mass) and Eq. 4-10 (pressure) are the same ODE: at rtol 1e-10 the
  // cycle-mean flows agree to the pressure form's mass error (3e-8): 1e-6
  ml::SolverOptions o;
  o.relative_tolerance = 1e-10;
  o.periodic_tolerance = 1e-7;
  const auto a = ml::solve_periodic(single(1000.0), 20000.0, o);
  o.chamber_state = ml::ChamberState::pressure;
  o.max_cycles = 40;
  const auto b = ml::solve_periodic(single(1000.0), 20000.0, o);
  EXPECT_NEAR(a.outlet_mass_flow, b.outlet_mass_flow, 1e-6 * a.outlet_mass_flow);
  EXPECT_NEAR(a.nodes[0].max_pressure, b.nodes[0].max_pressure, 1e-6 * a.nodes[0].max_pressure);
}

TEST(LumpedCompressor, FlowBoundedByDisplacementAndEfficiencyEq43) {
  // At zero back pressure the outlet flow is positive and below the displaced
  // mass rho0 V_s f (volumetric efficiency < 1); eps_f (Eq. 4-3) in (0, 1]; the
  // curve falls with back pressure and is zero beyond the Eq. 4-1 limit.
  const auto c = single(1000.0);
  const auto pts = ml::performance_curve(c, {0.0, 15000.0, 30000.0, 50000.0}, {}, 1);
  const double displaced = 1.225 * 3e-9 * 1000.0;
  EXPECT_GT(pts[0].outlet_mass_flow, 0.1 * displaced);
  EXPECT_LT(pts[0].outlet_mass_flow, displaced);
  EXPECT_GT(pts[0].rectification_efficiency[0], 0.0);
  EXPECT_LE(pts[0].rectification_efficiency[0], 1.0 + 1e-9);  // round-off above 1
  for (int i = 0; i < 3; ++i) EXPECT_GT(pts[i].outlet_mass_flow, pts[i + 1].outlet_mass_flow);
  EXPECT_EQ(pts[3].outlet_mass_flow, 0.0);  // 50 kPa > 44.4 kPa: the outlet never opens
  for (const auto& p : pts) EXPECT_TRUE(p.converged) << p.message;
}

TEST(LumpedCompressor, ParallelCurveIdenticalToSerial) {
  // every point is an independent deterministic solve with no shared state, so
  // the results are bitwise equal whatever the thread count
  std::vector<double> bps = {0.0, 8000.0, 16000.0, 24000.0, 32000.0, 40000.0};
  const auto s = ml::performance_curve(single(1000.0), bps, {}, 1);
  const auto p = ml::performance_curve(single(1000.0), bps, {}, 2);
  for (std::size_t i = 0; i < bps.size(); ++i) {
    EXPECT_EQ(s[i].outlet_mass_flow, p[i].outlet_mass_flow);
    EXPECT_EQ(s[i].nodes[0].max_pressure, p[i].nodes[0].max_pressure);
    EXPECT_EQ(s[i].cycles, p[i].cycles);
  }
}

TEST(LumpedCompressor, TraceMatchesPeriodicSolution) {
  ml::TraceOptions to;
  to.samples_per_cycle = 4000;
  const auto tr = ml::simulate(single(1000.0), 10000.0, {}, to);
  ASSERT_TRUE(tr.periodic.converged);
  ASSERT_EQ(tr.time.size(), 4001u);
  // starts from the periodic state (P -> m -> P round trip: round-off)
  EXPECT_NEAR(tr.node_pressures[0][0], tr.periodic.state.node_pressures[0], 1e-9 * 101325.0);
  // volume follows Eq. 4-11; round-off only
  for (std::size_t i = 0; i < tr.time.size(); i += 500) {
    const double v = 1e-8 + 1.5e-9 * (1 - std::cos(2 * std::numbers::pi * 1000.0 * tr.time[i]));
    EXPECT_NEAR(tr.node_volumes[0][i], v, 1e-22);
  }
  // trapezoid of the sampled outlet flow over the cycle vs the solver's quadrature;
  // 4000 samples with kinks at valve events: 1% (measured much closer)
  double m = 0.0;
  for (std::size_t i = 1; i < tr.time.size(); ++i)
    m += 0.5 * (tr.valve_mass_flows[1][i] + tr.valve_mass_flows[1][i - 1]) *
         (tr.time[i] - tr.time[i - 1]);
  m /= tr.time.back();
  EXPECT_NEAR(m, tr.periodic.valves[1].forward_mass_flow - tr.periodic.valves[1].reverse_mass_flow,
              0.01 * tr.periodic.outlet_mass_flow);
  // and the pressure at the end equals the start (periodic): 1e-5 of P0, the
  // periodic_tolerance on the cycle-start node pressures
  EXPECT_NEAR(tr.node_pressures[0].back(), tr.node_pressures[0].front(), 1e-5 * 101325.0);
}

TEST(LumpedCompressor, DiaphragmStrokeModel) {
  // (1) C_P = 0 and C_E U_a = V_s/2: the same chamber as the constant stroke
  ml::Compressor a = single(1000.0);
  ml::Compressor b = a;
  b.stages[0].stroke_model = ml::StrokeModel::diaphragm;
  b.stages[0].drive_amplitude = 30.0;  // 60 Vpp
  b.stages[0].electrical_compliance = 1.5e-9 / 30.0;
  const auto ra = ml::solve_periodic(a, 10000.0);
  const auto rb = ml::solve_periodic(b, 10000.0);
  EXPECT_NEAR(ra.outlet_mass_flow, rb.outlet_mass_flow, 1e-9 * ra.outlet_mass_flow);  // round-off
  // (2) C_P > 0: the trapped gas obeys P V^n = P_in (V_d + V_s)^n with
  // V = V_d + C_P (P - P_in) at the end of the drive stroke; solve that by
  // bisection and compare the quasi-static (10 Hz) maximum ratio; bar 0.5%
  ml::Compressor c = single(10.0);
  c.stages[0].stroke_model = ml::StrokeModel::diaphragm;
  c.stages[0].drive_amplitude = 30.0;
  c.stages[0].electrical_compliance = 1.5e-9 / 30.0;
  c.stages[0].pressure_compliance = 2e-14;  // m^3/Pa: 0.9e-9 m^3 at 45 kPa
  c.stages[0].reference_pressure = 101325.0;
  double lo = 101325.0, hi = 2e5;
  for (int i = 0; i < 200; ++i) {
    const double p = 0.5 * (lo + hi);
    const double v = 1e-8 + 2e-14 * (p - 101325.0);
    (p * std::pow(v, kN) > 101325.0 * std::pow(1.3e-8, kN) ? hi : lo) = p;
  }
  const double closed = lo / 101325.0;
  EXPECT_LT(closed, 1.40);  // the compliance costs a noticeable part of 1.444
  const auto r = ml::max_pressure_rise(c);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.max_pressure_ratio, closed, 0.005 * closed);
}

// The integrator's own accuracy, in units of its tolerance, as the SUNDIALS examples
// check their answers: twenty cycles from rest to a fixed end time, so each result is
// the ODE solution alone (no periodicity criterion), against a reference at rtol
// 1e-11. Compared are CVODE quadratures (cycle-mean net outlet flow, each valve's
// forward flow): err = |x - x_ref| / (rtol |x_ref|). Smooth ODEs land within a few
// rtol; each seat impact restarts the integration at a located root whose timing
// error the following flow inherits, amplified by the impact dynamics (the solver
// documents up to ~100 rtol on cycle means). The bound is 10x that, the SUNDIALS
// examples' own loosening of their check; the errors must also fall with rtol.
TEST(LumpedCompressor, CycleMeansAreWithinTheirToleranceOfATightReference) {
  auto run = [](double rtol) {
    ml::SolverOptions o;
    o.relative_tolerance = rtol;
    o.min_cycles = 20;
    o.max_cycles = 20;
    return ml::solve_periodic(single(1000.0), 20000.0, o);
  };
  auto means = [](const ml::OperatingPoint& op) {
    return std::vector<double>{op.outlet_mass_flow, op.valves[0].forward_mass_flow,
                               op.valves[1].forward_mass_flow};
  };
  const std::vector<double> ref = means(run(1e-11));
  std::vector<std::vector<double>> error;  // relative, per rtol and quantity
  for (double rtol : {1e-5, 1e-6, 1e-7, 1e-8}) {
    const std::vector<double> x = means(run(rtol));
    error.emplace_back();
    for (std::size_t q = 0; q < x.size(); ++q) {
      error.back().push_back(std::abs(x[q] / ref[q] - 1.0));
      std::printf("rtol %.0e, mean %zu: error %.1f rtol\n", rtol, q, error.back()[q] / rtol);
      EXPECT_LT(error.back()[q], 1000.0 * rtol);
    }
  }
  // Three decades of rtol buy at least 1.5 decades of accuracy, seat events included.
  for (std::size_t q = 0; q < ref.size(); ++q) EXPECT_GT(error.front()[q], 30.0 * error.back()[q]);
}
