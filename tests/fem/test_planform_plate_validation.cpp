// Planform plate vs the axisymmetric FE and CLPT on the seed piezo diaphragm
// (brass 0.21 mm to 10 mm, PZT-5A 0.21 mm to 7.5 mm, d31 = +175e-12 m/V, clamped at
// 10 mm, meshed as concentric discs 7.5 / 10 mm): centre deflection at 60 V and under
// 10 kPa, first frequency; and the LST-vs-CST membrane convergence figure quoted in
// planform_plate.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/clpt.hpp"
#include "microcomp/fem/laminate.hpp"
#include "microcomp/fem/planform_plate.hpp"
#include "test_planform_plate_helpers.hpp"

namespace mf = microcomp::fem;
namespace mm = microcomp::meshes;

namespace {

struct DiscResult {
  double w_volt = 0.0;      // centre w at 60 V, m
  double w_pressure = 0.0;  // centre w under 10 kPa on the top face, m
  int dofs = 0;
};

DiscResult planform_seed_disc(double element_size, mf::MembraneInterpolation membrane) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  mm::PlanformMeshOptions o;
  o.element_size = element_size;
  mf::PlanformPlateModel model = mf::concentric_laminate_model(lam, o);
  model.membrane = membrane;
  const mf::PlanformPlate plate(model);
  const int centre = mf::testing::nearest_vertex(model.mesh, {0, 0});
  mf::PlanformLoad volts;
  volts.layer_voltage = {{lam.layers[1].name, 60.0}};
  mf::PlanformLoad pressure;  // 10 kPa on the top face pushes along -z (laminate.hpp)
  pressure.region_pressure = {{0, -10e3}, {1, -10e3}};
  DiscResult r;
  r.w_volt = plate.solve_static(volts).w[centre];
  r.w_pressure = plate.solve_static(pressure).w[centre];
  r.dofs = plate.dof_count();
  return r;
}

}  // namespace

// Centre deflection at 60 V and under 10 kPa: planform vs AxisymmetricPlate and CLPT.
TEST(PlanformPlateValidation, SeedPiezoDiscMatchesAxisymmetricFeAndClpt) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const double clpt_v = mf::solve_clpt(lam, mf::voltage_load(lam, 60.0)).center_deflection();
  const double clpt_p = mf::solve_clpt(lam, mf::pressure_load(10e3)).center_deflection();
  const mf::AxisymmetricPlate axi(lam);
  const double axi_v = axi.solve_static(mf::voltage_load(lam, 60.0)).center_deflection;
  const double axi_p = axi.solve_static(mf::pressure_load(10e3)).center_deflection;
  const DiscResult r = planform_seed_disc(0.5e-3, mf::MembraneInterpolation::quadratic);
  std::printf("seed disc (%d DOFs, h = 0.5 mm): w(60 V) = %.6e m (CLPT %.6e, axi FE %.6e)\n",
              r.dofs, r.w_volt, clpt_v, axi_v);
  std::printf("                              w(10 kPa) = %.6e m (CLPT %.6e, axi FE %.6e)\n",
              r.w_pressure, clpt_p, axi_p);
  // 1 % for the O(h^2) DKT error at h = 0.5 mm; the measured deviation is ~0.1 %.
  EXPECT_NEAR(r.w_volt / clpt_v, 1.0, 0.01);
  EXPECT_NEAR(r.w_volt / axi_v, 1.0, 0.01);
  EXPECT_NEAR(r.w_pressure / clpt_p, 1.0, 0.01);
  EXPECT_NEAR(r.w_pressure / axi_p, 1.0, 0.01);
  EXPECT_GT(r.w_volt, 0.0);      // d31 > 0, V > 0: the PZT on top expands, bulges to +z
  EXPECT_LT(r.w_pressure, 0.0);  // top-face pressure pushes to -z
}

// First (axisymmetric) frequency: planform vs AxisymmetricPlate modes.
TEST(PlanformPlateValidation, SeedPiezoDiscFirstFrequencyMatchesAxisymmetricModes) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const mf::AxisymmetricPlate axi(lam);
  const mf::AxisymmetricModes am = axi.solve_modes();
  mm::PlanformMeshOptions o;
  o.element_size = 0.5e-3;
  const mf::PlanformPlate plate(mf::concentric_laminate_model(lam, o));
  const mf::PlanformModes pm = plate.solve_modes(3);
  std::printf(
      "seed disc f1: planform %.2f Hz, axisymmetric FE %.2f Hz; planform f2, f3 = %.1f, "
      "%.1f Hz (the (1,1) pair, equal by symmetry)\n",
      pm.frequency[0], am.frequency[0], pm.frequency[1], pm.frequency[2]);
  EXPECT_NEAR(pm.frequency[0] / am.frequency[0], 1.0, 0.01);  // O(h^2) DKT error, h = 0.5 mm
  // The first non-axisymmetric pair (one nodal diameter) is degenerate: equal to the
  // mesh asymmetry, 0.5 % here.
  EXPECT_NEAR(pm.frequency[2] / pm.frequency[1], 1.0, 0.005);
  EXPECT_GT(pm.frequency[1], 1.5 * pm.frequency[0]);  // (1,1) lies well above (0,1)
}

// LST vs CST membrane on the coupled unimorph: the error against CLPT over three
// meshes (the figure quoted in planform_plate.hpp). Both converge; LST is the more
// accurate on the coupled (voltage) case.
TEST(PlanformPlateValidation, MembraneInterpolationConvergenceOnUnimorph) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const double clpt_v = mf::solve_clpt(lam, mf::voltage_load(lam, 60.0)).center_deflection();
  const double clpt_p = mf::solve_clpt(lam, mf::pressure_load(10e3)).center_deflection();
  std::vector<double> lst_p, cst_p;
  for (double h : {2e-3, 1e-3, 0.5e-3}) {
    const DiscResult l = planform_seed_disc(h, mf::MembraneInterpolation::quadratic);
    const DiscResult c = planform_seed_disc(h, mf::MembraneInterpolation::linear);
    std::printf(
        "h = %.2f mm: LST (%6d DOFs) err 60 V %+.3e, 10 kPa %+.3e | CST (%6d DOFs) err "
        "60 V %+.3e, 10 kPa %+.3e\n",
        h * 1e3, l.dofs, l.w_volt / clpt_v - 1, l.w_pressure / clpt_p - 1, c.dofs,
        c.w_volt / clpt_v - 1, c.w_pressure / clpt_p - 1);
    lst_p.push_back(std::abs(l.w_pressure / clpt_p - 1));
    cst_p.push_back(std::abs(c.w_pressure / clpt_p - 1));
    EXPECT_LT(std::abs(l.w_volt / clpt_v - 1), 0.005);  // both drive errors stay < 0.5 %
    EXPECT_LT(std::abs(c.w_volt / clpt_v - 1), 0.005);
  }
  // Under pressure the eccentric (B != 0) stack needs eps = -z_n kappa, linear like the
  // DKT curvature: CST's constant strain stiffens it. LST is > 5x more accurate per
  // mesh (measured 7.9x, 9.3x, 8.4x) and more accurate at fewer DOFs (LST 1 mm,
  // 8147 DOFs: 8.7e-4 vs CST 0.5 mm, 14970 DOFs: 2.0e-3).
  for (std::size_t i = 0; i < lst_p.size(); ++i) EXPECT_LT(5.0 * lst_p[i], cst_p[i]) << i;
  EXPECT_LT(lst_p[1], cst_p[2]);
}
