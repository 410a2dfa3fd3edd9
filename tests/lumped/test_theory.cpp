// Eq. 4-1, 4-5, 4-6 and the corrected Eq. 4-24 (theory.hpp, written by the lead)
// against hand-evaluated closed forms and the dissertation's Tables 4-1, 4-3, 5-2.
#include <gtest/gtest.h>

#include <cmath>

#include "microcomp/core/errors.hpp"
#include "microcomp/lumped/theory.hpp"

namespace ml = microcomp::lumped;

namespace {
constexpr double kN = 1.401;  // Appendix B polytropic index
const ml::ChamberVolumes kDesign{3.0e-9, 1.0e-8};
}  // namespace

TEST(LumpedTheory, SingleStageRatioIsVolumeRatioToTheN) {
  // Eq. 4-1: ((V_s + V_d)/V_d)^n = 1.3^1.401 = exp(1.401 ln 1.3) = 1.4442242620...
  // (evaluated independently); tolerance: double round-off of one pow.
  EXPECT_NEAR(ml::stage_pressure_ratio(kDesign, kN), 1.4442242620186025, 1e-13);
  // Table 4-1 prints 1.44 (two decimals)
  EXPECT_NEAR(ml::stage_pressure_ratio(kDesign, kN), 1.44, 0.005);
  // isothermal limit n = 1 is the plain volume ratio; round-off only
  EXPECT_NEAR(ml::stage_pressure_ratio(kDesign, 1.0), 1.3, 1e-14);
}

TEST(LumpedTheory, VolumeRatioEq46) {
  // eps = V_s/(V_s + V_d) = 3/13; Table 4-1 prints 0.23; round-off only
  EXPECT_NEAR(ml::volume_ratio(kDesign), 3.0 / 13.0, 1e-15);
  // fabricated device (Table 5-1): 4.8/12.66 = 0.37915, Table 5-2 prints 0.38
  EXPECT_NEAR(ml::volume_ratio({4.8e-9, 7.86e-9}), 4.8 / 12.66, 1e-15);
  // Table 5-2's theoretical single-stage ratio 1.95: (12.66/7.86)^1.401 = 1.94995
  EXPECT_NEAR(ml::stage_pressure_ratio({4.8e-9, 7.86e-9}, kN), 1.949946224849518, 1e-12);
}

TEST(LumpedTheory, StagesMultiplyEq45) {
  // two equal stages: 1.3^(2 n) = 2.0857837190 (Table 4-1 prints 2.09); round-off
  EXPECT_NEAR(ml::total_pressure_ratio({kDesign, kDesign}, kN), 2.085783719003177, 1e-12);
  // M stages: (1.3^n)^M
  EXPECT_NEAR(ml::total_pressure_ratio({kDesign, kDesign, kDesign, kDesign}, kN),
              std::pow(1.3, 4 * kN), 1e-12);
}

TEST(LumpedTheory, ConfigBCorrectedEq424) {
  // ((V_s + V_d + V_I)/(V_d + V_I))^n ((V_s + V_d)/V_d)^n, evaluated by hand;
  // Table 4-3's analytic column (computed with n = 1.4) printed 2.09, 1.76, 1.45, 1.44
  const ml::ChamberVolumes s = kDesign;
  EXPECT_NEAR(ml::total_pressure_ratio_with_interconnects({s, s}, {0.0}, kN), 2.085783719003177,
              1e-12);
  EXPECT_NEAR(ml::total_pressure_ratio_with_interconnects({s, s}, {1e-8}, kN), 1.7565977046271117,
              1e-12);
  EXPECT_NEAR(ml::total_pressure_ratio_with_interconnects({s, s}, {6.23e-6}, kN),
              1.4451971241399608, 1e-12);
  EXPECT_NEAR(ml::total_pressure_ratio_with_interconnects({s, s}, {1e-4}, kN), 1.4442849570599072,
              1e-12);
  // to the printed two decimals (Table 4-3 analytic)
  EXPECT_NEAR(ml::total_pressure_ratio_with_interconnects({s, s}, {1e-8}, 1.4), 1.76, 0.005);
}

TEST(LumpedTheory, BadInputThrowsInputError) {
  EXPECT_THROW(ml::stage_pressure_ratio({3e-9, 0.0}, kN), microcomp::InputError);
  EXPECT_THROW(ml::stage_pressure_ratio({-1e-9, 1e-8}, kN), microcomp::InputError);
  EXPECT_THROW(ml::stage_pressure_ratio(kDesign, 0.9), microcomp::InputError);
  EXPECT_THROW(ml::total_pressure_ratio_with_interconnects({kDesign, kDesign}, {1e-8, 1e-8}, kN),
               microcomp::InputError);
}
