// Valve models on forward curves (Table 3-9, Figure 3-32) and the Bernoulli C_f.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "microcomp/core/errors.hpp"
#include "microcomp/fit/valve_curve.hpp"
#include "synthetic.hpp"

namespace mf = microcomp::fit;
namespace physics = microcomp::physics;
using namespace microcomp::fit::test;  // kAir, linspace, Noise, rel_err

namespace {

// Table 3-9, 0.5 mm inlet hole: r1 = 0.25 mm (the hole's radius), r2 = 0.8 mm
// (Table 3-6 plate radius), Appendix B air. Inlet pressure 0.5 .. 10 kPa.
const physics::RadialGapGeometry kHole05{0.25e-3, 0.8e-3};

template <typename Model>
std::vector<mf::ValveCurvePoint> make_curve(Model q_of_p, std::size_t n, double noise_fraction,
                                            unsigned seed) {
  Noise noise(seed);
  std::vector<mf::ValveCurvePoint> pts;
  for (double p : linspace(500.0, 10e3, n)) {
    const double q = q_of_p(p);
    pts.push_back({p, q * (1.0 + noise(noise_fraction))});
  }
  return pts;
}

}  // namespace

TEST(ValveCurve, FlexibleModelMatchesCorrectedEquation3_26) {
  // h2 = p pi (r2^2 - r1^2) / (2 xi k_v ln(r2/r1)), Q2 = pi h2^3 p / (6 mu ln(r2/r1)).
  const double p = 7e3, l = std::log(0.8 / 0.25);
  const double h2 = p * std::numbers::pi * (0.64e-6 - 0.0625e-6) / (2.0 * 0.9 * 475.0 * l);
  const double q2 = std::numbers::pi * std::pow(h2, 3) * p / (6.0 * 1.983e-5 * l);
  // The closed forms written out with the same constants: rounding only.
  EXPECT_NEAR(mf::flexible_plate_flow(kHole05, kAir, 475.0, 0.9, 0.0, p) / q2, 1.0, 1e-12);
  EXPECT_NEAR(mf::fixed_plate_flow(kHole05, kAir, 7e-6, 0.3, p) /
                  (std::numbers::pi * std::pow(7e-6, 3) * p / (0.3 * 6.0 * 1.983e-5 * l)),
              1.0, 1e-12);  // Eq. 3-21; rounding only
}

TEST(ValveCurve, Table3_9FixedPlateRoundTrip) {
  // h = 7 um, xi1 = 0.3 (Table 3-9, fixed-plate model). Only h^3/xi1 is identifiable,
  // so each is refitted with the other given. 1%: 1% noise on 20 points gives sigma ~0.3%
  // on h^3/xi1, i.e. ~3 sigma on xi1 and ~10 on h (which enters cubed).
  for (double noise : {0.0, 0.01}) {
    // Noise-free, the fit converges on the model's own curve: 1e-5, the
    // parameters' share of Ceres' tolerances.
    const double bound = noise > 0.0 ? 0.01 : 1e-5;
    const auto pts = make_curve(
        [](double p) { return mf::fixed_plate_flow(kHole05, kAir, 7e-6, 0.3, p); }, 20, noise, 8u);
    mf::FixedPlateOptions o;
    o.loss_factor = 0.3;
    const auto rh = mf::fit_fixed_plate(pts, kHole05, kAir, o);
    ASSERT_TRUE(rh.fit.converged) << rh.fit.message;
    EXPECT_LT(rel_err(rh.fit.estimate("h").value, 7e-6), bound) << "noise " << noise;
    o.fit_gap = false;
    o.gap_height = 7e-6;
    const auto rx = mf::fit_fixed_plate(pts, kHole05, kAir, o);
    ASSERT_TRUE(rx.fit.converged) << rx.fit.message;
    EXPECT_LT(rel_err(rx.fit.estimate("xi1").value, 0.3), bound) << "noise " << noise;
    std::printf("[measured] fixed plate (noise %.0f%%): h = %.5g um (7), xi1 = %.5f (0.3)\n",
                noise * 100, rh.fit.estimate("h").value * 1e6, rx.fit.estimate("xi1").value);
    if (noise > 0) {
      EXPECT_LT(std::abs(rh.fit.estimate("h").value - 7e-6), 3.0 * rh.fit.estimate("h").sigma);
      EXPECT_LT(std::abs(rx.fit.estimate("xi1").value - 0.3), 3.0 * rx.fit.estimate("xi1").sigma);
    }
  }
}

TEST(ValveCurve, Table3_9FlexiblePlateRoundTrip) {
  // k_v = 475 N/m, xi = 0.9 (Table 3-9, flexible model, no initial gap): only xi k_v
  // is identifiable; each refitted with the other given, within 1%.
  for (double noise : {0.0, 0.01}) {
    const double bound = noise > 0.0 ? 0.01 : 1e-5;  // as the fixed plate's
    const auto pts = make_curve(
        [](double p) { return mf::flexible_plate_flow(kHole05, kAir, 475.0, 0.9, 0.0, p); }, 20,
        noise, 9u);
    mf::FlexiblePlateOptions o;
    o.stiffness = 475.0;
    const auto rx = mf::fit_flexible_plate(pts, kHole05, kAir, o);
    ASSERT_TRUE(rx.fit.converged) << rx.fit.message;
    EXPECT_LT(rel_err(rx.fit.estimate("xi").value, 0.9), bound) << "noise " << noise;
    o.fit_xi = false;
    o.xi = 0.9;
    const auto rk = mf::fit_flexible_plate(pts, kHole05, kAir, o);
    ASSERT_TRUE(rk.fit.converged) << rk.fit.message;
    EXPECT_LT(rel_err(rk.fit.estimate("k_v").value, 475.0), bound) << "noise " << noise;
    std::printf("[measured] flexible plate (noise %.0f%%): xi = %.5f (0.9), k_v = %.2f N/m (475)\n",
                noise * 100, rx.fit.estimate("xi").value, rk.fit.estimate("k_v").value);
    EXPECT_LT(rel_err(rk.fit.estimate("xi_k_v").value, 0.9 * 475.0), bound);
  }
}

TEST(ValveCurve, FlexiblePlateWithInitialGap) {
  // h0 = 4 um free beside xi: both recovered within 3 sigma and 2% at 1% noise.
  const auto pts = make_curve(
      [](double p) { return mf::flexible_plate_flow(kHole05, kAir, 475.0, 0.9, 4e-6, p); }, 40,
      0.01, 10u);
  mf::FlexiblePlateOptions o;
  o.fit_initial_gap = true;
  const auto r = mf::fit_flexible_plate(pts, kHole05, kAir, o);
  ASSERT_TRUE(r.fit.converged) << r.fit.message;
  const auto& xi = r.fit.estimate("xi");
  const auto& h0 = r.fit.estimate("h0");
  EXPECT_LT(std::abs(xi.value - 0.9), 3.0 * xi.sigma);
  EXPECT_LT(std::abs(h0.value - 4e-6), 3.0 * h0.sigma);
  EXPECT_LT(rel_err(xi.value, 0.9), 0.02);
  EXPECT_LT(rel_err(h0.value, 4e-6), 0.02);
}

TEST(ValveCurve, TwoRegimeCurveOfFigure3_32) {
  // Constant 7 um gap (xi1 = 0.3) until 3 kPa, then the plate lifts (k_v = 475, xi = 0.9).
  const auto model = [](double p) {
    return mf::two_regime_flow(kHole05, kAir, 7e-6, 0.3, 3e3, 475.0, 0.9, p);
  };
  // Below the lift the curve is the fixed plate (the same formula: rounding only); above it
  // the gap grows linearly.
  EXPECT_NEAR(model(2e3) / mf::fixed_plate_flow(kHole05, kAir, 7e-6, 0.3, 2e3), 1.0, 1e-12);
  for (double noise : {0.0, 0.01}) {
    mf::TwoRegimeOptions o;
    o.stiffness = 475.0;
    o.loss_factor = 0.3;
    const auto r = mf::fit_two_regime(make_curve(model, 40, noise, 12u), kHole05, kAir, o);
    ASSERT_TRUE(r.fit.converged) << r.fit.message;
    // 1e-4 noise-free (solver convergence only); 2% at 1% noise: ~2 sigma of p_lift
    // (sigma ~1%, the kink is the least determined), several sigma of h0 and xi.
    const double tol = noise > 0 ? 0.02 : 1e-4;
    EXPECT_LT(rel_err(r.fit.estimate("h0").value, 7e-6), tol);
    EXPECT_LT(rel_err(r.fit.estimate("p_lift").value, 3e3), tol);
    EXPECT_LT(rel_err(r.fit.estimate("xi").value, 0.9), tol);
    std::printf(
        "[measured] two-regime (noise %.0f%%): h0 = %.5g um (7), p_lift = %.5g Pa (3000), xi = "
        "%.5f (0.9)\n",
        noise * 100, r.fit.estimate("h0").value * 1e6, r.fit.estimate("p_lift").value,
        r.fit.estimate("xi").value);
    if (noise > 0) {
      for (const char* name : {"h0", "p_lift", "xi"}) {
        const double truth =
            std::string(name) == "h0" ? 7e-6 : (std::string(name) == "xi" ? 0.9 : 3e3);
        EXPECT_LT(std::abs(r.fit.estimate(name).value - truth), 3.0 * r.fit.estimate(name).sigma)
            << name;
      }
    }
  }
}

TEST(ValveCurve, FlowCoefficientOfBernoulliValve) {
  // m = C_f pi D z sqrt(2 rho dp), D = 0.5 mm, C_f = 0.7 (Appendix B); resolved points
  // at lifts 5..30 um and 1..10 kPa, 1% noise.
  Noise noise(14u);
  std::vector<mf::OrificeFlowPoint> pts;
  for (double z : {5e-6, 10e-6, 20e-6, 30e-6})
    for (double dp : linspace(1e3, 10e3, 10)) {
      const double m = 0.7 * std::numbers::pi * 0.5e-3 * z * std::sqrt(2.0 * 1.225 * dp);
      pts.push_back({dp, z, m * (1.0 + noise(0.01))});
    }
  const auto r = mf::fit_flow_coefficient(pts, 0.5e-3, 1.225);
  ASSERT_TRUE(r.fit.converged) << r.fit.message;
  const auto& cf = r.fit.estimate("C_f");
  EXPECT_LT(std::abs(cf.value - 0.7), 3.0 * cf.sigma);
  EXPECT_LT(rel_err(cf.value, 0.7), 0.02);
  std::printf("[measured] C_f = %.5f +- %.5f (0.7)\n", cf.value, cf.sigma);
  pts[3].opening = 0.0;
  try {
    mf::fit_flow_coefficient(pts, 0.5e-3, 1.225);
    FAIL();
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "points[3].opening");
  }
}

TEST(ValveCurve, BadCurvesAreInputErrors) {
  auto pts = make_curve([](double p) { return 1e-12 * p; }, 5, 0.0, 1u);
  pts[1].volume_flow = std::nan("");
  try {
    mf::fit_fixed_plate(pts, kHole05, kAir);
    FAIL();
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "points[1].volume_flow");
  }
  pts = make_curve([](double p) { return 1e-12 * p; }, 2, 0.0, 1u);
  EXPECT_THROW(mf::fit_two_regime(pts, kHole05, kAir), microcomp::InputError);  // 2 < 3 params
  EXPECT_THROW(mf::fit_fixed_plate(pts, {0.8e-3, 0.25e-3}, kAir), microcomp::InputError);
}
