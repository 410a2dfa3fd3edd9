// The valve alone between two reservoirs (valve_response.hpp): Eq. 4-18..4-20
// with Bernoulli (Eq. 4-12..4-17) and lubrication (Eq. 3-14) flow, checked
// against the closed forms of a linear oscillator and of the flow laws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "microcomp/lumped/valve_response.hpp"

namespace ml = microcomp::lumped;

namespace {

constexpr double kPi = std::numbers::pi;

struct Peak {
  double t, z;
};

/// Local maxima of a sampled signal, refined by a parabola through 3 samples.
std::vector<Peak> peaks(const std::vector<double>& t, const std::vector<double>& z) {
  std::vector<Peak> out;
  for (std::size_t i = 1; i + 1 < z.size(); ++i) {
    if (z[i] > z[i - 1] && z[i] >= z[i + 1]) {
      const double a = z[i - 1], b = z[i], c = z[i + 1];
      const double den = a - 2 * b + c;
      const double off = den != 0.0 ? 0.5 * (a - c) / den : 0.0;
      const double h = t[i + 1] - t[i];
      out.push_back({t[i] + off * h, b - 0.25 * (a - c) * off});
    }
  }
  return out;
}

ml::ValveTrace step_trace(const ml::Valve& v, double dp, double duration = 5e-3) {
  ml::ValveDrive d;
  d.step = dp;
  ml::ValveTraceOptions o;
  o.duration = duration;
  o.samples = 20001;
  o.relative_tolerance = 1e-9;
  return ml::valve_response({v}, ml::Gas{}, d, o);
}

}  // namespace

TEST(LumpedValve, SevenKpaStepLiftsToStaticDeflection) {
  const ml::Valve v;  // Appendix B valve
  const auto tr = step_trace(v, 7000.0, 8e-3);
  // C_d A_v dp / k_v = 0.7 * 2.01e-6 * 7000 / 473 = 20.822 um (Figure 4-10: ~20 um)
  const double z_static = 0.7 * 2.01e-6 * 7000.0 / 473.0;
  EXPECT_NEAR(v.static_lift(7000.0), z_static, 1e-18);  // same formula: round-off on 2e-5 m
  // after 8 ms the ring-down has decayed by exp(-zeta w_n t) = e^-19; the ODE is
  // linear and solved at rtol 1e-9, so 1e-4 relative is generous
  EXPECT_NEAR(tr.lift[0].back(), z_static, 1e-4 * z_static);
  // Bernoulli flow at that lift, Eq. 4-12/4-16: C_f pi D z sqrt(2 rho_up dp), rho_up
  // from Eq. 4-9 at the upstream pressure; 1e-4 relative: the lift's own tolerance
  const ml::Gas g;
  const double rho_up = g.density_at(g.ambient_pressure + 7000.0);
  const double m_closed = 0.7 * kPi * 0.5e-3 * z_static * std::sqrt(2.0 * rho_up * 7000.0);
  EXPECT_NEAR(tr.mass_flow[0].back(), m_closed, 1e-4 * m_closed);
  EXPECT_EQ(tr.impacts[0], 0);    // an underdamped step from rest never returns to z = 0
  EXPECT_EQ(tr.lift_offs[0], 0);  // pushed open at t = 0: starts free, no lift-off event
}

TEST(LumpedValve, RingDownAtDampedNaturalFrequencyAndZetaByLogDecrement) {
  const ml::Valve v;
  const auto tr = step_trace(v, 7000.0);
  const double z_eq = v.static_lift(7000.0);
  const auto pk = peaks(tr.time, tr.lift[0]);
  ASSERT_GE(pk.size(), 11u);
  const int n = 10;
  // damped natural frequency from the peak spacing (Eq. 3-37) vs
  // sqrt(k/m)/(2 pi) sqrt(1 - zeta^2) = 3981.4 Hz; peaks are sampled every 0.25 us
  // (1/1000 period) and refined by parabolas: 1e-3 relative
  const double fd = n / (pk[n].t - pk[0].t);
  const double fd_closed = std::sqrt(473.0 / 7.49e-7) / (2 * kPi) * std::sqrt(1 - 0.095 * 0.095);
  EXPECT_NEAR(fd, fd_closed, 1e-3 * fd_closed);
  EXPECT_NEAR(fd, 3981.45, 4.0);  // the closed form's value, the same 1e-3
  // log decrement (Eq. 3-34/3-35) of the overshoot above the static lift
  const double delta = std::log((pk[0].z - z_eq) / (pk[n].z - z_eq)) / n;
  const double zeta = delta / std::sqrt(4 * kPi * kPi + delta * delta);
  // exact for a linear oscillator; the error is sampling/interpolation: 1e-3 relative
  EXPECT_NEAR(zeta, 0.095, 1e-3 * 0.095);
}

TEST(LumpedValve, TwoIdenticalValvesShareSimultaneousSeatEvents) {
  // Two identical valves in parallel, driven by the same 10 kPa sine at 5 kHz
  // (above the 4 kHz resonance: the plate slams onto the seat every cycle): their
  // impacts and lift-offs fall at the same instants and must both be handled.
  ml::ValveDrive d;
  d.amplitude = 10000.0;
  d.frequency = 5000.0;
  ml::ValveTraceOptions o;
  o.duration = 2e-3;
  o.samples = 4001;
  const ml::Valve v;
  const auto two = ml::valve_response({v, v}, ml::Gas{}, d, o);
  const auto one = ml::valve_response({v}, ml::Gas{}, d, o);
  ASSERT_GT(one.impacts[0], 5);
  EXPECT_EQ(two.impacts[0], two.impacts[1]);
  EXPECT_EQ(two.lift_offs[0], two.lift_offs[1]);
  EXPECT_EQ(two.impacts[0], one.impacts[0]);
  ASSERT_EQ(two.impact_times[0].size(), two.impact_times[1].size());
  for (std::size_t i = 0; i < two.impact_times[0].size(); ++i)
    EXPECT_EQ(two.impact_times[0][i], two.impact_times[1][i]);  // one root return each
  // identical states: both valves are the same equations in one system (only
  // round-off in the LU can differ); against the single valve run: rtol-level
  // differences of two step sequences, 1e-4 of the lift scale
  double zmax = 0.0, d12 = 0.0, d1 = 0.0;
  for (std::size_t i = 0; i < two.time.size(); ++i) {
    zmax = std::max(zmax, one.lift[0][i]);
    d12 = std::max(d12, std::abs(two.lift[0][i] - two.lift[1][i]));
    d1 = std::max(d1, std::abs(two.lift[0][i] - one.lift[0][i]));
  }
  EXPECT_LT(d12, 1e-12 * 1e3 * zmax);  // LU round-off (1e-12), 1e3 of room to grow over the steps
  EXPECT_LT(d1, 1e-4 * zmax);
}

TEST(LumpedValve, LubricationFlowMatchesEq321AtStaticLift) {
  ml::Valve v;
  v.flow_model = ml::ValveFlowModel::lubrication;
  v.xi1 = 1.0;
  v.xi2 = 0.0;
  const double dp = 3000.0;
  const auto tr = step_trace(v, dp, 8e-3);
  const double h = v.static_lift(dp);
  const ml::Gas g;
  // Eq. 3-21 (fixed plate at gap h): Q = pi h^3 dp / (6 xi1 mu ln(r2/r1)), m = rho_up Q;
  // 1e-4 relative: h^3 carries 3x the lift tolerance (3e-5)
  const double q = kPi * h * h * h * dp / (6.0 * g.viscosity * std::log(0.8 / 0.5));
  const double m = g.density_at(g.ambient_pressure + dp) * q;
  EXPECT_NEAR(tr.mass_flow[0].back(), m, 1e-4 * m);
}

TEST(LumpedValve, QuadraticLossRootSatisfiesEq314) {
  ml::Valve v;
  v.flow_model = ml::ValveFlowModel::lubrication;
  v.xi1 = 0.97;  // Table 3-7 at 10 um
  v.xi2 = 7.11;
  const double dp = 7000.0;
  const auto tr = step_trace(v, dp, 8e-3);
  const double h = tr.lift[0].back();
  const ml::Gas g;
  const double rho = g.density_at(g.ambient_pressure + dp);
  const double q = tr.mass_flow[0].back() / rho;
  // plug Q back into dp = a Q + b Q^2; round-off only (the root is solved in
  // closed form at the same h): 1e-10 relative
  const double a = 0.97 * 6.0 * g.viscosity * std::log(0.8 / 0.5) / (kPi * h * h * h);
  const double b = 7.11 * rho / (4.0 * kPi * kPi * h * h * 1.3e-3 * 1.3e-3);
  EXPECT_NEAR(a * q + b * q * q, dp, 1e-10 * dp);
  EXPECT_GT(b * q * q, 1e-3 * dp);  // the quadratic term matters at this gap
}

TEST(LumpedValve, LossTableInterpolatesXiInGap) {
  // table xi1 = 1 at 10 um and 3 at 30 um: at the 20.82 um static lift of 7 kPa
  // xi1 = 1 + 2 (20.822 - 10)/20 = 2.0822; flow = Eq. 3-21 with that xi1
  ml::Valve v;
  v.flow_model = ml::ValveFlowModel::loss_table;
  v.loss_table = {{10e-6, 1.0, 0.0}, {30e-6, 3.0, 0.0}};
  const double dp = 7000.0;
  const auto tr = step_trace(v, dp, 8e-3);
  const double h = tr.lift[0].back();
  const double xi1 = 1.0 + 2.0 * (h - 10e-6) / 20e-6;
  const ml::Gas g;
  const double m = g.density_at(g.ambient_pressure + dp) * kPi * h * h * h * dp /
                   (6.0 * xi1 * g.viscosity * std::log(0.8 / 0.5));
  EXPECT_NEAR(tr.mass_flow[0].back(), m, 1e-10 * m);  // same h: round-off only
}

TEST(LumpedValve, FlowTableOfOneLossLawRunsThatLaw) {
  // A flow table of Eq. 3-14 with xi1 = 0.97, xi2 = 7.11 at 5 and 30 um for air
  // at P0: the valve between reservoirs must pass the law's flow at its lift,
  // upstream gas denser than the table's (Reynolds similarity carries it).
  const ml::Gas g;
  const double xi1 = 0.97, xi2 = 7.11;
  const auto law = [&](double h, double rho, double dp) {
    const double a = xi1 * 6.0 * g.viscosity * std::log(0.8 / 0.5) / (kPi * h * h * h);
    const double b = xi2 * rho / (4.0 * kPi * kPi * h * h * 1.3e-3 * 1.3e-3);
    return 2.0 * dp / (a + std::sqrt(a * a + 4.0 * b * dp));
  };
  ml::Valve v;
  v.flow_model = ml::ValveFlowModel::flow_table;
  v.flow_table.density = g.density;
  v.flow_table.viscosity = g.viscosity;
  for (double h : {5e-6, 30e-6}) {
    ml::FlowTableRow row{h, {}, {}};
    for (double dp : {1000.0, 4000.0, 10000.0}) {
      row.pressure_drop.push_back(dp);
      row.volume_flow.push_back(law(h, g.density, dp));
    }
    v.flow_table.rows.push_back(row);
  }
  const double dp = 7000.0;
  const auto tr = step_trace(v, dp, 8e-3);
  const double h = tr.lift[0].back();
  const double rho = g.density_at(g.ambient_pressure + dp);
  const double m = rho * law(h, rho, dp);
  EXPECT_NEAR(tr.mass_flow[0].back(), m, 1e-10 * m);                 // same h: round-off only
  EXPECT_GT(std::abs(rho * law(h, g.density, dp) / m - 1.0), 1e-3);  // the density matters
}
