// Dynamics of the seed disc against Table 3-5 and Section 4.1.1, and the FE
// blocking pressure against CLPT and Table 3-4.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/clpt.hpp"

namespace mf = microcomp::fem;

// Densities: brass 8500 kg/m^3, PZT-5A 7750 kg/m^3 (pipeline/src/materials.cpp); clamped
// at Ro.
TEST(FemDynamicsValidation, SeedDiscFirstModeVersusTable3_5) {
  const auto m = mf::AxisymmetricPlate(mf::seed_piezo_disc()).solve_modes();
  std::printf("seed disc f1 = %.1f Hz (Table 3-5: FEA 4700, measured 4300)\n", m.frequency[0]);
  // 10%: Table 3-5 is a 3-D FEA whose static deflections already sit ~4% below CLPT
  // (Table 3-3), and the densities here are datasheet values.
  EXPECT_NEAR(m.frequency[0] / 4700.0, 1.0, 0.10);
  // The measured 4.3 kHz is lower: the real mount (O-ring, clamp ring) is softer than
  // a fixed edge (Section 3.1.6.1). Clamped FE must stay above it.
  EXPECT_GT(m.frequency[0], 4300.0);
}

TEST(FemDynamicsValidation, HalfStrokeVolumeAt13umCenterDeflection) {
  // Section 4.1.1: the static profile scaled to 13 um at the center displaces
  // 1.5e-9 m^3 (read off Figure 3-12). Scale our static voltage profile and, as the
  // dynamic alternative, the first mode shape.
  const mf::Laminate lam = mf::seed_piezo_disc();
  const mf::AxisymmetricPlate fe(lam);
  const auto c = fe.stroke_coefficients();
  const double v_static = 13e-6 * c.stroke_volume_per_volt / c.center_deflection_per_volt;
  const auto m = fe.solve_modes();
  const double v_mode = 13e-6 * m.volume[0] / m.center_deflection[0];
  std::printf("half stroke at 13 um: static profile %.4g m^3, mode-1 shape %.4g m^3\n", v_static,
              v_mode);
  EXPECT_NEAR(v_static / 1.5e-9, 1.0, 0.15);  // 15%: read off a graph (Figure 3-12)
  EXPECT_NEAR(v_mode / 1.5e-9, 1.0, 0.15);
}

TEST(FemDynamicsValidation, BlockingPressureFeEqualsClpt) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const auto fe = mf::AxisymmetricPlate(lam).stroke_coefficients(mf::Face::top);
  const auto cl = mf::clpt_stroke_coefficients(lam, mf::Face::top);
  // FE at the default mesh is within ~3e-7 of CLPT for each coefficient.
  EXPECT_NEAR(mf::blocking_pressure(fe, 60.0) / mf::blocking_pressure(cl, 60.0), 1.0, 1e-5);
  EXPECT_NEAR(mf::stroke_cancelling_pressure(fe, 60.0) / mf::stroke_cancelling_pressure(cl, 60.0),
              1.0, 1e-5);
  // Table 3-4: the center deflection changes sign between 6 and 10 kPa (-0.128 um at 10).
  EXPECT_GT(mf::blocking_pressure(fe, 60.0), 6e3);
  EXPECT_LT(mf::blocking_pressure(fe, 60.0), 10e3);
}
