// The searches over operating points: the first zero-flow crossing of a flow
// curve that changes sign more than once, and the drive moved to another
// frequency with a stroke that follows the diaphragm's receptance.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "microcomp/core/errors.hpp"
#include "microcomp/lumped/performance.hpp"

namespace ml = microcomp::lumped;

namespace {

// A flow curve that falls through zero at 1, comes back at 3 and falls again at 5.
double three_crossings(double x) { return -(x - 1.0) * (x - 3.0) * (x - 5.0); }

}  // namespace

TEST(ZeroCrossingScan, ReturnsTheFirstCrossingAndReportsTheOthers) {
  int calls = 0;
  auto g = [&](double x) {
    ++calls;
    return three_crossings(x);
  };
  const ml::ZeroCrossingScan s = ml::scan_zero_crossings(g, g(0.0), 6.4, 100.0, 8, 1e-10, 100);
  ASSERT_TRUE(s.found);
  EXPECT_TRUE(s.converged);
  EXPECT_NEAR(s.first, 1.0, 1e-9);  // Brent's tolerance
  ASSERT_EQ(s.further.size(), 2u);
  EXPECT_NEAR(s.further[0], 3.0, 1e-9);
  EXPECT_NEAR(s.further[1], 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.scanned_to, 6.4);
  EXPECT_GT(calls, 9);  // the grid and the refinements
}

TEST(ZeroCrossingScan, BrentFromTheTopWouldLandOnTheLastCrossing) {
  // The same curve bracketed by its ends only (0 and 6.4) has g(0) > 0 > g(6.4):
  // any bracketing root finder started there may converge to 1, 3 or 5. The
  // scan must not depend on that: it is 1 however coarse the grid, as long as
  // the first step does not hold two crossings.
  for (int intervals : {3, 4, 8, 16}) {
    const ml::ZeroCrossingScan s = ml::scan_zero_crossings(three_crossings, three_crossings(0.0),
                                                           6.4, 100.0, intervals, 1e-10, 100);
    ASSERT_TRUE(s.found) << intervals;
    EXPECT_NEAR(s.first, 1.0, 1e-9) << intervals;
  }
}

TEST(ZeroCrossingScan, GrowsTheRangeUntilTheFlowFalls) {
  auto g = [](double x) { return 10.0 - x; };
  const ml::ZeroCrossingScan s = ml::scan_zero_crossings(g, g(0.0), 2.0, 100.0, 4, 1e-12, 100);
  ASSERT_TRUE(s.found);
  EXPECT_NEAR(s.first, 10.0, 1e-9);
  EXPECT_TRUE(s.further.empty());
  EXPECT_DOUBLE_EQ(s.scanned_to, 16.0);  // 2, 4, 8, 16
  const ml::ZeroCrossingScan none =
      ml::scan_zero_crossings([](double) { return 1.0; }, 1.0, 2.0, 20.0, 4, 1e-12, 100);
  EXPECT_FALSE(none.found);
  EXPECT_DOUBLE_EQ(none.scanned_to, 20.0);
  EXPECT_THROW(ml::scan_zero_crossings(g, 10.0, 2.0, 100.0, 0, 1e-12, 100), microcomp::InputError);
}

TEST(StageDrive, AStrokeWithAReceptanceFollowsTheFrequency) {
  // One mode at 4 kHz with 2 % damping and no residual: S(f) = a / (w1^2 - w^2 + 2 i z w1 w).
  microcomp::ModalReceptance s;
  s.damping_ratio = 0.02;
  s.omega_squared = {std::pow(2.0 * std::numbers::pi * 4000.0, 2)};
  s.modal_weight = {1e-10 * s.omega_squared[0]};  // 1e-10 m^3/V at zero frequency
  EXPECT_DOUBLE_EQ(s.static_value(), 1e-10);
  ml::Stage st;
  st.frequency = 1000.0;
  st.drive_phase = 0.3;
  st.drive_amplitude = 30.0;
  st.volume_per_volt = s;
  st.stroke_volume = 2.0 * std::abs(s.at(1000.0)) * 30.0;
  st.phase = 0.3 + std::arg(s.at(1000.0));
  st.scale_stroke(1.5);  // a calibration survives the move
  st.set_drive(3900.0, -0.2);
  // the same receptance evaluated twice: round-off
  EXPECT_NEAR(st.stroke_volume, 1.5 * 2.0 * std::abs(s.at(3900.0)) * 30.0,
              1e-12 * st.stroke_volume);
  EXPECT_NEAR(st.phase, -0.2 + std::arg(s.at(3900.0)), 1e-12);
  EXPECT_DOUBLE_EQ(st.frequency, 3900.0);
  // Near resonance the volume lags the drive by nearly 90 degrees.
  st.set_drive(4000.0, 0.0);
  EXPECT_NEAR(st.phase, -std::numbers::pi / 2, 1e-12);
  // Without a receptance the stroke and the lag stay; only the drive phase moves.
  ml::Stage fixed;
  fixed.stroke_volume = 3e-9;
  fixed.phase = 0.5;  // a lag of 0.5 against a drive at phase 0
  fixed.set_drive(2000.0, 1.0);
  EXPECT_DOUBLE_EQ(fixed.stroke_volume, 3e-9);
  EXPECT_DOUBLE_EQ(fixed.phase, 1.5);
}
