// Plate FE against CLPT on the seed disc and a stepped-electrode disc, and the
// mesh refinement study with its observed order.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "fe_test_helpers.hpp"
#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/clpt.hpp"

namespace mf = microcomp::fem;
using mf::testing::max_coefficient_error;
using mf::testing::rel;
using mf::testing::stepped_electrode_disc;
using mf::testing::uniform_mesh;

TEST(FemPlateFeValidation, SeedDiscMatchesClptAtDefaultMesh) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const mf::AxisymmetricPlate fe(lam);
  const auto c = mf::clpt_stroke_coefficients(lam);
  const auto f = fe.stroke_coefficients();
  const double err = max_coefficient_error(f, c);
  std::printf("seed disc, default mesh (%d elements): max |FE/CLPT - 1| = %.2e\n",
              fe.mesh().element_count(), err);
  // 0.1% on deflection and volume is loose: the O(h^4) FE is within ~3e-7 of CLPT here.
  EXPECT_LT(err, 1e-3);
  // Whole profile at 60 V against the closed form, relative to w(0).
  const auto s = fe.solve_static(mf::voltage_load(lam, 60.0));
  const auto ref = mf::solve_clpt(lam, mf::voltage_load(lam, 60.0));
  for (std::size_t i = 0; i < s.r.size(); ++i) {
    EXPECT_NEAR(s.w[i], ref.deflection(s.r[i]), 1e-5 * std::abs(ref.center_deflection()));
    EXPECT_NEAR(s.u[i], ref.radial_displacement(s.r[i]), 1e-4 * 1e-7);  // u ~ 1e-7 m at 60 V
  }
}

TEST(FemPlateFeValidation, RefinementStudyShowsFourthOrder) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const auto c = mf::clpt_stroke_coefficients(lam);
  std::vector<double> err;
  std::printf("elements/region  |dw/dP rel err|  |dV/dV rel err|  order(w_P)\n");
  const std::vector<int> sizes{1, 2, 4, 8, 16, 32, 64};
  for (int n : sizes) {
    const auto f = mf::AxisymmetricPlate(lam, uniform_mesh(n)).stroke_coefficients();
    err.push_back(rel(f.center_deflection_per_pascal, c.center_deflection_per_pascal));
    const double ev = rel(f.stroke_volume_per_volt, c.stroke_volume_per_volt);
    const double order = err.size() > 1 ? std::log2(err[err.size() - 2] / err.back()) : 0.0;
    std::printf("%15d  %15.3e  %15.3e  %10.2f\n", n, err.back(), ev, order);
  }
  // Hermite cubic w with consistent quadratic u: O(h^4) in displacement. Pre-asymptotic
  // at n = 1, so assert from n = 2 on, with a half-order margin; round-off (~1e-12 here)
  // stays far below the 1e-9 error at 64 elements per region.
  for (std::size_t i = 2; i < err.size(); ++i) {
    EXPECT_GT(std::log2(err[i - 1] / err[i]), 3.5)
        << "between " << sizes[i - 1] << " and " << sizes[i] << " elements per region";
  }
}

TEST(FemPlateFeValidation, SteppedElectrodesMatchClpt) {
  // Five regions (0, 4, 5, 7, 7.5, 10 mm), antiphase centre and ring drive, pressure.
  const mf::Laminate lam = stepped_electrode_disc();
  mf::PlateLoad load;
  load.layer_voltage = {0.0, 60.0, -60.0, 0.0};
  load.pressure = 2e3;
  const auto ref = mf::solve_clpt(lam, load);
  ASSERT_EQ(ref.regions().size(), 5u);
  const auto s = mf::AxisymmetricPlate(lam).solve_static(load);
  // Default mesh has 16 elements per region: FE error ~1e-7 as for the seed disc.
  EXPECT_NEAR(s.center_deflection / ref.center_deflection(), 1.0, 1e-5);
  EXPECT_NEAR(s.displaced_volume / ref.displaced_volume(), 1.0, 1e-5);
}
