// Axisymmetric plate FE: homogeneous-plate closed forms, in-plane interpolation,
// symmetry, scale invariance and the round-off bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "fe_test_helpers.hpp"
#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/clpt.hpp"
#include "plate_references.hpp"

namespace mf = microcomp::fem;
using mf::testing::HomogeneousPlate;

using mf::testing::max_coefficient_error;
using mf::testing::uniform_mesh;

TEST(FemPlateFe, ClampedHomogeneousPlateMatchesClosedForm) {
  const HomogeneousPlate p;
  const mf::AxisymmetricPlate fe(p.laminate(mf::EdgeCondition::clamped));
  const double P = 1000.0, w0 = P * std::pow(p.a, 4) / (64 * p.D());
  const auto s = fe.solve_static(mf::pressure_load(P, mf::Face::bottom));
  EXPECT_NEAR(s.center_deflection / w0, 1.0, 1e-5);  // O(h^4) FE error; measured 1.7e-6
  EXPECT_NEAR(s.displaced_volume / (std::numbers::pi * p.a * p.a * w0 / 3), 1.0, 1e-5);
}

TEST(FemPlateFe, SimplySupportedHomogeneousPlateMatchesClosedForm) {
  const HomogeneousPlate p;
  const mf::AxisymmetricPlate fe(p.laminate(mf::EdgeCondition::simply_supported));
  const double P = 1000.0;
  const double w0 = P * std::pow(p.a, 4) * (5 + p.nu) / (64 * p.D() * (1 + p.nu));
  EXPECT_NEAR(fe.solve_static(mf::pressure_load(P, mf::Face::bottom)).center_deflection / w0, 1.0,
              1e-5);  // same bar as the clamped case
}

TEST(FemPlateFe, LinearInPlaneInterpolationConvergesToo) {
  // Linear u is inconsistent with the linear w'' (coupling), so it converges slower;
  // 64 elements per region still reach 0.1%.
  const mf::Laminate lam = mf::seed_piezo_disc();
  const auto c = mf::clpt_stroke_coefficients(lam);
  const auto f = mf::AxisymmetricPlate(lam, uniform_mesh(64, mf::MembraneInterpolation::linear))
                     .stroke_coefficients();
  EXPECT_LT(max_coefficient_error(f, c), 1e-3);
}

TEST(FemPlateFe, MatricesAreSymmetric) {
  const mf::AxisymmetricPlate fe(mf::seed_piezo_disc());
  const Eigen::SparseMatrix<double> K = fe.stiffness(), M = fe.mass();
  const Eigen::SparseMatrix<double> Kt = K.transpose(), Mt = M.transpose();
  // Assembled from symmetric element matrices: exact symmetry up to round-off.
  EXPECT_LT((K - Kt).norm(), 1e-13 * K.norm());
  EXPECT_LT((M - Mt).norm(), 1e-13 * M.norm());
}

TEST(FemPlateFe, ScaleInvariance) {
  // All lengths x1000 and V x1000 (same field): every displacement scales by 1000,
  // volumes by 1e9. CLPT and FE, in m-sized units, must agree with the mm-sized disc.
  const mf::Laminate small = mf::seed_piezo_disc();
  mf::Laminate big = small;
  const double s = 1000.0;
  big.outer_radius *= s;
  for (auto& L : big.layers) {
    L.thickness *= s;
    L.r_outer *= s;
  }
  mf::PlateLoad ls = mf::voltage_load(small, 60.0), lb = mf::voltage_load(big, 60.0 * s);
  ls.pressure = lb.pressure = 4e3;
  const auto cs = mf::solve_clpt(small, ls), cb = mf::solve_clpt(big, lb);
  EXPECT_NEAR(cb.center_deflection() / (s * cs.center_deflection()), 1.0, 1e-10);  // round-off
  const auto fs = mf::AxisymmetricPlate(small).solve_static(ls);
  const auto fb = mf::AxisymmetricPlate(big).solve_static(lb);
  EXPECT_NEAR(fb.displaced_volume / (s * s * s * fs.displaced_volume), 1.0, 1e-8);  // FE round-off
}

TEST(FemPlateFe, ConditionEstimateBoundsRoundOffOnFineMeshes) {
  // Fine meshes: the h^4 discretisation error is gone (< 1e-12) and what is left is
  // round-off, which eps * cond (of the factorised matrix) must bound, the classical
  // forward bound. With slope-increment DOFs cond grows like (Ro/h)^2: at 4096
  // elements per region the error stays below 1e-6 (nodal w DOFs gave 6e-4).
  const mf::Laminate lam = mf::seed_piezo_disc();
  const auto c = mf::clpt_stroke_coefficients(lam);
  for (int n : {16, 1024, 4096}) {
    const mf::AxisymmetricPlate fe(lam, uniform_mesh(n));
    const double bound = 2.2e-16 * fe.condition_estimate();
    const double err = max_coefficient_error(fe.stroke_coefficients(), c);
    std::printf("%5d elements/region: error %.2e, eps*cond(K) %.2e\n", n, err, bound);
    if (n >= 1024) {
      EXPECT_LT(err, bound);
      EXPECT_LT(err, 1e-6);
    } else {
      EXPECT_LT(bound, 1e-6);  // the default mesh is far from the round-off regime
    }
  }
}

// Electromechanical reciprocity: the charge a volt puts on the electrodes is the
// clamped C0 U plus the charge of the plate's own strain, f^T K^-1 f U. A lone
// PZT disc free at its edge expands uniformly (exact in the FE's u and w), so its
// static capacitance is eps33^T A/t; held at the edge (u = 0) it cannot strain
// and keeps C0. Both to round-off.
TEST(FemPlateFe, StaticCapacitanceOfALonePiezoDiscIsFreeOrClamped) {
  mf::Laminate lam = mf::seed_piezo_disc();
  lam.layers.erase(lam.layers.begin());  // the PZT layer alone, 0..7.5 mm
  lam.layers[0].z_bottom = 0.0;
  lam.layers[0].r_outer = lam.outer_radius = 7.5e-3;
  const double free = mf::piezo_free_capacitance(lam, 0);
  const double clamped = mf::piezo_clamped_capacitance(lam, 0);
  lam.edge = mf::EdgeCondition::simply_supported;
  EXPECT_NEAR(mf::AxisymmetricPlate(lam).static_capacitance(), free, 1e-9 * free);
  lam.edge = mf::EdgeCondition::clamped;
  EXPECT_NEAR(mf::AxisymmetricPlate(lam).static_capacitance(), clamped, 1e-9 * clamped);
}

// An edge that yields in rotation (M_r = k_theta w', w = u = 0): the FE's edge
// spring against the CLPT closed form with the same boundary row, over three
// decades of k_theta around the disc's D/Ro ~ 70 N m/rad per m (both to the FE's
// 3e-7 discretisation error: 1e-6), and the clamped limit at a stiff mount.
TEST(FemPlateFe, ElasticEdgeMatchesClosedFormAndTendsToClamped) {
  mf::Laminate lam = mf::seed_piezo_disc();
  const mf::StrokeCoefficients clamped = mf::AxisymmetricPlate(lam).stroke_coefficients();
  lam.edge = mf::EdgeCondition::elastic;
  double previous = 0.0;
  for (double k : {7.0, 70.0, 700.0}) {
    SCOPED_TRACE(k);
    lam.edge_rotational_stiffness = k;
    const mf::StrokeCoefficients fe = mf::AxisymmetricPlate(lam).stroke_coefficients();
    const mf::StrokeCoefficients closed = mf::clpt_stroke_coefficients(lam);
    EXPECT_NEAR(fe.stroke_volume_per_pascal, closed.stroke_volume_per_pascal,
                1e-6 * std::abs(closed.stroke_volume_per_pascal));
    EXPECT_NEAR(fe.stroke_volume_per_volt, closed.stroke_volume_per_volt,
                1e-6 * std::abs(closed.stroke_volume_per_volt));
    // a stiffer mount yields less to pressure
    if (previous != 0.0) {
      EXPECT_LT(std::abs(fe.stroke_volume_per_pascal), std::abs(previous));
    }
    previous = fe.stroke_volume_per_pascal;
  }
  // k_theta = 1e9 N m/rad per m: the slope it leaves is ~ D/(k Ro) ~ 1e-7 of the
  // pinned one, so C_P is the clamped one to ~1e-7
  lam.edge_rotational_stiffness = 1e9;
  EXPECT_NEAR(mf::AxisymmetricPlate(lam).stroke_coefficients().stroke_volume_per_pascal,
              clamped.stroke_volume_per_pascal, 1e-6 * std::abs(clamped.stroke_volume_per_pascal));
}
