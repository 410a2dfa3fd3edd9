// The dynamic stroke model: the diaphragm's modes as oscillators in the chamber
// gas, against the closed forms of its two limits (a sealed chamber's gas spring,
// the quasi-static diaphragm model) and its own work balance.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "microcomp/lumped/compressor.hpp"
#include "microcomp/lumped/performance.hpp"

namespace ml = microcomp::lumped;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kP0 = 101325.0;
constexpr double kN = 1.401;

/// A mass-normalised first mode of the size of the built-in disc's: 4.69 kHz,
/// theta = 1.23 N/(V kg^0.5), Gamma = 7.5e-3 m^2/kg^0.5 (C_E 1.06e-11 m^3/V,
/// C_P 6.5e-14 m^3/Pa).
ml::DiaphragmMode disc_mode(double damping_ratio) {
  ml::DiaphragmMode m;
  m.modal_stiffness = std::pow(2.0 * kPi * 4691.0, 2);
  m.damping_ratio = damping_ratio;
  m.force_per_volt = 1.23;
  m.volume_per_coordinate = 7.5e-3;
  return m;
}

ml::Compressor dynamic_stage(double frequency, double dead_volume, double amplitude,
                             double damping_ratio) {
  ml::Compressor c;
  ml::Stage s;
  s.stroke_model = ml::StrokeModel::dynamic;
  s.frequency = frequency;
  s.dead_volume = dead_volume;
  s.drive_amplitude = amplitude;
  s.reference_pressure = kP0;
  s.diaphragm_modes = {disc_mode(damping_ratio)};
  c.stages = {s};
  return c;
}

/// The sealed chamber (valves that pass no gas), undamped, diaphragm released
/// from a deflection that changes the volume by 1e-4: its free ring.
double sealed_ring_frequency(double dead_volume) {
  ml::Compressor c = dynamic_stage(200.0, dead_volume, 0.0, 0.0);
  c.valve.response = ml::ValveResponse::ideal;
  c.valve.ideal_open_area = 1e-30;  // m^2: no flow worth counting
  const ml::DiaphragmMode& m = c.stages[0].diaphragm_modes[0];
  ml::PeriodicState start;
  start.node_pressures = {kP0};
  start.lifts = start.velocities = {0.0, 0.0};
  start.seated = {1, 1};
  start.modal_coordinates = {1e-4 * dead_volume / m.volume_per_coordinate};
  start.modal_velocities = {0.0};
  ml::SolverOptions o;
  o.relative_tolerance = 1e-9;
  ml::TraceOptions t;
  t.from_periodic_state = false;
  t.initial_state = &start;
  t.samples_per_cycle = 40000;  // 1 ms at 200 Hz holds ~35 periods, ~1100 samples each
  const ml::Trace trace = ml::simulate(c, 0.0, o, t);
  return ml::oscillation_frequency(trace.time, trace.node_volumes[0]);
}

/// The gas-stiffened resonance of a sealed chamber: k + Gamma^2 / C_gas over m,
/// C_gas = V / (n P0) the chamber gas's volume compliance.
double sealed_closed_form(double dead_volume) {
  const ml::DiaphragmMode m = disc_mode(0.0);
  const double c_gas = dead_volume / (kN * kP0);
  return m.natural_frequency() * std::sqrt(1.0 + m.volume_per_coordinate * m.volume_per_coordinate /
                                                     (m.modal_stiffness * c_gas));
}

}  // namespace

// The chamber gas is a spring as stiff as the plate: sealed, the disc rings at
// f1 sqrt(1 + Gamma^2/(k C_gas)). At 1e-4 volume amplitude the gas's nonlinearity
// shifts it by O(1e-8); crossings interpolated on ~1100 samples per period and
// rtol 1e-9 time it to ~1e-6: 1e-5.
TEST(DynamicDiaphragm, SealedChamberRingsAtTheGasStiffenedFrequency) {
  const double expected = sealed_closed_form(7.86e-9);
  EXPECT_GT(expected, 1.4 * 4691.0);  // the gas stiffens the built-in disc by ~1.5
  EXPECT_NEAR(sealed_ring_frequency(7.86e-9), expected, 1e-5 * expected);
}

// A chamber 1000x larger is a soft spring: the ring is the free disc's f1 to
// 6e-4 (the closed form), and the integration follows the closed form as above.
TEST(DynamicDiaphragm, LargeChamberRingsAtTheFreeDiscFrequency) {
  const double expected = sealed_closed_form(7.86e-6);
  EXPECT_NEAR(expected, 4691.0, 1e-3 * 4691.0);
  EXPECT_NEAR(sealed_ring_frequency(7.86e-6), expected, 1e-5 * expected);
}

namespace {

/// Three mass-normalised modes of a clamped disc's axisymmetric family: the
/// first as disc_mode, the second and third at the clamped plate's eigenvalue
/// ratios 39.771/10.2158 and 89.104/10.2158, with the smaller, alternating net
/// volumes of their nodal rings.
std::vector<ml::DiaphragmMode> three_disc_modes() {
  std::vector<ml::DiaphragmMode> modes(3, disc_mode(0.0));
  const double f1 = 4691.0;
  const double ratio[3] = {1.0, 39.771 / 10.2158, 89.104 / 10.2158};
  const double gamma[3] = {7.5e-3, -2.1e-3, 1.1e-3};
  for (int k = 0; k < 3; ++k) {
    modes[k].modal_stiffness = std::pow(2.0 * kPi * f1 * ratio[k], 2);
    modes[k].volume_per_coordinate = gamma[k];
  }
  return modes;
}

}  // namespace

// With N modes the sealed chamber couples them through the one gas spring: the
// mass-normalised system q'' + (Omega^2 + g g^T) q = 0, g = Gamma / sqrt(C_gas),
// C_gas = V / (n P0), whose eigenvalues (a 3x3 symmetric eigenproblem, Eigen)
// are the coupled resonances. Released along one coupled mode shape, with the
// gas at the mass it holds at rest, the chamber rings at that one frequency.
// Same timing as the one-mode ring: 1e-5 (the third mode at ~41 kHz still has
// ~200 samples per period).
TEST(DynamicDiaphragm, ThreeSealedModesRingAtTheCoupledEigenfrequencies) {
  const double vd = 7.86e-9;
  const std::vector<ml::DiaphragmMode> modes = three_disc_modes();
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    a(k, k) = modes[k].modal_stiffness;
    g(k) = modes[k].volume_per_coordinate / std::sqrt(vd / (kN * kP0));
  }
  a += g * g.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  for (int j = 0; j < 3; ++j) {
    ml::Compressor c = dynamic_stage(200.0, vd, 0.0, 0.0);
    c.stages[0].diaphragm_modes = modes;
    c.valve.response = ml::ValveResponse::ideal;
    c.valve.ideal_open_area = 1e-30;
    const Eigen::Vector3d shape = eig.eigenvectors().col(j);
    double dv = 0.0;
    for (int k = 0; k < 3; ++k) dv += modes[k].volume_per_coordinate * shape(k);
    const double scale = 1e-4 * vd / std::abs(dv);
    ml::PeriodicState start;
    start.node_pressures = {kP0 * std::pow(vd / (vd + scale * dv), kN)};  // the rest mass
    start.lifts = start.velocities = {0.0, 0.0};
    start.seated = {1, 1};
    for (int k = 0; k < 3; ++k) start.modal_coordinates.push_back(scale * shape(k));
    start.modal_velocities.assign(3, 0.0);
    ml::SolverOptions o;
    o.relative_tolerance = 1e-9;
    ml::TraceOptions t;
    t.from_periodic_state = false;
    t.initial_state = &start;
    t.samples_per_cycle = 40000;
    const ml::Trace trace = ml::simulate(c, 0.0, o, t);
    const double expected = std::sqrt(eig.eigenvalues()(j)) / (2.0 * kPi);
    EXPECT_NEAR(ml::oscillation_frequency(trace.time, trace.node_volumes[0]), expected,
                1e-5 * expected)
        << "coupled mode " << j + 1;
  }
}

// Far below the disc's resonance (10 Hz against 4.7 kHz: dynamic amplification
// (f/f1)^2 = 5e-6) the modes follow the load: the chamber sees the diaphragm
// model's volume C_E U(t) + C_P (P - P_ref) with the modes' C_E and C_P, so the
// flow at a back pressure and the stroke agree to the integration tolerance
// (1e-6 rtol, cycle means to ~100 rtol: 1e-4).
TEST(DynamicDiaphragm, QuasiStaticLimitIsTheDiaphragmModel) {
  const ml::Compressor dynamic = dynamic_stage(10.0, 7.86e-9, 30.0, 0.02);
  ml::Compressor quasi_static = dynamic;
  ml::Stage& s = quasi_static.stages[0];
  s.stroke_model = ml::StrokeModel::diaphragm;
  s.electrical_compliance = dynamic.stages[0].modal_electrical_compliance();
  s.pressure_compliance = dynamic.stages[0].modal_pressure_compliance();
  for (double back_pressure : {0.0, 20000.0}) {
    SCOPED_TRACE(back_pressure);
    const ml::OperatingPoint a = ml::solve_periodic(dynamic, back_pressure);
    const ml::OperatingPoint b = ml::solve_periodic(quasi_static, back_pressure);
    ASSERT_TRUE(a.converged) << a.message;
    ASSERT_TRUE(b.converged) << b.message;
    const double stroke_a = a.nodes[0].max_volume - a.nodes[0].min_volume;
    const double stroke_b = b.nodes[0].max_volume - b.nodes[0].min_volume;
    EXPECT_NEAR(stroke_a, stroke_b, 1e-4 * stroke_b);
    EXPECT_NEAR(a.outlet_mass_flow, b.outlet_mass_flow, 1e-4 * std::abs(b.outlet_mass_flow));
  }
}

// Zero flow, quasi-static: the trapped gas compresses from V_d + 2 C_E U_a to the
// volume the plate yields to, V_d + C_P (P - P0), so P V^n = P0 (V_d + 2 C_E U_a)^n
// (bisection). The valves' small fill drop at 10 Hz costs < 0.5% (as for the
// kinematic models' quasi-static test).
TEST(DynamicDiaphragm, QuasiStaticMaximumRatioHasTheComplianceClosedForm) {
  const ml::Compressor c = dynamic_stage(10.0, 7.86e-9, 30.0, 0.02);
  const double ce = c.stages[0].modal_electrical_compliance();
  const double cp = c.stages[0].modal_pressure_compliance();
  const double v_max = 7.86e-9 + 2.0 * ce * 30.0;
  double lo = kP0, hi = 3.0 * kP0;
  for (int i = 0; i < 200; ++i) {
    const double p = 0.5 * (lo + hi);
    (p * std::pow(7.86e-9 + cp * (p - kP0), kN) > kP0 * std::pow(v_max, kN) ? hi : lo) = p;
  }
  const double closed = lo / kP0;
  const ml::MaxPressureResult r = ml::max_pressure_rise(c);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.max_pressure_ratio, closed, 0.005 * closed);
}

// Over a periodic cycle the modes' energy returns to its start, so the drive's
// work equals the damping's plus the work done on the gas. What is left is the
// change of the modal energy over the last cycle, of the order of the periodic
// tolerance (1e-7 here), plus the quadratures' error (rtol 1e-9): 1e-6.
TEST(DynamicDiaphragm, DriveWorkIsDampingPlusGasWorkOverACycle) {
  const ml::Compressor c = dynamic_stage(5800.0, 7.86e-9, 30.0, 0.02);
  ml::SolverOptions o;
  o.relative_tolerance = 1e-9;
  o.periodic_tolerance = 1e-7;
  const ml::OperatingPoint r = ml::solve_periodic(c, 3000.0, o);
  ASSERT_TRUE(r.converged) << r.message;
  const ml::NodeResult& n = r.nodes[0];
  EXPECT_GT(n.drive_power, 0.0);
  EXPECT_GT(n.damping_power, 0.0);
  EXPECT_NEAR(n.drive_power, n.damping_power + n.gas_power, 1e-6 * n.drive_power);
}

namespace {

/// The whole cycle's balance, printed for a reader of the test log.
void print_balance(const ml::EnergyBalance& e) {
  std::printf(
      "electrical %.9e dielectric %.6e damping %.6e compression %.6e throttling %.6e stored "
      "%.3e residual %.3e (%.2e)\nplates: pressure work %.6e damping %.6e impacts %.6e stored "
      "%.3e residual %.3e (%.2e)\n",
      e.electrical_input, e.dielectric_loss, e.diaphragm_damping, e.compression_power,
      e.flow_dissipation, e.stored_change, e.residual, e.residual / e.electrical_input,
      e.plate_pressure_work, e.plate_damping, e.impact_loss, e.plate_stored_change,
      e.plate_residual, e.plate_residual / e.plate_pressure_work);
}

/// Both balances of EnergyBalance closed to the quadratures' error. The terms are
/// CVODES quadratures at rtol 1e-9; cycle means inherit up to ~100 rtol from the
/// restarts at the seat events (SolverOptions), and the bound is 10x that, as the
/// SUNDIALS examples loosen theirs: 1e-6 of the power in.
void expect_closed(const ml::OperatingPoint& r) {
  const ml::EnergyBalance& e = r.energy;
  print_balance(e);
  EXPECT_GT(e.electrical_input, 0.0);
  EXPECT_NEAR(e.residual, 0.0, 1e-6 * e.electrical_input);
  EXPECT_NEAR(e.plate_residual, 0.0, 1e-6 * e.plate_pressure_work);
  for (const ml::ValveResult& v : r.valves) {
    // m (h(P_up) - h(P_down)) >= 0 at every instant: the flow runs down the pressure;
    // the slack is the quadrature's rtol 1e-9 of the power in
    EXPECT_GT(v.flow_dissipation, -1e-9 * e.electrical_input);
    EXPECT_GE(v.plate_damping, 0.0);
    EXPECT_GE(v.impact_loss, 0.0);
  }
}

ml::SolverOptions tight() {
  ml::SolverOptions o;
  o.relative_tolerance = 1e-9;
  o.periodic_tolerance = 1e-7;
  return o;
}

}  // namespace

// Where the electrical power goes: the piezo's dielectric loss, the plate's
// damping, and through the gas either to the outlet (compression power
// m h(P_out)) or into the valves' throttling; the plates' own balance beside it.
TEST(EnergyBalance, ElectricalEnergyIsDampingCompressionAndThrottling) {
  ml::Compressor c = dynamic_stage(5800.0, 7.86e-9, 30.0, 0.02);
  c.stages[0].clamped_capacitance = 8e-9;
  c.stages[0].dielectric_loss_tangent = 0.02;
  const ml::OperatingPoint r = ml::solve_periodic(c, 3000.0, tight());
  ASSERT_TRUE(r.converged) << r.message;
  expect_closed(r);
  // omega C0 U_a^2 tan_d / 2, to round-off
  const double dielectric = 2.0 * kPi * 5800.0 * 8e-9 * 30.0 * 30.0 * 0.02 / 2.0;
  EXPECT_NEAR(r.energy.dielectric_loss, dielectric, 1e-12 * dielectric);
}

// Two stages with a plenum between them, plates resting open at their bonded gap
// with a lift stop and a seated leak: every valve, impact and node in one balance.
TEST(EnergyBalance, TwoStagesWithAPlenumRestGapsAndStops) {
  ml::Compressor c = dynamic_stage(5800.0, 7.86e-9, 30.0, 0.02);
  c.stages.push_back(c.stages[0]);
  c.stages[1].phase = kPi;
  c.interconnect_volumes = {2e-8};
  c.valve.initial_gap = 5e-6;
  c.valve.lift_stop = 30e-6;
  c.valve.reverse_leak_coefficient = 1e-12;
  const ml::OperatingPoint r = ml::solve_periodic(c, 1000.0, tight());
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_EQ(r.valves.size(), 4u);
  expect_closed(r);
  long stops = 0;
  for (const ml::ValveResult& v : r.valves) stops += v.stop_impacts;
  EXPECT_GT(stops, 0);  // the stop takes part
}

// With an isothermal gas (n = 1) the polytropic head is (P0/rho0) ln(P/P0): the
// compression power of the balance is the isothermal pneumatic power, two
// quadratures of the one outlet flow (1e-6 as above).
TEST(EnergyBalance, IsothermalCompressionPowerIsThePneumaticPower) {
  ml::Compressor c = dynamic_stage(1000.0, 7.86e-9, 30.0, 0.02);
  c.gas.polytropic_index = 1.0;
  const ml::OperatingPoint r = ml::solve_periodic(c, 500.0, tight());
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_GT(r.outlet_mass_flow, 0.0);
  expect_closed(r);
  EXPECT_NEAR(r.energy.compression_power, r.pneumatic_power, 1e-6 * r.pneumatic_power);
}
