// Valve fluid-structure coupling: convergence study of the 7 kPa inlet step of the
// representative valve (r1 = 0.5 mm, r2 = 0.8 mm, h0 = 10 um, annular film with 48 rim
// segments) with the synthetic modal basis of cfd::synthetic_valve_basis (piston
// 5.76 kHz, k = 473 N/m; tilt 7.5 kHz; saddles 71 kHz; umbrella 124 kHz): zeta and f
// of fit::fit_ring_down against the time step (T/20 halved 3 times) and the mode count
// (1, 3, 6); the ring-down's centre equals the quasi-steady coupling's lift.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/valve_fsi.hpp"
#include "microcomp/fit/ring_down.hpp"
#include "synthetic_valve_basis.hpp"
#include "valve_fsi_test_helpers.hpp"

namespace cfd = microcomp::cfd;
namespace fit = microcomp::fit;

namespace {
const microcomp::physics::Gas kAir{};
constexpr double kR1 = 0.5e-3, kR2 = 0.8e-3;

using microcomp::test::fit_lift;
}  // namespace

// The 7 kPa step of the representative valve (synthetic modal basis, see
// cfd::synthetic_valve_basis): convergence in the time step and the mode count.
TEST(ValveTransient, SevenKilopascalStepConvergesInTimeStepAndModes) {
  const cfd::ValveFilm film = cfd::annular_valve_film(kR1, kR2, 10e-6, 48);
  const cfd::test::SyntheticValvePlate plate;  // piston 5.76 kHz, k = 473 N/m
  const double T = 1.0 / plate.piston_frequency;
  auto run = [&](int modes, double dt) {
    cfd::ValveTransientOptions o;
    o.time_step = dt;
    o.end_time = 12 * T;
    o.step_pressure = 7000.0;
    const cfd::ModalBasis basis = cfd::test::synthetic_valve_basis(film, plate, modes);
    const cfd::ValveTransient tr = cfd::simulate_valve_transient(film, kAir, basis, o);
    return fit_lift(tr);
  };
  const double dt0 = T / 20;
  std::vector<double> z, f;
  for (int h = 0; h < 4; ++h) {
    const fit::RingDownFit r = run(6, dt0 / (1 << h));
    z.push_back(r.damping_ratio.value);
    f.push_back(r.natural_frequency.value);
    std::printf("6 modes, dt = T/%d: zeta %.6f, f %.3f Hz, x_inf %.4f um\n", 20 << h, z.back(),
                f.back(), r.offset.value * 1e6);
  }
  for (int k = 2; k < 4; ++k) {
    // Successive differences shrink (towards 4x for second order); 2x allows the
    // pre-asymptotic coarse steps and the fit's own scatter; the floors (1e-6 in zeta ~ 5e-3,
    // 1e-3 Hz) are the fit's resolution once the differences reach it.
    EXPECT_LT(std::abs(z[k] - z[k - 1]), 0.5 * std::abs(z[k - 1] - z[k - 2]) + 1e-6);
    EXPECT_LT(std::abs(f[k] - f[k - 1]), 0.5 * std::abs(f[k - 1] - f[k - 2]) + 1e-3);
  }
  std::vector<double> zm, fm;
  for (int modes : {1, 3, 6}) {
    const fit::RingDownFit r = run(modes, dt0 / 4);
    zm.push_back(r.damping_ratio.value);
    fm.push_back(r.natural_frequency.value);
    std::printf("%d modes, dt = T/80: zeta %.6f, f %.3f Hz, x_inf %.4f um\n", modes, zm.back(),
                fm.back(), r.offset.value * 1e6);
  }
  // Tilt and saddle modes are not excited by an axisymmetric load (mesh asymmetry only):
  // 1 and 3 modes agree to 1e-3; the umbrella mode (124 kHz) barely changes the gap.
  EXPECT_NEAR(zm[1] / zm[0], 1.0, 1e-3);
  EXPECT_NEAR(fm[1] / fm[0], 1.0, 1e-4);
  EXPECT_NEAR(zm[2] / zm[0], 1.0, 0.05);
  EXPECT_NEAR(fm[2] / fm[0], 1.0, 1e-3);
  // The oscillation's centre is the quasi-steady equilibrium (film adds no stiffness):
  // rigid-plate coupling at 7 kPa on the same mesh.
  const cfd::ValveOperatingPoint qs = cfd::solve_valve_point(
      film, kAir, cfd::rigid_plate_deflection(film, plate.piston_stiffness), 7000.0);
  const fit::RingDownFit r1 = run(1, dt0 / 4);
  std::printf("x_inf %.4f um vs quasi-steady lift %.4f um\n", r1.offset.value * 1e6, qs.lift * 1e6);
  // 1e-3: the fit of a non-sinusoidal (h^-3 damping) large-amplitude ring-down
  // (observed 6e-5).
  EXPECT_NEAR(r1.offset.value / qs.lift, 1.0, 1e-3);
}
