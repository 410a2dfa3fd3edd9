// The generic black-box fit (numeric differentiation, bounds, covariance).
#include <gtest/gtest.h>

#include <cmath>

#include "microcomp/core/errors.hpp"
#include "microcomp/fit/leak.hpp"
#include "microcomp/fit/least_squares.hpp"
#include "synthetic.hpp"

namespace mf = microcomp::fit;
using microcomp::fit::test::linspace;
using microcomp::fit::test::Noise;
using microcomp::fit::test::rel_err;

namespace {

// y = a exp(-t / tau) sampled on 0..5 ms, a = 3 kPa, tau = 1.2 ms, 1% noise of a.
struct Decay {
  std::vector<double> t, y;
};
Decay make_decay(std::size_t n, unsigned seed) {
  Noise noise(seed);
  Decay d;
  for (double t : linspace(0.0, 5e-3, n)) {
    d.t.push_back(t);
    d.y.push_back(3e3 * std::exp(-t / 1.2e-3) + noise(30.0));
  }
  return d;
}

mf::BlackBoxProblem decay_problem(const Decay& d) {
  mf::BlackBoxProblem p;
  p.parameters = {{"a", "Pa", 1e3, 1e3, 0.0}, {"tau", "s", 3e-3, 1e-3, 1e-6}};
  p.residual_count = d.t.size();
  p.residual_unit = "Pa";
  p.residuals = [&d](const std::vector<double>& x, std::vector<double>& r) {
    for (std::size_t i = 0; i < d.t.size(); ++i) r[i] = x[0] * std::exp(-d.t[i] / x[1]) - d.y[i];
    return true;
  };
  return p;
}

}  // namespace

TEST(BlackBox, RecoversDecayWithinThreeSigma) {
  const auto d = make_decay(60, 21u);
  const auto r = mf::fit_black_box(decay_problem(d));
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_TRUE(r.covariance_ok);
  // 3 sigma: covariance coverage; 2%: ~3 sigma_tau (0.7% for 1% noise on 60 points).
  EXPECT_LT(std::abs(r.estimate("a").value - 3e3), 3.0 * r.estimate("a").sigma);
  EXPECT_LT(std::abs(r.estimate("tau").value - 1.2e-3), 3.0 * r.estimate("tau").sigma);
  EXPECT_LT(rel_err(r.estimate("tau").value, 1.2e-3), 0.02);
  EXPECT_EQ(r.points, 60u);
}

TEST(BlackBox, AgreesWithAutodiffLeakFit) {
  // Two independent paths to the same numbers: the dedicated fit (automatic
  // derivatives) and the black box (central differences) on the same leak data.
  Noise noise(31u);
  std::vector<mf::LeakPoint> pts;
  for (double dp : linspace(500.0, 10e3, 20)) pts.push_back({dp, 5e-11 * dp + noise(5e-9)});
  mf::LeakOptions lo;
  lo.offset = true;
  const auto ref = mf::fit_leak(pts, lo);
  mf::BlackBoxProblem p;
  p.parameters = {{"beta", "kg/(s Pa)", 1e-11, 1e-11, 0.0}, {"M_0", "kg/s", 0.0, 1e-7}};
  p.residual_count = pts.size();
  p.residuals = [&pts](const std::vector<double>& x, std::vector<double>& r) {
    for (std::size_t i = 0; i < pts.size(); ++i)
      r[i] = x[0] * pts[i].back_pressure + x[1] - pts[i].mass_flow;
    return true;
  };
  const auto r = mf::fit_black_box(p);
  ASSERT_TRUE(r.converged && ref.fit.converged);
  // 1e-6: central differences on a linear model are exact up to rounding.
  EXPECT_NEAR(r.estimate("beta").value / ref.beta.value, 1.0, 1e-6);
  EXPECT_NEAR(r.estimate("beta").sigma / ref.beta.sigma, 1.0, 1e-6);
  EXPECT_NEAR(r.estimate("M_0").sigma / ref.offset.sigma, 1.0, 1e-6);
  EXPECT_NEAR(r.correlation[0][1], ref.fit.correlation[0][1], 1e-6);

  // Same with the Huber loss (per-point residual blocks over a cached model).
  pts[3].mass_flow *= 4.0;
  lo.fit.loss = mf::RobustLoss::huber;
  const auto ref_h = mf::fit_leak(pts, lo);
  const auto rh = mf::fit_black_box(p, lo.fit);
  ASSERT_TRUE(rh.converged && ref_h.fit.converged);
  EXPECT_NEAR(rh.estimate("beta").value / ref_h.beta.value, 1.0, 1e-6);
}

TEST(BlackBox, BoundsAreRespected) {
  // tau capped at 1 ms (below the true 1.2 ms): the fit ends on the bound.
  const auto d = make_decay(40, 22u);
  auto p = decay_problem(d);
  p.parameters[1].upper = 1e-3;
  p.parameters[1].initial = 0.5e-3;
  const auto r = mf::fit_black_box(p);
  EXPECT_LE(r.estimate("tau").value, 1e-3);
  EXPECT_NEAR(r.estimate("tau").value, 1e-3, 1e-12);  // active bound, solver tolerance
}

TEST(BlackBox, NonConvergenceIsReportedNotHidden) {
  // Rosenbrock from (-1.2, 1): two iterations are far from enough.
  mf::BlackBoxProblem p;
  p.parameters = {{"x", "-", -1.2, 1.0}, {"y", "-", 1.0, 1.0}};
  p.residual_count = 2;
  p.residuals = [](const std::vector<double>& x, std::vector<double>& r) {
    r[0] = 10.0 * (x[1] - x[0] * x[0]);
    r[1] = 1.0 - x[0];
    return true;
  };
  mf::FitOptions o;
  o.max_iterations = 2;
  const auto r = mf::fit_black_box(p, o);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("did not converge"), std::string::npos) << r.message;
  // With enough iterations it reaches (1, 1).
  const auto ok = mf::fit_black_box(p);
  ASSERT_TRUE(ok.converged) << ok.message;
  EXPECT_NEAR(ok.estimate("x").value, 1.0, 1e-6);  // solver tolerance
  EXPECT_NEAR(ok.estimate("y").value, 1.0, 1e-6);
}

TEST(BlackBox, UnidentifiableParametersAreFlagged) {
  // r = x0 + x1 - y_i: only the sum is determined; J^T J is singular.
  mf::BlackBoxProblem p;
  p.parameters = {{"x0", "-", 0.3, 1.0}, {"x1", "-", 0.1, 1.0}};
  p.residual_count = 5;
  p.residuals = [](const std::vector<double>& x, std::vector<double>& r) {
    for (int i = 0; i < 5; ++i) r[i] = x[0] + x[1] - (1.0 + 0.01 * (i - 2));
    return true;
  };
  const auto r = mf::fit_black_box(p);
  EXPECT_TRUE(r.converged);
  EXPECT_FALSE(r.covariance_ok);
  EXPECT_NE(r.message.find("not identifiable"), std::string::npos) << r.message;
  // Linear in the sum (the mean of the data, 1): one Gauss-Newton step solves it up to
  // rounding; 1e-9 leaves room for the rank-deficient solve.
  EXPECT_NEAR(r.estimate("x0").value + r.estimate("x1").value, 1.0, 1e-9);
}

TEST(BlackBox, IllPosedProblemsAreInputErrors) {
  const auto d = make_decay(10, 1u);
  auto p = decay_problem(d);
  p.residual_count = 1;  // fewer residuals than parameters
  EXPECT_THROW(mf::fit_black_box(p), microcomp::InputError);
  p = decay_problem(d);
  p.parameters[1].initial = 0.0;  // below its bound 1e-6
  EXPECT_THROW(mf::fit_black_box(p), microcomp::InputError);
  p = decay_problem(d);
  p.residuals = [](const std::vector<double>&, std::vector<double>& r) {
    r.assign(r.size(), std::nan(""));
    return true;
  };
  EXPECT_THROW(mf::fit_black_box(p), microcomp::InputError);
}
