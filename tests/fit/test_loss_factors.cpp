// Loss factors xi1, xi2 from pressure-flow points (Eq. 3-22 to 3-24).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "microcomp/core/errors.hpp"
#include "microcomp/fit/loss_factors.hpp"
#include "synthetic.hpp"

namespace mf = microcomp::fit;
namespace physics = microcomp::physics;
using namespace microcomp::fit::test;  // kAir, linspace, Noise, rel_err

namespace {

// Table 3-6 geometry (r1 = 0.5 mm, r2 = 0.8 mm), Appendix B air; h = 30 um with
// the printed Table 3-7 factors at 30 um (xi1 = 0.59, xi2 = 9.59).
const physics::RadialGapGeometry kGeometry{0.5e-3, 0.8e-3};
constexpr double kGap = 30e-6;
constexpr double kXi1 = 0.59, kXi2 = 9.59;

// n points over Q in (0, q_max] m^3/s (at 5e-6 both terms matter: a1 Q ~ 2 kPa,
// a2 Q^2 ~ 5 kPa), Gaussian noise of 1% of each pressure. With `weighted` the
// fit is told those sigmas; else it is not (covariance scaled by s^2).
std::vector<mf::PressureFlowPoint> make_points(std::size_t n, unsigned seed, bool weighted = false,
                                               double q_max = 5e-6) {
  Noise noise(seed);
  std::vector<mf::PressureFlowPoint> pts;
  for (double q : linspace(q_max / static_cast<double>(n), q_max, n)) {
    const double p = physics::loss_factor_pressure_drop(kGeometry, kAir, kGap, kXi1, kXi2, q);
    pts.push_back({q, p * (1.0 + noise(0.01)), weighted ? 0.01 * p : 0.0});
  }
  return pts;
}

}  // namespace

TEST(LossFactors, RecoversXi1Xi2From1PercentNoise) {
  // N = 40, 1% noise, sigmas given (chi^2 weighting): the efficient estimator.
  const auto pts = make_points(40, 20261213u, true);
  const auto r = mf::fit_loss_factors(pts, kGeometry, kAir, kGap);
  ASSERT_TRUE(r.fit.converged) << r.fit.message;
  ASSERT_TRUE(r.fit.covariance_ok) << r.fit.message;
  EXPECT_TRUE(r.fit.weighted);
  // 3 sigma: a correct covariance covers the truth 99.7% of the time. 2%: ~4 sigma
  // (sigma_xi / xi ~ 0.5% for 1% noise on 40 weighted points).
  EXPECT_LT(std::abs(r.xi1.value - kXi1), 3.0 * r.xi1.sigma);
  EXPECT_LT(std::abs(r.xi2.value - kXi2), 3.0 * r.xi2.sigma);
  EXPECT_LT(rel_err(r.xi1.value, kXi1), 0.02);
  EXPECT_LT(rel_err(r.xi2.value, kXi2), 0.02);
  // a1 = xi1 * c1 exactly (Eq. 3-23), sigma scales the same way.
  const double c1 = physics::viscous_coefficient(kGeometry, kAir.viscosity, kGap);
  EXPECT_NEAR(r.a1.value / (r.xi1.value * c1), 1.0, 1e-12);  // rounding only
  EXPECT_NEAR(r.a1.sigma / (r.xi1.sigma * c1), 1.0, 1e-12);
  std::printf(
      "[measured] weighted N=%zu: xi1 = %.5f +- %.5f (true %.2f), xi2 = %.4f +- %.4f (true %.2f)\n",
      r.fit.points, r.xi1.value, r.xi1.sigma, kXi1, r.xi2.value, r.xi2.sigma, kXi2);
}

TEST(LossFactors, RecoversXi1Xi2WithUnknownWeights) {
  // Same noise, sigmas not given: the unweighted fit wastes the precise low-flow
  // points, so reaching 2% on xi1 takes N = 200 over Q <= 3e-6 (sigma ~0.7%).
  const auto pts = make_points(200, 20261214u, false, 3e-6);
  const auto r = mf::fit_loss_factors(pts, kGeometry, kAir, kGap);
  ASSERT_TRUE(r.fit.converged) << r.fit.message;
  EXPECT_FALSE(r.fit.weighted);
  EXPECT_LT(std::abs(r.xi1.value - kXi1), 3.0 * r.xi1.sigma);  // covariance coverage
  EXPECT_LT(std::abs(r.xi2.value - kXi2), 3.0 * r.xi2.sigma);
  EXPECT_LT(rel_err(r.xi1.value, kXi1), 0.02);  // ~3 sigma at sigma ~0.7% (above)
  EXPECT_LT(rel_err(r.xi2.value, kXi2), 0.02);
  // The residual sigma estimates the RMS noise, 1% of the RMS pressure, within
  // 15% (198 dof: ~5% one-sigma spread of s).
  double p2 = 0.0;
  for (const auto& p : pts)
    p2 += p.pressure_drop * p.pressure_drop / static_cast<double>(pts.size());
  EXPECT_NEAR(r.fit.residual_sigma / (0.01 * std::sqrt(p2)), 1.0, 0.15);
  std::printf("[measured] unweighted N=%zu: xi1 = %.5f +- %.5f, xi2 = %.4f +- %.4f\n", r.fit.points,
              r.xi1.value, r.xi1.sigma, r.xi2.value, r.xi2.sigma);
}

TEST(LossFactors, CovarianceEqualsLinearRegressionClosedForm) {
  // p = xi1 (c1 Q) + xi2 (c2 Q^2) is linear in (xi1, xi2): C = s^2 (X^T X)^-1.
  const auto pts = make_points(30, 7u);
  const auto r = mf::fit_loss_factors(pts, kGeometry, kAir, kGap);
  ASSERT_TRUE(r.fit.converged) << r.fit.message;
  const double c1 = physics::viscous_coefficient(kGeometry, kAir.viscosity, kGap);
  const double c2 = physics::inertial_coefficient(kGeometry, kAir.density, kGap);
  double s11 = 0, s12 = 0, s22 = 0, s1y = 0, s2y = 0;
  for (const auto& p : pts) {
    const double x1 = c1 * p.volume_flow, x2 = c2 * p.volume_flow * p.volume_flow;
    s11 += x1 * x1, s12 += x1 * x2, s22 += x2 * x2, s1y += x1 * p.pressure_drop,
        s2y += x2 * p.pressure_drop;
  }
  const double det = s11 * s22 - s12 * s12;
  const double xi1 = (s22 * s1y - s12 * s2y) / det, xi2 = (s11 * s2y - s12 * s1y) / det;
  double ssr = 0.0;
  for (const auto& p : pts) {
    const double e =
        xi1 * c1 * p.volume_flow + xi2 * c2 * p.volume_flow * p.volume_flow - p.pressure_drop;
    ssr += e * e;
  }
  const double s2 = ssr / static_cast<double>(pts.size() - 2);
  // 1e-6: Ceres stops at a relative cost change of 1e-12, the SVD is exact.
  EXPECT_NEAR(r.xi1.value / xi1, 1.0, 1e-6);
  EXPECT_NEAR(r.xi2.value / xi2, 1.0, 1e-6);
  EXPECT_NEAR(r.xi1.sigma / std::sqrt(s2 * s22 / det), 1.0, 1e-6);
  EXPECT_NEAR(r.xi2.sigma / std::sqrt(s2 * s11 / det), 1.0, 1e-6);
  EXPECT_NEAR(r.fit.correlation[0][1], -s12 / std::sqrt(s11 * s22), 1e-6);
}

// Least-squares slope of log(sigma(N)) over log(N).
double log_log_slope(const std::vector<double>& n, const std::vector<double>& sigma) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double k = static_cast<double>(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double x = std::log(n[i]), y = std::log(sigma[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

TEST(LossFactors, SigmaShrinksAsOneOverSqrtN) {
  std::vector<double> ns, s_weighted, s_unweighted;
  for (std::size_t n : {25u, 50u, 100u, 200u, 400u, 800u, 1600u}) {
    const unsigned seed = 99u + static_cast<unsigned>(n);
    const auto rw = mf::fit_loss_factors(make_points(n, seed, true), kGeometry, kAir, kGap);
    const auto ru = mf::fit_loss_factors(make_points(n, seed, false), kGeometry, kAir, kGap);
    ASSERT_TRUE(rw.fit.converged && ru.fit.converged);
    ns.push_back(static_cast<double>(n));
    s_weighted.push_back(rw.xi2.sigma);
    s_unweighted.push_back(ru.xi2.sigma);
  }
  // Given sigmas: C = (J^T W J)^-1 depends on the design only, slope -1/2 up to
  // the first point moving with N (q_max/N): +-0.03.
  EXPECT_NEAR(log_log_slope(ns, s_weighted), -0.5, 0.03);
  // Scaled by s^2: s itself scatters by ~1/sqrt(2(N-2)) (14% at N = 25), and the
  // heteroscedastic noise adds to it: +-0.1 on a 7-point regression over x64 in N.
  EXPECT_NEAR(log_log_slope(ns, s_unweighted), -0.5, 0.1);
  std::printf("[measured] sigma(xi2) slope over log N: weighted %.3f, unweighted %.3f\n",
              log_log_slope(ns, s_weighted), log_log_slope(ns, s_unweighted));
}

TEST(LossFactors, TableOverEightHeights) {
  // Table 3-7 heights 5..40 um; each curve made with its printed xi and refitted.
  const double h[] = {5e-6, 10e-6, 15e-6, 20e-6, 25e-6, 30e-6, 35e-6, 40e-6};
  const double xi1[] = {0.61, 0.97, 0.82, 0.78, 0.76, 0.59, 0.73, 0.62};
  const double xi2[] = {8.88, 7.11, 6.40, 7.11, 8.88, 9.59, 8.70, 11.37};
  std::vector<mf::GapPressureFlow> curves;
  for (int k = 0; k < 8; ++k) {
    mf::GapPressureFlow c{h[k], {}};
    // Flow range where the inertial term is 1x-3x the viscous one at the top:
    const double c1 = xi1[k] * physics::viscous_coefficient(kGeometry, kAir.viscosity, h[k]);
    const double c2 = xi2[k] * physics::inertial_coefficient(kGeometry, kAir.density, h[k]);
    for (double q : linspace(0.05, 1.0, 20))
      c.points.push_back(
          {q * 2.0 * c1 / c2, physics::loss_factor_pressure_drop(kGeometry, kAir, h[k], xi1[k],
                                                                 xi2[k], q * 2.0 * c1 / c2)});
    curves.push_back(c);
  }
  const auto table = mf::fit_loss_factor_table(curves, kGeometry, kAir);
  ASSERT_EQ(table.size(), 8u);
  for (int k = 0; k < 8; ++k) {
    ASSERT_TRUE(table[k].fit.converged) << table[k].fit.message;
    // Noise-free data: only the solver's 1e-12 tolerances separate fit and truth.
    EXPECT_NEAR(table[k].xi1.value / xi1[k], 1.0, 1e-6) << "h = " << h[k];
    EXPECT_NEAR(table[k].xi2.value / xi2[k], 1.0, 1e-6) << "h = " << h[k];
    EXPECT_DOUBLE_EQ(table[k].gap_height, h[k]);
  }
}

TEST(LossFactors, BadDataIsAnInputErrorNamingThePoint) {
  auto pts = make_points(10, 1u);
  pts[3].pressure_drop = std::nan("");
  try {
    mf::fit_loss_factors(pts, kGeometry, kAir, kGap);
    FAIL() << "NaN accepted";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "points[3].pressure_drop");
  }
  pts[3].pressure_drop = 1.0;
  pts[5].volume_flow = std::numeric_limits<double>::infinity();
  EXPECT_THROW(mf::fit_loss_factors(pts, kGeometry, kAir, kGap), microcomp::InputError);
  try {
    mf::fit_loss_factors({pts[0]}, kGeometry, kAir, kGap);
    FAIL() << "one point for two parameters accepted";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "points");
  }
  // Sigma for some points only.
  auto mixed = make_points(10, 1u);
  mixed[2].sigma = 1.0;
  EXPECT_THROW(mf::fit_loss_factors(mixed, kGeometry, kAir, kGap), microcomp::InputError);
  // In a table the error names the curve.
  try {
    mf::fit_loss_factor_table({{kGap, make_points(5, 2u)}, {kGap, {pts[0]}}}, kGeometry, kAir);
    FAIL();
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "curves[1].points");
  }
}
