// Ring-down fit: zeta, f, m_eff (Eq. 3-33 to 3-37, Table 3-10).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "microcomp/core/errors.hpp"
#include "microcomp/fit/ring_down.hpp"
#include "synthetic.hpp"

namespace mf = microcomp::fit;
using microcomp::fit::test::Noise;
using microcomp::fit::test::rel_err;

namespace {

// Table 3-10 under load: zeta = 0.095, f = 4.0 kHz, k = 473 N/m (m_eff = k/omega^2 =
// 7.49e-7 kg); a 10 um release from a 2 um equilibrium offset.
constexpr double kZeta = 0.095, kF = 4000.0, kA = 10e-6, kPhi = 0.3, kXinf = 2e-6, kK = 473.0;

// `periods` periods sampled `per_period` times each; noise 1% of the amplitude.
mf::RingDownRecord make_record(int periods, int per_period, double noise_fraction, unsigned seed) {
  Noise noise(seed);
  mf::RingDownRecord rec;
  const int n = periods * per_period;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / (kF * per_period);
    rec.time.push_back(t);
    rec.displacement.push_back(mf::damped_sinusoid(t, kA, kZeta, kF, kPhi, kXinf) +
                               noise(noise_fraction * kA));
  }
  return rec;
}

}  // namespace

TEST(RingDown, RecoversZetaFrequencyAndMassFrom1PercentNoise) {
  mf::RingDownOptions opt;
  opt.stiffness = kK;
  const auto r = mf::fit_ring_down(make_record(8, 50, 0.01, 42u), opt);
  ASSERT_TRUE(r.fit.converged) << r.fit.message;
  ASSERT_TRUE(r.fit.covariance_ok);
  // 3 sigma: a correct covariance covers the truth 99.7% of the time. 2%: ~4.5 sigma of
  // zeta (sigma_zeta / zeta ~ 0.45% at 1% noise, 401 samples); f and m_eff are tighter.
  EXPECT_LT(std::abs(r.damping_ratio.value - kZeta), 3.0 * r.damping_ratio.sigma);
  EXPECT_LT(std::abs(r.natural_frequency.value - kF), 3.0 * r.natural_frequency.sigma);
  EXPECT_LT(rel_err(r.damping_ratio.value, kZeta), 0.02);
  EXPECT_LT(rel_err(r.natural_frequency.value, kF), 0.02);
  ASSERT_TRUE(r.effective_mass.has_value());
  const double m_true = kK / std::pow(2.0 * std::numbers::pi * kF, 2);
  // Table 3-10's mass (unit corrected), printed to 3 digits: half a unit of the last.
  EXPECT_NEAR(m_true, 7.49e-7, 0.005e-7);
  EXPECT_LT(std::abs(r.effective_mass->value - m_true), 3.0 * r.effective_mass->sigma);
  EXPECT_LT(rel_err(r.effective_mass->value, m_true), 0.02);
  // m_eff = k/omega^2 has sigma_m / m = 2 sigma_f / f (linear propagation): round-off.
  EXPECT_NEAR(r.effective_mass->sigma / r.effective_mass->value,
              2.0 * r.natural_frequency.sigma / r.natural_frequency.value, 1e-9);
  EXPECT_LT(rel_err(r.amplitude.value, kA), 0.02);
  EXPECT_LT(std::abs(r.offset.value - kXinf), 3.0 * r.offset.sigma);
  EXPECT_LT(std::abs(r.phase.value - kPhi), 3.0 * r.phase.sigma);
  std::printf(
      "[measured] zeta = %.5f +- %.5f (0.095), f = %.2f +- %.2f Hz (4000), m_eff = %.4g +- %.2g "
      "kg\n",
      r.damping_ratio.value, r.damping_ratio.sigma, r.natural_frequency.value,
      r.natural_frequency.sigma, r.effective_mass->value, r.effective_mass->sigma);
}

TEST(RingDown, LogDecrementAgreesWithFitOnCleanRecord) {
  // Clean record, 100 samples per period: the extrema (parabola-refined) give
  // delta and the peak spacing to ~1e-4; the bounds are 10x that.
  mf::RingDownOptions opt;
  const auto r = mf::fit_ring_down(make_record(8, 100, 0.0, 1u), opt);
  ASSERT_TRUE(r.fit.converged) << r.fit.message;
  ASSERT_TRUE(r.log_decrement.ok);
  EXPECT_GE(r.log_decrement.extrema, 6);
  EXPECT_LT(rel_err(r.log_decrement.damping_ratio, r.damping_ratio.value), 1e-3);
  std::printf(
      "[measured] clean: zeta fit %.6f, log decrement %.6f (%d extrema), f_d peaks %.2f Hz\n",
      r.damping_ratio.value, r.log_decrement.damping_ratio, r.log_decrement.extrema,
      r.log_decrement.damped_frequency);
  // Independently: Eq. 3-35 inverts delta = 2 pi zeta / sqrt(1 - zeta^2) exactly.
  const double delta_true = 2.0 * std::numbers::pi * kZeta / std::sqrt(1.0 - kZeta * kZeta);
  EXPECT_LT(rel_err(r.log_decrement.delta, delta_true), 1e-3);
  // Peak spacing (Eq. 3-37) gives the damped frequency f sqrt(1 - zeta^2).
  EXPECT_LT(rel_err(r.log_decrement.damped_frequency, kF * std::sqrt(1.0 - kZeta * kZeta)), 1e-3);
  // The clean fit itself is exact to the solver tolerance.
  EXPECT_NEAR(r.damping_ratio.value / kZeta, 1.0, 1e-6);
  EXPECT_NEAR(r.natural_frequency.value / kF, 1.0, 1e-6);
}

TEST(RingDown, SigmaShrinksAsOneOverSqrtN) {
  // Same 8 periods sampled 25..400 times per period: N x16, sigma /4. The noise
  // realisation differs per N (s varies ~1/sqrt(2N)): slope -0.5 +- 0.08.
  std::vector<double> ln_n, ln_s;
  for (int per : {25, 100, 400}) {
    const auto r = mf::fit_ring_down(make_record(8, per, 0.01, 300u + per));
    ASSERT_TRUE(r.fit.converged) << r.fit.message;
    ln_n.push_back(std::log(static_cast<double>(r.fit.points)));
    ln_s.push_back(std::log(r.damping_ratio.sigma));
  }
  EXPECT_NEAR((ln_s.back() - ln_s.front()) / (ln_n.back() - ln_n.front()), -0.5, 0.08);
}

TEST(RingDown, NonConvergenceIsReported) {
  // One iteration from a 25% wrong frequency cannot converge: the result says so.
  mf::RingDownOptions opt;
  opt.fit.max_iterations = 1;
  opt.frequency_guess = 3000.0;
  const auto r = mf::fit_ring_down(make_record(8, 50, 0.01, 3u), opt);
  EXPECT_FALSE(r.fit.converged);
  EXPECT_EQ(r.fit.termination, "NO_CONVERGENCE");
  EXPECT_NE(r.fit.message.find("did not converge"), std::string::npos) << r.fit.message;
  EXPECT_EQ(r.damping_ratio.sigma, 0.0);  // no uncertainty claimed for a non-result
}

TEST(RingDown, BadRecordsAreInputErrors) {
  auto rec = make_record(4, 20, 0.0, 1u);
  rec.displacement[7] = std::nan("");
  try {
    mf::fit_ring_down(rec);
    FAIL();
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "record.displacement[7]");
  }
  rec = make_record(4, 20, 0.0, 1u);
  rec.time[10] = rec.time[9];
  try {
    mf::fit_ring_down(rec);
    FAIL();
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "record.time[10]");
  }
  rec = make_record(4, 20, 0.0, 1u);
  rec.time.resize(3);
  rec.displacement.resize(3);
  EXPECT_THROW(mf::fit_ring_down(rec), microcomp::InputError);
  // A straight line has no oscillation to fit.
  mf::RingDownRecord line;
  for (int i = 0; i < 50; ++i) {
    line.time.push_back(i * 1e-5);
    line.displacement.push_back(i * 1e-7);
  }
  EXPECT_THROW(mf::fit_ring_down(line), microcomp::InputError);
}
