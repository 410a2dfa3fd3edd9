// CLPT against the dissertation's Tables 3-3 and 3-4 (seed piezo disc,
// Appendix A materials), and the blocking pressure of Figure 3-10.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "microcomp/fem/clpt.hpp"

namespace mf = microcomp::fem;

namespace {

// The dissertation prints CLPT values truncated, not rounded: the exact
// value lies between the printed one and the printed one plus one unit of its last
// digit, on the side away from zero.
void expect_truncates_to(double value, double printed, double last_digit) {
  EXPECT_GE(std::abs(value), std::abs(printed)) << value << " vs printed " << printed;
  EXPECT_LT(std::abs(value), std::abs(printed) + last_digit) << value << " vs " << printed;
}

}  // namespace

// Sign convention: d31 = +175e-12 m/V (Appendix A), V > 0 expands the PZT on top of
// the brass, the center bulges to +z (towards the PZT). Table 3-3 values are positive.
TEST(FemClptValidation, Table3_3CenterDeflectionVersusVoltage) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const std::array<double, 4> volts{10, 60, 200, 400};
  const std::array<double, 4> printed_um{0.872, 5.23, 17.4, 34.89};
  const std::array<double, 4> last_digit_um{0.001, 0.01, 0.1, 0.01};
  for (std::size_t i = 0; i < volts.size(); ++i) {
    const double w_um =
        mf::solve_clpt(lam, mf::voltage_load(lam, volts[i])).center_deflection() * 1e6;
    // 1%: the table truncates to 3-4 digits, up to 0.6% of a value (17.4 um at 200 V).
    EXPECT_NEAR(w_um / printed_um[i], 1.0, 0.01) << volts[i] << " V";
    expect_truncates_to(w_um, printed_um[i], last_digit_um[i]);
  }
}

// Table 3-4: 60 V with a pressure that opposes the voltage bulge, i.e. acting on the
// top (PZT) face and pushing towards -z.
TEST(FemClptValidation, Table3_4CenterDeflectionUnderOpposingPressure) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const std::array<double, 4> kpa{0, 6, 10, 20};
  const std::array<double, 4> printed_um{5.23, 2.01, -0.128, -5.49};
  const std::array<double, 4> last_digit_um{0.01, 0.01, 0.001, 0.01};
  for (std::size_t i = 0; i < kpa.size(); ++i) {
    mf::PlateLoad load = mf::voltage_load(lam, 60.0);
    load.pressure = kpa[i] * 1e3;
    load.pressure_face = mf::Face::top;
    const double w_um = mf::solve_clpt(lam, load).center_deflection() * 1e6;
    // 2%: truncation is up to 0.8% of the small 10 kPa value (-0.128 um, last digit 0.001).
    EXPECT_NEAR(w_um / printed_um[i], 1.0, 0.02) << kpa[i] << " kPa";
    expect_truncates_to(w_um, printed_um[i], last_digit_um[i]);
    if (kpa[i] == 10) {
      // Near the blocking pressure w is a small difference of two ~5 um deflections, so
      // it is bounded absolutely: 0.03 um, ~0.6% of the 5.23 um voltage deflection.
      EXPECT_NEAR(w_um, printed_um[i], 0.03);
    }
  }
  // Blocking pressure at 60 V: between the 6 and 10 kPa rows, near 10 kPa (Fig. 3-10);
  // linear interpolation of the printed 6/10 kPa values gives 9.75 kPa.
  const auto c = mf::clpt_stroke_coefficients(lam, mf::Face::top);
  const double pb = mf::blocking_pressure(c, 60.0);
  EXPECT_NEAR(pb, 6e3 + 4e3 * 2.01 / (2.01 + 0.128), 30.0);  // printed-value truncation ~ 20 Pa
  // Consistency of Eq. 3-2: the stroke at the stroke-cancelling pressure is zero.
  const double ps = mf::stroke_cancelling_pressure(c, 60.0);
  EXPECT_NEAR(mf::stroke_volume(c, 60.0, ps), 0.0, 1e-12 * c.stroke_volume_per_volt * 60.0);
  EXPECT_LT(c.stroke_volume_per_pascal, 0.0);  // pressure on the PZT face reduces the stroke
}
