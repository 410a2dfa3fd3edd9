// Laminate description: ABD against hand formulas, piezo resultants, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/clpt.hpp"
#include "microcomp/fem/laminate.hpp"
#include "plate_references.hpp"

namespace mf = microcomp::fem;

namespace {

// Expects InputError naming `field` from `f`.
void expect_input_error(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected field " << field;
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

}  // namespace

TEST(FemLaminate, SingleLayerAbdMatchesHandFormulas) {
  const mf::testing::HomogeneousPlate p;
  const auto regs = mf::laminate_regions(p.laminate(mf::EdgeCondition::clamped));
  ASSERT_EQ(regs.size(), 1u);
  const double q11 = p.E / (1 - p.nu * p.nu);
  // About the bottom face: A = Q t, B = Q t^2/2, D = Q t^3/3; sums of 1 term, so 1e-14.
  EXPECT_NEAR(regs[0].A11 / (q11 * p.t), 1.0, 1e-14);
  EXPECT_NEAR(regs[0].B11 / (q11 * p.t * p.t / 2), 1.0, 1e-14);
  EXPECT_NEAR(regs[0].A12 / (p.nu * q11 * p.t), 1.0, 1e-14);
  // D* = D11 - B11^2/A11 is the midplane rigidity E t^3/(12(1-nu^2)) (Eq. 3-4);
  // the subtraction loses about one digit.
  EXPECT_NEAR(regs[0].reduced_bending_stiffness() / p.D(), 1.0, 1e-13);
  EXPECT_NEAR(regs[0].I0 / (p.rho * p.t), 1.0, 1e-14);
}

TEST(FemLaminate, SeedDiscRegionsAndPiezoResultants) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const auto regs = mf::laminate_regions(lam);
  ASSERT_EQ(regs.size(), 2u);
  EXPECT_DOUBLE_EQ(regs[0].r_outer, 7.5e-3);
  EXPECT_EQ(regs[0].layers.size(), 2u);
  EXPECT_EQ(regs[1].layers.size(), 1u);
  // Appendix A: Npr = E d31 V / (1 - nu) (t cancels), Mpr = Npr * (z4 + z5)/2 with the
  // PZT between 0.21 and 0.42 mm above our reference plane.
  const auto p = mf::piezo_resultants(lam, regs[0], mf::voltage_load(lam, 100.0));
  const double npr = 63e9 * 175e-12 * 100.0 / (1 - 0.3);
  EXPECT_NEAR(p.N / npr, 1.0, 1e-14);               // one product: round-off
  EXPECT_NEAR(p.M / (npr * 0.315e-3), 1.0, 1e-13);  // (z1^2 - z0^2)/2 / t: a few ulps
  EXPECT_EQ(mf::piezo_resultants(lam, regs[1], mf::voltage_load(lam, 100.0)).N, 0.0);
}

TEST(FemLaminate, PiezoCapacitance) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const double c = mf::piezo_free_capacitance(lam, 1);
  const double ref = 1700 * 8.8541878128e-12 * std::numbers::pi * 7.5e-3 * 7.5e-3 / 0.21e-3;
  EXPECT_NEAR(c / ref, 1.0, 1e-14);  // same formula, round-off only
  // Clamped: k_p^2 = 2 d31^2 / (eps33^T (s11 + s12)), s11 + s12 = (1 - nu)/E; for
  // PZT-5A 2 (175e-12)^2 63e9 / (0.7 * 1700 eps0) = 0.3662 (Navy II datasheets give
  // k_p ~ 0.60: k_p^2 ~ 0.36)
  const double kp2 = 2.0 * 175e-12 * 175e-12 * 63e9 / (0.7 * 1700 * 8.8541878128e-12);
  EXPECT_NEAR(kp2, 0.3662, 1e-4);
  EXPECT_NEAR(mf::piezo_clamped_capacitance(lam, 1) / ref, 1.0 - kp2, 1e-14);
  EXPECT_EQ(mf::clamped_capacitance(lam), mf::piezo_clamped_capacitance(lam, 1));
  expect_input_error([&] { mf::piezo_free_capacitance(lam, 0); },
                     "laminate.layers[0].piezoelectric");
}

TEST(FemLaminate, BadInputThrowsInputErrorWithField) {
  const mf::Laminate good = mf::seed_piezo_disc();
  auto with = [&](const std::function<void(mf::Laminate&)>& edit) {
    mf::Laminate l = good;
    edit(l);
    return l;
  };
  // Ri > Ro: the piezo disc larger than the clamped plate.
  expect_input_error(
      [&] { mf::solve_clpt(with([](auto& l) { l.layers[1].r_outer = 12e-3; }), {}); },
      "laminate.layers[1].r_outer");
  // An annulus with its inner radius beyond its outer radius.
  expect_input_error([&] { mf::solve_clpt(with([](auto& l) { l.layers[1].r_inner = 8e-3; }), {}); },
                     "laminate.layers[1].r_inner");
  expect_input_error([&] { mf::solve_clpt(with([](auto& l) { l.layers[0].thickness = 0; }), {}); },
                     "laminate.layers[0].thickness");
  expect_input_error(
      [&] { mf::solve_clpt(with([](auto& l) { l.layers[1].thickness = -1e-4; }), {}); },
      "laminate.layers[1].thickness");
  expect_input_error(
      [&] { mf::solve_clpt(with([](auto& l) { l.layers[0].poisson_ratio = 0.5; }), {}); },
      "laminate.layers[0].poisson_ratio");
  expect_input_error(
      [&] { mf::solve_clpt(with([](auto& l) { l.layers[0].poisson_ratio = -1.0; }), {}); },
      "laminate.layers[0].poisson_ratio");
  expect_input_error([&] { mf::solve_clpt(with([](auto& l) { l.layers[1].d31.reset(); }), {}); },
                     "laminate.layers[1].d31");
  // Voltage on the brass.
  expect_input_error(
      [&] {
        mf::PlateLoad load = mf::voltage_load(good, 10.0);
        load.layer_voltage[0] = 5.0;
        mf::solve_clpt(good, load);
      },
      "load.layer_voltage[0]");
  // Two layers in the same place.
  expect_input_error(
      [&] { mf::solve_clpt(with([](auto& l) { l.layers[1].z_bottom = 0.1e-3; }), {}); },
      "laminate.layers[1].z_bottom");
  // The FE constructor validates the same way.
  expect_input_error(
      [&] { mf::AxisymmetricPlate(with([](auto& l) { l.layers[0].thickness = 0; })); },
      "laminate.layers[0].thickness");
  // A radius covered by no layer.
  expect_input_error([&] { mf::solve_clpt(with([](auto& l) { l.layers[0].r_outer = 5e-3; }), {}); },
                     "laminate.layers");
}
