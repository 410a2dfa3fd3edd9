// Radial Reynolds solver against closed forms: uniform gap (incompressible,
// isothermal compressible, slip) to round-off, squeeze film and a coned gap
// with the observed second-order convergence, plus the Eq. 3-5..3-27 helpers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/radial_reynolds.hpp"
#include "microcomp/core/errors.hpp"

namespace cfd = microcomp::cfd;
using std::numbers::pi;

namespace {

// Table 3-6 geometry, Appendix B air.
const cfd::RadialGap kGap{0.5e-3, 0.8e-3, 10e-6};
const microcomp::physics::Gas kAir{};
constexpr double kAmbient = 101325.0;

cfd::RadialReynoldsProblem uniform_problem(double h, double dp) {
  cfd::RadialReynoldsProblem p;
  p.inner_radius = kGap.inner_radius;
  p.outer_radius = kGap.outer_radius;
  p.gap_height = [h](double) { return h; };
  p.inlet_pressure = kAmbient + dp;
  p.outlet_pressure = kAmbient;
  return p;
}

double observed_order(double e_coarse, double e_fine) { return std::log2(e_coarse / e_fine); }

}  // namespace

TEST(RadialReynoldsUniformGap, IncompressibleFlowAndLoadMatchClosedForm) {
  for (int cells : {1, 7, 200}) {
    SCOPED_TRACE(cells);
    cfd::ReynoldsOptions o;
    o.cells = cells;
    const auto s = cfd::solve_radial_reynolds(uniform_problem(10e-6, 7000.0), kAir, o);
    // The cell flux integrates the log profile exactly: only round-off remains (1e-8 asked).
    const double q = cfd::lubrication_flow(kGap, kAir, 7000.0);  // Eq. 3-21
    EXPECT_NEAR(s.inlet_volume_flow / q, 1.0, 1e-10);
    EXPECT_NEAR(s.outlet_mass_flow / s.inlet_mass_flow, 1.0, 1e-12);
    EXPECT_NEAR(s.load / cfd::lubrication_load(kGap, 7000.0), 1.0, 1e-10);  // Eq. 3-19
  }
}

TEST(RadialReynoldsUniformGap, LoadEqualsViscousFormOfEq3_20) {
  // W = 3 mu (r2^2 - r1^2) Q / h^3 (Eq. 3-20) is the same load written with Q.
  const double q = cfd::lubrication_flow(kGap, kAir, 5000.0);
  const double w = 3.0 * kAir.viscosity * (0.8e-3 * 0.8e-3 - 0.5e-3 * 0.5e-3) * q / 1e-15;
  // Two closed forms of one quantity: only round-off (~1e-15) differs.
  EXPECT_NEAR(cfd::lubrication_load(kGap, 5000.0) / w, 1.0, 1e-12);
}

TEST(RadialReynoldsUniformGap, CompressibleAndSlipMatchClosedForms) {
  for (bool slip : {false, true}) {
    for (double dp : {7e3, 100e3}) {
      SCOPED_TRACE(::testing::Message() << "slip " << slip << " dp " << dp);
      cfd::ReynoldsOptions o;
      o.gas_model = cfd::GasModel::isothermal_compressible;
      o.slip = slip;
      o.cells = 50;
      const auto s = cfd::solve_radial_reynolds(uniform_problem(10e-6, dp), kAir, o);
      const double ref =
          cfd::compressible_lubrication_mass_flow(kGap, kAir, kAmbient + dp, kAmbient, slip);
      EXPECT_NEAR(s.inlet_mass_flow / ref, 1.0, 1e-10);  // exact per cell; Newton to 1e-12
      EXPECT_LT(s.newton_iterations, 10);  // quadratic Newton from the log profile: a few steps
    }
  }
}

TEST(RadialReynoldsUniformGap, CompressibleIsIncompressibleAtMeanDensity) {
  // p1^2 - p2^2 = dp (2 p2 + dp): the compressible flow is the incompressible
  // one at the mean density, 1 + dp/(2 p2) times larger.
  const double dp = 20e3;
  cfd::ReynoldsOptions o;
  o.gas_model = cfd::GasModel::isothermal_compressible;
  const auto c = cfd::solve_radial_reynolds(uniform_problem(10e-6, dp), kAir, o);
  const auto i = cfd::solve_radial_reynolds(uniform_problem(10e-6, dp), kAir, {});
  // Both exact per cell, Newton to rel_tol 1e-12: 1e-10 leaves room for the round-off.
  EXPECT_NEAR(c.inlet_mass_flow / i.inlet_mass_flow, 1.0 + dp / (2.0 * kAmbient), 1e-10);
}

TEST(RadialReynoldsUniformGap, SlipFactorIsOnePlusSixKnudsen) {
  cfd::ReynoldsOptions o;
  o.slip = true;
  const double h = 2e-6;
  const auto s = cfd::solve_radial_reynolds(uniform_problem(h, 1000.0), kAir, o);
  const auto n = cfd::solve_radial_reynolds(uniform_problem(h, 1000.0), kAir, {});
  // Incompressible: linear, slip factor exact per cell; the ratio is round-off from 1 + 6 Kn.
  EXPECT_NEAR(s.inlet_mass_flow / n.inlet_mass_flow, 1.0 + 6.0 * 68e-9 / h, 1e-12);
}

TEST(RadialReynoldsSqueezeFilm, ConvergesAtSecondOrderToClosedForm) {
  // Uniform gap rising at dh/dt: Q(r) = Q1 - pi hdot (r^2 - r1^2), so
  // Q1 = pi h^3 dp/(6 mu L) - pi hdot r1^2 + pi hdot (r2^2 - r1^2)/(2 L), L = ln(r2/r1).
  const double h = 10e-6, dp = 500.0, hdot = 0.05;
  const double r1 = kGap.inner_radius, r2 = kGap.outer_radius, L = std::log(r2 / r1);
  const double q1 = pi * h * h * h * dp / (6.0 * kAir.viscosity * L) - pi * hdot * r1 * r1 +
                    pi * hdot * (r2 * r2 - r1 * r1) / (2.0 * L);
  const double q2 = q1 - pi * hdot * (r2 * r2 - r1 * r1);
  double previous = 0.0;
  for (int cells : {25, 50, 100, 200}) {
    auto problem = uniform_problem(h, dp);
    problem.gap_rate = hdot;
    cfd::ReynoldsOptions o;
    o.cells = cells;
    const auto s = cfd::solve_radial_reynolds(problem, kAir, o);
    const double err = std::abs(s.inlet_volume_flow - q1) / std::abs(q1);
    // Mass is conserved exactly: what enters minus the squeezed volume leaves, so the outlet
    // error is the inlet error (10 % margin) plus round-off.
    EXPECT_NEAR((s.outlet_mass_flow / kAir.density - q2) / std::abs(q1), 0.0, 1.1 * err + 1e-13);
    if (previous > 0.0) {
      EXPECT_GT(observed_order(previous, err), 1.9) << cells;  // second-order scheme
    }
    previous = err;
  }
  EXPECT_LT(previous, 1e-4);  // O(dr^2): (dr / r1)^2 ~ 1e-5 at 200 cells
}

TEST(RadialReynoldsVaryingGap, ConedPlateConvergesAtSecondOrder) {
  // h(r) = h0 + alpha (r - r1); reference Q = pi dp / (6 mu int dr/(r h^3)), the
  // integral by composite 5-point Gauss-Legendre (independent of the solver).
  const double h0 = 5e-6, alpha = 0.02, dp = 2000.0;
  auto h = [&](double r) { return h0 + alpha * (r - kGap.inner_radius); };
  const double x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                       0.9061798459386640};
  const double wq[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                        0.2369268850561891, 0.2369268850561891};
  double integral = 0.0;
  const int m = 4000;
  const double dr = (kGap.outer_radius - kGap.inner_radius) / m;
  for (int i = 0; i < m; ++i)
    for (int k = 0; k < 5; ++k) {
      const double r = kGap.inner_radius + (i + 0.5 + 0.5 * x[k]) * dr;
      integral += 0.5 * dr * wq[k] / (r * std::pow(h(r), 3));
    }
  const double q_ref = pi * dp / (6.0 * kAir.viscosity * integral);
  double previous = 0.0;
  for (int cells : {20, 40, 80, 160}) {
    cfd::RadialReynoldsProblem p = uniform_problem(h0, dp);
    p.gap_height = h;
    cfd::ReynoldsOptions o;
    o.cells = cells;
    const double err =
        std::abs(cfd::solve_radial_reynolds(p, kAir, o).inlet_volume_flow - q_ref) / q_ref;
    if (previous > 0.0) {
      // Midpoint gap per cell: O(dr^2); 0.1 for the higher-order terms at 20 cells.
      EXPECT_NEAR(observed_order(previous, err), 2.0, 0.1) << cells;
    }
    previous = err;
  }
}

TEST(RadialGapClosedForms, LossFactorsEquilibriumGapAndFlowRegime) {
  // Eq. 3-21: the lubrication flow is the drop over 6 mu ln(r2/r1) / (pi h^3).
  // The same formulas with the same constants: every bound below is round-off (1e-13 to
  // 1e-10 relative).
  const double q = 1e-6;
  const double a1 = 6 * 1.983e-5 * std::log(1.6) / (pi * 1e-15);
  EXPECT_NEAR(cfd::lubrication_flow(kGap, kAir, a1 * q), q, 1e-12 * q);
  // Corrected Eq. 3-26: k h = W / xi.
  const double h2 = cfd::equilibrium_gap(kGap, 7000.0, 473.0, 1.0);
  EXPECT_NEAR(h2 * 473.0, cfd::lubrication_load(kGap, 7000.0), 1e-12);
  // Eq. 3-5..3-10 at r1: U = Q/(2 pi r1 h), Re = rho U 2h / mu, Ma = U/c.
  const double u = q / (2 * pi * 0.5e-3 * 10e-6);
  EXPECT_NEAR(cfd::reynolds_number(kGap, kAir, q, 0.5e-3), 1.225 * u * 20e-6 / 1.983e-5, 1e-9);
  EXPECT_NEAR(cfd::mach_number(kGap, kAir, q, 0.5e-3), u / 343.0, 1e-12);
  EXPECT_NEAR(cfd::knudsen_number(kGap, kAir), 68e-9 / 10e-6, 1e-15);
}

TEST(RadialReynoldsBadInput, NamesTheField) {
  auto expect_field = [](auto f, const std::string& field) {
    try {
      f();
      ADD_FAILURE() << "no InputError for " << field;
    } catch (const microcomp::InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  expect_field([] { cfd::solve_radial_reynolds(uniform_problem(0.0, 1000.0), kAir); },
               "problem.gap_height");
  expect_field([] { cfd::solve_radial_reynolds(uniform_problem(-1e-6, 1000.0), kAir); },
               "problem.gap_height");
  expect_field(
      [] {
        auto p = uniform_problem(1e-5, 1000.0);
        p.outer_radius = p.inner_radius;
        cfd::solve_radial_reynolds(p, kAir);
      },
      "problem.outer_radius");
  expect_field(
      [] {
        cfd::lubrication_flow({0.8e-3, 0.5e-3, 1e-5}, kAir, 1.0);
      },
      "gap.outer_radius");
  expect_field([] { cfd::lubrication_flow({0.5e-3, 0.8e-3, 0.0}, kAir, 1.0); }, "gap.gap_height");
}
