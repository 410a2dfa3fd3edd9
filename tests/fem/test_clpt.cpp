// CLPT closed form: homogeneous-plate closed forms, volume integral, invariances.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "microcomp/fem/clpt.hpp"
#include "plate_references.hpp"

namespace mf = microcomp::fem;
using mf::testing::HomogeneousPlate;

namespace {

// 2 pi int r w dr by composite 5-point Gauss-Legendre, 400 panels per region.
double integrate_volume(const mf::ClptSolution& s) {
  static constexpr std::array<double, 5> x = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                              0.5384693101056831, 0.9061798459386640};
  static constexpr std::array<double, 5> w = {0.2369268850561891, 0.4786286704993665,
                                              0.5688888888888889, 0.4786286704993665,
                                              0.2369268850561891};
  double v = 0.0;
  for (const mf::ClptRegion& g : s.regions()) {
    const int panels = 400;
    const double a = g.stiffness.r_inner, h = (g.stiffness.r_outer - a) / panels;
    for (int p = 0; p < panels; ++p) {
      for (int i = 0; i < 5; ++i) {
        const double r = a + h * (p + 0.5 * (x[i] + 1));
        v += 0.5 * h * w[i] * r * s.deflection(r);
      }
    }
  }
  return 2 * std::numbers::pi * v;
}

}  // namespace

TEST(FemClpt, ClampedHomogeneousPlateMatchesClosedForm) {
  const HomogeneousPlate p;
  const double P = 1000.0;
  const auto s = mf::solve_clpt(p.laminate(mf::EdgeCondition::clamped),
                                mf::pressure_load(P, mf::Face::bottom));
  const double w0 = P * std::pow(p.a, 4) / (64 * p.D());  // Timoshenko, clamped
  // Closed form of the same ODE: only round-off of the equilibrated 3x3 solve.
  EXPECT_NEAR(s.center_deflection() / w0, 1.0, 1e-9);
  // Whole profile w = P (a^2 - r^2)^2 / (64 D) and volume pi a^2 w0 / 3.
  for (double r : {0.25 * p.a, 0.5 * p.a, 0.9 * p.a}) {
    EXPECT_NEAR(s.deflection(r) / (P * std::pow(p.a * p.a - r * r, 2) / (64 * p.D())), 1.0, 1e-9);
  }
  EXPECT_NEAR(s.displaced_volume() / (std::numbers::pi * p.a * p.a * w0 / 3), 1.0, 1e-9);
  // Edge moment of the clamped plate, M_r(a) = -P a^2 / 8 (about the midplane; with
  // our bottom-face reference the moment of N_r = 0 adds nothing). Round-off.
  EXPECT_NEAR(s.resultants(p.a).M_r / (-P * p.a * p.a / 8), 1.0, 1e-8);
}

TEST(FemClpt, SimplySupportedHomogeneousPlateMatchesClosedForm) {
  const HomogeneousPlate p;
  const double P = 1000.0;
  const auto s = mf::solve_clpt(p.laminate(mf::EdgeCondition::simply_supported),
                                mf::pressure_load(P, mf::Face::bottom));
  const double w0 = P * std::pow(p.a, 4) * (5 + p.nu) / (64 * p.D() * (1 + p.nu));
  EXPECT_NEAR(s.center_deflection() / w0, 1.0, 1e-9);               // closed form: round-off only
  EXPECT_NEAR(s.resultants(p.a).M_r / (P * p.a * p.a), 0.0, 1e-9);  // M_r(a) = 0 imposed
}

TEST(FemClpt, VolumeClosedFormEqualsNumericalIntegral) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  mf::PlateLoad load = mf::voltage_load(lam, 60.0);
  load.pressure = 5e3;
  const auto s = mf::solve_clpt(lam, load);
  // 2000 Gauss points on a smooth piecewise function: quadrature error << 1e-10.
  EXPECT_NEAR(s.displaced_volume() / integrate_volume(s), 1.0, 1e-10);
  // Appendix A's printed "(log(Ro) - 5)" instead of "- .5" would be wrong by far more.
}

TEST(FemClpt, ContinuityAndEdgeConditionsHold) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  mf::PlateLoad load = mf::voltage_load(lam, 60.0);
  load.pressure = 5e3;
  const auto s = mf::solve_clpt(lam, load);
  const double Ri = 7.5e-3, Ro = 10e-3, eps = 1e-9 * Ro;
  const double w0 = std::abs(s.center_deflection());
  // Interface conditions imposed by the solve: relative to the field scale, round-off.
  EXPECT_NEAR(s.deflection(Ri - eps), s.deflection(Ri + eps), 1e-8 * w0);
  const auto left = s.resultants(Ri - eps), right = s.resultants(Ri + eps);
  const double mscale = std::abs(s.resultants(1e-4).M_r);
  EXPECT_NEAR(left.M_r, right.M_r, 1e-6 * mscale);
  EXPECT_NEAR(left.N_r, right.N_r, 1e-6 * std::abs(s.resultants(1e-4).N_r));
  EXPECT_NEAR(s.deflection(Ro), 0.0, 1e-12 * w0);
  EXPECT_NEAR(s.slope(Ro), 0.0, 1e-10 * w0 / Ro);
  EXPECT_NEAR(s.radial_displacement(Ro), 0.0, 1e-12 * w0);
  EXPECT_LT(s.relative_residual(), 1e-12);
}

TEST(FemClpt, FullyCoveringPiezoOnClampedPlateDoesNotDeflect) {
  // Uniform free strain over the whole clamped plate is fully restrained: no w, no u
  // (the thermal-moment analogue). An independent invariant of the B != 0 coupling.
  mf::Laminate lam = mf::seed_piezo_disc();
  lam.layers[1].r_outer = lam.outer_radius;
  const auto s = mf::solve_clpt(lam, mf::voltage_load(lam, 100.0));
  const double scale = 8.7e-9;  // m: the deflection of the partial disc at 100 V
  EXPECT_NEAR(s.center_deflection(), 0.0, 1e-9 * scale);
}

TEST(FemClpt, FreeUnimorphMatchesTimoshenkoBimetal) {
  // Full-coverage PZT on brass, simply supported (M_r = N_r = 0 at Ro): uniform
  // spherical curvature, w = kappa (Ro^2 - r^2)/2. With equal Poisson ratios the
  // biaxial problem is Timoshenko's bimetal strip (1925) with mismatch strain
  // Lambda = d31 V / tp: kappa = 6 Lambda (1+m)^2 / (h [3(1+m)^2 + (1+mn)(m^2 + 1/(mn))]),
  // m = tp/td, n = Ep/Ed, h = tp + td. An independent check of the B != 0 coupling.
  mf::Laminate lam = mf::seed_piezo_disc();
  lam.edge = mf::EdgeCondition::simply_supported;
  lam.layers[0].poisson_ratio = lam.layers[1].poisson_ratio = 0.3;
  lam.layers[1].r_outer = lam.outer_radius;
  lam.layers[1].thickness = 0.15e-3;
  const double V = 100.0, tp = 0.15e-3, td = 0.21e-3;
  const double m = tp / td, n = 63.0 / 110.0, h = tp + td, lambda = 175e-12 * V / tp;
  const double kappa = 6 * lambda * (1 + m) * (1 + m) /
                       (h * (3 * (1 + m) * (1 + m) + (1 + m * n) * (m * m + 1 / (m * n))));
  const double w0 = kappa * lam.outer_radius * lam.outer_radius / 2;
  const auto s = mf::solve_clpt(lam, mf::voltage_load(lam, V));
  EXPECT_NEAR(s.center_deflection() / w0, 1.0, 1e-10);  // both exact: round-off
  EXPECT_NEAR(s.deflection(0.5 * lam.outer_radius) / (0.75 * w0), 1.0, 1e-10);
}

TEST(FemClpt, SplittingLayersChangesNothing) {
  // General N layers: brass as two 0.105 mm sheets and PZT as two 0.105 mm sheets at
  // V/2 each (same field) is the same plate. Round-off level.
  const mf::Laminate one = mf::seed_piezo_disc();
  mf::Laminate four;
  four.outer_radius = one.outer_radius;
  mf::AnnularLayer b = one.layers[0], pz = one.layers[1];
  b.thickness /= 2;
  pz.thickness /= 2;
  four.layers = {b, b, pz, pz};
  mf::PlateLoad l4 = mf::voltage_load(four, 30.0);
  l4.pressure = 3e3;
  mf::PlateLoad l1 = mf::voltage_load(one, 60.0);
  l1.pressure = 3e3;
  const auto s1 = mf::solve_clpt(one, l1), s4 = mf::solve_clpt(four, l4);
  EXPECT_NEAR(s4.center_deflection() / s1.center_deflection(), 1.0, 1e-11);
  EXPECT_NEAR(s4.displaced_volume() / s1.displaced_volume(), 1.0, 1e-11);
}
