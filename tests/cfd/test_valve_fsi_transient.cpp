// Valve fluid-structure coupling, transient part (modal plate + quasi-steady
// squeeze film, linearly implicit trapezoidal rule):
//  - a small-amplitude ring-down of a rigid disc on a spring, fitted with
//    fit::fit_ring_down, has zeta = c / (2 sqrt(k m)) with the closed-form squeeze
//    damping c = 3 pi mu R^4 / (2 h^3), and the undamped f (the film adds no stiffness);
//  - the scheme is second order in the time step (Richardson on the final state);
//  - the gap closing throws SolverError naming the time and the gap.
// The 7 kPa convergence study is in test_valve_fsi_convergence.cpp (slow).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/valve_fsi.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/fit/ring_down.hpp"
#include "valve_fsi_test_helpers.hpp"

namespace cfd = microcomp::cfd;
namespace fit = microcomp::fit;
using std::numbers::pi;

namespace {
const microcomp::physics::Gas kAir{};
constexpr double kR1 = 0.5e-3, kR2 = 0.8e-3, kK = 473.0, kF = 5760.0;
const double kMass = kK / std::pow(2 * pi * kF, 2);  // m_eff = k / omega^2 (Eq. 3-36)

using microcomp::test::fit_lift;
}  // namespace

TEST(ValveTransient, RigidDiscRingDownMatchesSqueezeFilmDamping) {
  // h0 = 25 um gives zeta ~ 0.09 (the dissertation's measured 0.095, Table 3-10).
  const double h0 = 25e-6, R = kR2, w0 = 0.05e-6;  // 0.2% of h0: c(h) ~ h^-3 varies by 0.6%
  const cfd::ValveFilm film = cfd::disc_film(R, h0, 64);
  const cfd::ModalBasis basis = cfd::rigid_piston_basis(film, kMass, kK);
  const double T = 1.0 / kF;
  cfd::ValveTransientOptions o;
  o.time_step = T / 100;
  o.end_time = 8 * T;
  o.inlet_pressure = [](double) { return 0.0; };
  o.initial_displacement = {w0 * std::sqrt(kMass)};  // w = q / sqrt(m)
  o.output_every = 2;                                // 50 samples per period for the fit
  const cfd::ValveTransient tr = cfd::simulate_valve_transient(film, kAir, basis, o);
  ASSERT_TRUE(tr.completed);
  EXPECT_EQ(tr.steps, 800);
  EXPECT_EQ(tr.samples.size(), 401u);
  const fit::RingDownFit f = fit_lift(tr);
  const double c = 3 * pi * kAir.viscosity * std::pow(R, 4) / (2 * h0 * h0 * h0);
  const double zeta_ref = c / (2 * std::sqrt(kK * kMass));
  std::printf(
      "rigid disc ring-down: zeta %.5f (closed form %.5f, rel err %.2e), f %.2f Hz "
      "(%.2f), %d steps, %d factorisations\n",
      f.damping_ratio.value, zeta_ref, f.damping_ratio.value / zeta_ref - 1,
      f.natural_frequency.value, kF, tr.steps, tr.factorisations);
  // 2%: mesh (P1 + polygon, ~5e-3 at 64 rim segments), amplitude nonlinearity (< 1e-4),
  // time step ((omega dt)^2 / 12 ~ 3e-4) are all well inside it.
  EXPECT_NEAR(f.damping_ratio.value / zeta_ref, 1.0, 0.02);
  // Against the FE film damping of the same mesh (C_00 = c_FE / m, zeta = C_00 / (2 omega)):
  // only the time step and the amplitude remain, 2e-3.
  const double zeta_fe = cfd::film_damping_matrix(film, kAir, basis)[0] / (2 * 2 * pi * kF);
  std::printf("zeta from the FE film damping %.5f (fit rel err %.2e)\n", zeta_fe,
              f.damping_ratio.value / zeta_fe - 1);
  EXPECT_NEAR(f.damping_ratio.value / zeta_fe, 1.0, 2e-3);
  // No film stiffness: f is the spring's; 2e-3 covers the time-step phase error.
  EXPECT_NEAR(f.natural_frequency.value / kF, 1.0, 2e-3);
  EXPECT_NEAR(f.offset.value, 0.0, 1e-3 * w0);  // no inlet pressure: rest at h0
  // Squeeze mass balance at every sample: rim outflow = -dh/dt * film area, exact in the
  // conservative reactions, so direct-solve round-off (1e-30 for hdot = 0 at t = 0).
  double area = 0.0;
  for (double a : cfd::film_vertex_areas(film)) area += a;
  for (std::size_t k = 0; k < tr.samples.size(); k += 47) {
    const auto& s = tr.samples[k];
    const double hdot = s.q_dot[0] / std::sqrt(kMass);
    EXPECT_NEAR(s.outflow, -hdot * area, 1e-9 * std::abs(hdot) * area + 1e-30);
  }
}

TEST(ValveTransient, TrapezoidalSchemeIsSecondOrder) {
  // State of a large-amplitude step response (c(h) strongly nonlinear) at 2.25 periods
  // for dt, dt/2, dt/4: the Richardson ratio of successive differences is 2^p. (At a
  // whole number of periods q is at an extremum, where the O(dt^2) phase error drops
  // out to first order and the ratio looks like 3.)
  const cfd::ValveFilm film = cfd::annular_valve_film(kR1, kR2, 10e-6, 32);
  const cfd::ModalBasis basis = cfd::rigid_piston_basis(film, kMass, kK);
  std::vector<double> q_end;
  for (int div : {40, 80, 160}) {
    cfd::ValveTransientOptions o;
    o.time_step = 1.0 / kF / div;
    o.end_time = 2.25 / kF;
    o.step_pressure = 5000.0;
    o.output_every = 1000000;  // first and last sample only
    const cfd::ValveTransient tr = cfd::simulate_valve_transient(film, kAir, basis, o);
    EXPECT_EQ(tr.samples.size(), 2u);
    EXPECT_NEAR(tr.samples.back().time, o.end_time, 1e-15);  // round-off on t ~ 4e-4 s
    q_end.push_back(tr.samples.back().q[0]);
  }
  const double order = std::log2((q_end[0] - q_end[1]) / (q_end[1] - q_end[2]));
  std::printf("time-step order (Richardson on q(2.25 T)): %.3f\n", order);
  EXPECT_NEAR(order, 2.0, 0.15);  // second order; 0.15 for the pre-asymptotic dt/T = 1/40
}

TEST(ValveTransient, ClosingGapThrowsSolverError) {
  const cfd::ValveFilm film = cfd::annular_valve_film(kR1, kR2, 10e-6, 24);
  const cfd::ModalBasis basis = cfd::rigid_piston_basis(film, kMass, kK);
  cfd::ValveTransientOptions o;
  o.time_step = 1e-6;
  o.end_time = 1e-3;
  o.step_pressure = 0.0;
  // Rigid piston flying towards the seat at 50 m/s: no film can stop it in 10 um.
  o.initial_velocity = {-50.0 * std::sqrt(kMass)};
  try {
    cfd::simulate_valve_transient(film, kAir, basis, o);
    ADD_FAILURE() << "expected SolverError";
  } catch (const microcomp::SolverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("gap closed"), std::string::npos) << what;
    EXPECT_NE(what.find("t = "), std::string::npos) << what;
    EXPECT_NE(what.find("min gap"), std::string::npos) << what;
  }
  o.initial_velocity = {1.0, 2.0};  // two values for one mode
  EXPECT_THROW(cfd::simulate_valve_transient(film, kAir, basis, o), microcomp::InputError);
}
