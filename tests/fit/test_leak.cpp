// Reverse-leak coefficient beta (Eq. 3-28, 5-1, Table 3-8).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "microcomp/core/errors.hpp"
#include "microcomp/fit/leak.hpp"
#include "synthetic.hpp"

namespace mf = microcomp::fit;
using microcomp::fit::test::linspace;
using microcomp::fit::test::Noise;
using microcomp::fit::test::rel_err;

namespace {

constexpr double kSccm = 1.2929e-6 / 60.0;       // kg/s (0 degC, 101.325 kPa air)
constexpr double kBeta = 2.45 * kSccm / 1000.0;  // 2.45 sccm/kPa (Section 5.3.3)
constexpr double kOffset = 0.5 * kSccm;          // a flow-meter zero error

// n back pressures over 0.5..10 kPa; noise 1% of the full-scale leak flow.
std::vector<mf::LeakPoint> make_points(std::size_t n, unsigned seed, double offset = 0.0) {
  Noise noise(seed);
  std::vector<mf::LeakPoint> pts;
  for (double dp : linspace(500.0, 10e3, n))
    pts.push_back({dp, kBeta * dp + offset + noise(0.01 * kBeta * 10e3)});
  return pts;
}

}  // namespace

TEST(Leak, RecoversBetaFrom1PercentNoise) {
  const auto r = mf::fit_leak(make_points(20, 11u));
  ASSERT_TRUE(r.fit.converged) << r.fit.message;
  // 3 sigma: a correct covariance covers the truth 99.7% of the time. 2%: ~5 sigma
  // (sigma_beta / beta ~ 0.37% for 1% full-scale noise on 20 points).
  EXPECT_LT(std::abs(r.beta.value - kBeta), 3.0 * r.beta.sigma);

  std::printf("[measured] beta = %.5f +- %.5f sccm/kPa (2.45)\n", r.beta.value / kSccm * 1e3,
              r.beta.sigma / kSccm * 1e3);
  EXPECT_LT(rel_err(r.beta.value, kBeta), 0.02);
}

TEST(Leak, OffsetVariantMatchesOrdinaryLeastSquares) {
  // Independent reference: the closed-form straight-line regression
  // slope = Sxy/Sxx, sigma_slope = s/sqrt(Sxx), sigma_0 = s sqrt(1/n + xbar^2/Sxx).
  const auto pts = make_points(25, 12u, kOffset);
  mf::LeakOptions opt;
  opt.offset = true;
  const auto r = mf::fit_leak(pts, opt);
  ASSERT_TRUE(r.fit.converged) << r.fit.message;
  const double n = static_cast<double>(pts.size());
  double xbar = 0, ybar = 0;
  for (const auto& p : pts) xbar += p.back_pressure / n, ybar += p.mass_flow / n;
  double sxx = 0, sxy = 0;
  for (const auto& p : pts)
    sxx += (p.back_pressure - xbar) * (p.back_pressure - xbar),
        sxy += (p.back_pressure - xbar) * (p.mass_flow - ybar);
  const double slope = sxy / sxx, intercept = ybar - slope * xbar;
  double ssr = 0;
  for (const auto& p : pts) ssr += std::pow(p.mass_flow - slope * p.back_pressure - intercept, 2);
  const double s = std::sqrt(ssr / (n - 2));
  // 1e-6: Ceres' 1e-12 tolerances against exact arithmetic (a 1e-12 change of the cost
  // leaves ~sqrt(1e-12) in the parameters); the intercept, 0.5 sccm beside a line of
  // ~13 sccm at x_bar, inherits the slope's error amplified, hence 1e-5.
  EXPECT_NEAR(r.beta.value / slope, 1.0, 1e-6);
  EXPECT_NEAR(r.offset.value / intercept, 1.0, 1e-5);
  EXPECT_NEAR(r.beta.sigma / (s / std::sqrt(sxx)), 1.0, 1e-6);
  EXPECT_NEAR(r.offset.sigma / (s * std::sqrt(1.0 / n + xbar * xbar / sxx)), 1.0, 1e-6);
  EXPECT_NEAR(r.fit.correlation[0][1], -xbar / std::sqrt(xbar * xbar + sxx / n), 1e-6);
  EXPECT_LT(std::abs(r.beta.value - kBeta), 3.0 * r.beta.sigma);
  EXPECT_LT(std::abs(r.offset.value - kOffset), 3.0 * r.offset.sigma);
}

TEST(Leak, SigmaShrinksAsOneOverSqrtN) {
  std::vector<double> ln_n, ln_s;
  for (std::size_t n : {25u, 100u, 400u, 1600u}) {
    const auto r = mf::fit_leak(make_points(n, 50u + static_cast<unsigned>(n)));
    ln_n.push_back(std::log(static_cast<double>(n)));
    ln_s.push_back(std::log(r.beta.sigma));
  }
  // -1/2 in theory; s from N-1 dof varies ~14% at N = 25: +-0.08 on the slope.
  EXPECT_NEAR((ln_s.back() - ln_s.front()) / (ln_n.back() - ln_n.front()), -0.5, 0.08);
}

TEST(Leak, RobustLossResistsOutliers) {
  auto pts = make_points(30, 13u);
  pts[4].mass_flow *= 5.0;  // two gross outliers (a bubble in the collection tube)
  pts[21].mass_flow *= 3.0;
  const auto plain = mf::fit_leak(pts);
  mf::LeakOptions huber, cauchy;
  huber.fit.loss = mf::RobustLoss::huber;
  cauchy.fit.loss = mf::RobustLoss::cauchy;
  cauchy.fit.loss_scale = 2.385;
  const auto rh = mf::fit_leak(pts, huber);
  const auto rc = mf::fit_leak(pts, cauchy);
  ASSERT_TRUE(rh.fit.converged && rc.fit.converged);
  // Plain least squares is pulled off by > 5%; the robust losses stay within 2%
  // (Huber gives the outliers linear weight, so it is allowed the 2%; Cauchy 1%).
  EXPECT_GT(rel_err(plain.beta.value, kBeta), 0.05);
  EXPECT_LT(rel_err(rh.beta.value, kBeta), 0.02);
  EXPECT_LT(rel_err(rc.beta.value, kBeta), 0.01);
  std::printf("[measured] outliers: beta plain %+.2f%%, Huber %+.2f%%, Cauchy %+.2f%%\n",
              100 * (plain.beta.value / kBeta - 1), 100 * (rh.beta.value / kBeta - 1),
              100 * (rc.beta.value / kBeta - 1));
}

TEST(Leak, BadDataIsAnInputError) {
  auto pts = make_points(5, 1u);
  pts[2].back_pressure = std::numeric_limits<double>::infinity();
  try {
    mf::fit_leak(pts);
    FAIL();
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "points[2].back_pressure");
  }
  mf::LeakOptions opt;
  opt.offset = true;
  EXPECT_THROW(mf::fit_leak({{1000.0, 1e-8}}, opt), microcomp::InputError);  // 1 point, 2 params
  EXPECT_THROW(mf::fit_leak({{1000.0, 1e-8}, {1000.0, 2e-8}}), microcomp::InputError);  // no slope
}
