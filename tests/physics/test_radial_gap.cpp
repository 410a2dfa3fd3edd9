// The radial-gap closed forms against independent evaluations: the printed
// formulas written out by hand, the film load by quadrature of the logarithmic
// pressure profile, and the pressure-flow law inverted by its own quadratic.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "microcomp/physics/radial_gap.hpp"

namespace physics = microcomp::physics;
using std::numbers::pi;

namespace {
const physics::RadialGapGeometry kSeat{0.5e-3, 0.8e-3};  // Table 3-6: r1, r2
const physics::Gas kAir{};                               // Appendix B
constexpr double kGap = 30e-6;
}  // namespace

TEST(RadialGap, CoefficientsMatchEquations3_23And3_24) {
  const double c1 = 6.0 * 1.983e-5 * std::log(0.8 / 0.5) / (pi * std::pow(30e-6, 3));
  const double c2 = 1.225 / (4.0 * pi * pi * 30e-6 * 30e-6 * 1.3e-3 * 1.3e-3);
  // 1e-12: the same closed form evaluated twice, only rounding differs.
  EXPECT_NEAR(physics::viscous_coefficient(kSeat, kAir.viscosity, kGap) / c1, 1.0, 1e-12);
  EXPECT_NEAR(physics::inertial_coefficient(kSeat, kAir.density, kGap) / c2, 1.0, 1e-12);
}

TEST(RadialGap, Table3_7sOwnCoefficientsGiveOtherLossFactorsThanItPrints) {
  // Table 3-7's h = 20 um row prints a1 = 4e9, a2 = 5e14 and xi1 = 0.78, xi2 = 7.11;
  // Eq. 3-23/3-24 turn those a into xi1 = 1.798, xi2 = 10.89 (three printed digits).
  EXPECT_NEAR(4e9 / physics::viscous_coefficient(kSeat, kAir.viscosity, 20e-6), 1.798, 0.0005);
  EXPECT_NEAR(5e14 / physics::inertial_coefficient(kSeat, kAir.density, 20e-6), 10.89, 0.005);
}

TEST(RadialGap, FilmLoadIsTheIntegralOfTheLogarithmicProfile) {
  // p(r) = dp ln(r2/r) / ln(r2/r1) under the plate, dp over the hole: W = S dp
  // (Eq. 3-19). Composite Simpson on 2000 intervals: error ~ h^4 ~ 1e-14 relative.
  const double r1 = kSeat.inner_radius, r2 = kSeat.outer_radius, dp = 7000.0;
  const int n = 2000;
  const double h = (r2 - r1) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double r = r1 + i * h;
    const double f = dp * std::log(r2 / r) / std::log(r2 / r1) * 2.0 * pi * r;
    sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * f;
  }
  const double load = pi * r1 * r1 * dp + sum * h / 3.0;
  EXPECT_NEAR(physics::film_load_area(kSeat) * dp / load, 1.0, 1e-10);
}

TEST(RadialGap, SqueezeFilmDampingIsTheIntegralOfTheSqueezeProfile) {
  // (1/r)(r p')' = 12 mu v / h^3 with p(r1) = p(r2) = 0 has the solution
  // p = (3 mu v / h^3)(r^2 - r1^2) - (3 mu v / h^3)(r2^2 - r1^2) ln(r/r1) / ln(r2/r1);
  // the film force is -int 2 pi r p dr = -c v. Composite Simpson on 2000
  // intervals: error ~ h^4 ~ 1e-14 relative.
  const double r1 = kSeat.inner_radius, r2 = kSeat.outer_radius, mu = kAir.viscosity;
  const double k = 3.0 * mu / (kGap * kGap * kGap);  // v = 1 m/s
  const int n = 2000;
  const double h = (r2 - r1) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double r = r1 + i * h;
    const double p =
        k * (r * r - r1 * r1) - k * (r2 * r2 - r1 * r1) * std::log(r / r1) / std::log(r2 / r1);
    sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * 2.0 * pi * r * p;
  }
  const double c = -sum * h / 3.0;
  EXPECT_NEAR(physics::annulus_squeeze_film_damping(kSeat, mu, kGap) / c, 1.0, 1e-10);
  // The disc (no hole): p = 3 mu v (r^2 - R^2) / h^3, whose integral is
  // -3 pi mu v R^4 / (2 h^3) in closed form; the annulus form tends to it as
  // r1 -> 0, slowly (the ln term): 1 - 1 / ln(r2 / r1) = 0.952 at r1 = 1e-9 r2.
  const double disc = physics::disc_squeeze_film_damping(r2, mu, kGap);
  EXPECT_NEAR(disc / (1.5 * pi * mu * std::pow(r2, 4) / std::pow(kGap, 3)), 1.0, 1e-14);
  const double near_disc = physics::annulus_squeeze_film_damping({1e-9 * r2, r2}, mu, kGap) / disc;
  EXPECT_NEAR(near_disc, 1.0 - 1.0 / std::log(1e9), 1e-9);
}

TEST(RadialGap, LubricationFlowIsThePoiseuilleFluxOfTheLogProfile) {
  // Q = -2 pi r h^3/(12 mu) dp/dr at any r with dp/dr = -dp/(r ln(r2/r1)).
  const double dp = 5000.0, r = 0.65e-3;
  const double flux = 2.0 * pi * r * std::pow(kGap, 3) / (12.0 * kAir.viscosity) * dp /
                      (r * std::log(kSeat.outer_radius / kSeat.inner_radius));
  // The same closed form rearranged: rounding only.
  EXPECT_NEAR(physics::lubrication_flow(kSeat, kAir.viscosity, kGap, dp) / flux, 1.0, 1e-12);
  // xi1 scales the resistance, so it divides the flow.
  EXPECT_NEAR(physics::lubrication_flow(kSeat, kAir.viscosity, kGap, dp, 2.0) / flux, 0.5, 1e-12);
}

TEST(RadialGap, QuadraticLossFlowSolvesThePressureFlowLaw) {
  const double xi1 = 0.8, xi2 = 9.0;
  for (double p_loss : {1.0, 500.0, 15000.0}) {
    SCOPED_TRACE(p_loss);
    const double a = xi1 * physics::viscous_coefficient(kSeat, kAir.viscosity, kGap);
    const double b = xi2 * physics::inertial_coefficient(kSeat, kAir.density, kGap);
    const double q = physics::quadratic_loss_flow(a, b, p_loss);
    EXPECT_GT(q, 0.0);
    // Back through Eq. 3-22: round-off of a two-term sum.
    EXPECT_NEAR(physics::loss_factor_pressure_drop(kSeat, kAir, kGap, xi1, xi2, q) / p_loss, 1.0,
                1e-12);
  }
  // Without the inertial term it is the lubrication flow (a one-term division: round-off).
  const double a = physics::viscous_coefficient(kSeat, kAir.viscosity, kGap);
  EXPECT_NEAR(physics::quadratic_loss_flow(a, 0.0, 300.0) /
                  physics::lubrication_flow(kSeat, kAir.viscosity, kGap, 300.0),
              1.0, 1e-14);
}

TEST(RadialGap, CurtainFlowIsTheOrificeLawThroughTheCurtain) {
  // m = C_f (pi D z) sqrt(2 rho dp) for dp > 0, odd in dp.
  const double cf = 0.6, d = 1e-3, z = 20e-6, rho = 1.3, dp = 2000.0;
  const double m = cf * pi * d * z * std::sqrt(2.0 * rho * dp);  // the same product: round-off
  EXPECT_NEAR(physics::curtain_mass_flow(cf, d, z, rho, std::sqrt(dp)) / m, 1.0, 1e-14);
  EXPECT_NEAR(physics::curtain_mass_flow(cf, d, z, rho, -std::sqrt(dp)) / m, -1.0, 1e-14);
}
