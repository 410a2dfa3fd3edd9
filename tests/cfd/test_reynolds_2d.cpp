// 2-D Reynolds FE on planform meshes: an annulus (Table 3-6 radii) converges to
// the radial closed forms Q (Eq. 3-21) and W (Eq. 3-19) with observed order >= 2;
// a tilted plate moves the centre of pressure; a squeezed disc matches its
// closed-form load.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/reynolds_2d.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace cfd = microcomp::cfd;
namespace mm = microcomp::meshes;
using std::numbers::pi;

namespace {
const cfd::GasProperties kAir{};
constexpr double kR1 = 0.5e-3, kR2 = 0.8e-3, kH = 10e-6, kDp = 5000.0;

std::vector<mm::Point2> circle(double r, int n) {
  std::vector<mm::Point2> v;
  for (int k = 0; k < n; ++k)
    v.push_back({r * std::cos(2 * pi * k / n), r * std::sin(2 * pi * k / n)});
  return v;
}

// Annulus r1 < r < r2 (inner tag 1, outer tag 2), n segments on the outer circle.
mm::TriangleMesh annulus(int n) {
  mm::PlanarDomain d;
  const auto outer = circle(kR2, n), inner = circle(kR1, static_cast<int>(n * kR1 / kR2));
  d.add_polygon(outer, std::vector<int>(outer.size(), 2));
  d.add_polygon(inner, std::vector<int>(inner.size(), 1));
  d.regions = {{{0.5 * (kR1 + kR2), 0.0}, 0}};
  mm::MeshSizeCriteria c;
  c.max_size = 2 * pi * kR2 / n;
  return mm::triangulate(d, c);
}
}  // namespace

TEST(PlanformReynolds, AnnulusConvergesToRadialClosedFormAtSecondOrder) {
  const cfd::RadialGap gap{kR1, kR2, kH};
  const double q_exact = cfd::lubrication_flow(gap, kAir, kDp);  // Eq. 3-21
  const double w_exact =
      cfd::lubrication_load(gap, kDp) - pi * kR1 * kR1 * kDp;  // Eq. 3-19 minus the hole
  std::vector<double> eq, ew;
  for (int n : {48, 96, 192}) {
    cfd::PlanformReynoldsProblem p;
    p.mesh = annulus(n);
    p.gap_height = [](double, double) { return kH; };
    p.pressure_boundaries = {{1, kDp}, {2, 0.0}};
    const cfd::PlanformReynoldsSolution s = cfd::solve_planform_reynolds(p, kAir);
    ASSERT_TRUE(s.converged);
    EXPECT_NEAR(s.boundary_inflow[0] / -s.boundary_inflow[1], 1.0, 1e-9);  // conservation
    eq.push_back(std::abs(s.boundary_inflow[0] / q_exact - 1));
    ew.push_back(std::abs(s.load / w_exact - 1));
    EXPECT_NEAR(s.center_x, 0.0,
                1e-3 * kR2);  // axisymmetric: centre on the axis (mesh asymmetry only)
  }
  for (std::size_t k = 1; k < eq.size(); ++k) {
    const double oq = std::log2(eq[k - 1] / eq[k]), ow = std::log2(ew[k - 1] / ew[k]);
    std::printf("annulus level %zu: Q error %.3e (order %.2f), W error %.3e (order %.2f)\n", k,
                eq[k], oq, ew[k], ow);
    // P1 with polygonal circles: second order (scatter of unstructured meshes ~ 0.2).
    EXPECT_GT(oq, 1.8);
    EXPECT_GT(ow, 1.8);
  }
  EXPECT_LT(eq.back(), 2e-3);
  EXPECT_LT(ew.back(), 2e-3);
}

TEST(PlanformReynolds, TiltedPlateShiftsCentreOfPressureToTheNarrowSide) {
  cfd::PlanformReynoldsProblem p;
  p.mesh = annulus(48);
  // Plate tilted about the y axis: narrower gap at x > 0 (more resistance there,
  // so the pressure stays high further out on that side).
  p.gap_height = [](double x, double) { return kH * (1.0 - 0.5 * x / kR2); };
  p.pressure_boundaries = {{1, kDp}, {2, 0.0}};
  const cfd::PlanformReynoldsSolution s = cfd::solve_planform_reynolds(p, kAir);
  EXPECT_GT(s.center_x, 1e-3 * kR2);
  EXPECT_NEAR(s.moment_y, -s.center_x * s.load, 1e-12 * s.load * kR2);  // definition of the centre
  EXPECT_NEAR(s.center_y, 0.0, 1e-3 * kR2);                             // symmetric in y
}

TEST(PlanformReynolds, SqueezedDiscMatchesClosedFormLoad) {
  // Disc radius R, p = 0 at the rim, plate approaching at dh/dt < 0:
  // p = 3 mu hdot (r^2 - R^2) / h^3, W = -3 pi mu hdot R^4 / (2 h^3).
  const double R = kR2, hdot = -1e-3;
  std::vector<double> err;
  for (int n : {64, 128}) {
    mm::PlanarDomain d;
    const auto c = circle(R, n);
    d.add_polygon(c, std::vector<int>(c.size(), 2));
    d.regions = {{{0, 0}, 0}};
    mm::MeshSizeCriteria crit;
    crit.max_size = 2 * pi * R / n;
    cfd::PlanformReynoldsProblem p;
    p.mesh = mm::triangulate(d, crit);
    p.gap_height = [](double, double) { return kH; };
    p.gap_rate = [hdot](double, double) { return hdot; };
    p.pressure_boundaries = {{2, 0.0}};
    const cfd::PlanformReynoldsSolution s = cfd::solve_planform_reynolds(p, kAir);
    const double w = -3 * pi * kAir.viscosity * hdot * std::pow(R, 4) / (2 * std::pow(kH, 3));
    err.push_back(std::abs(s.load / w - 1));
    // The squeezed volume leaves through the rim: outflow = -hdot * (mesh area), exactly
    // (the nodal reactions are conservative).
    EXPECT_NEAR(-s.boundary_inflow[0] / (-hdot * mm::mesh_quality(p.mesh).area), 1.0, 1e-9);
  }
  EXPECT_LT(err.back(), 3e-3);
  EXPECT_GT(std::log2(err[0] / err[1]), 1.8);  // second order
}

TEST(PlanformReynolds, BadInputThrowsInputError) {
  cfd::PlanformReynoldsProblem p;
  p.mesh = annulus(24);
  p.gap_height = [](double, double) { return -1e-6; };
  p.pressure_boundaries = {{1, kDp}, {2, 0.0}};
  EXPECT_THROW(cfd::solve_planform_reynolds(p, kAir), microcomp::InputError);
  p.gap_height = [](double, double) { return kH; };
  p.pressure_boundaries = {{7, kDp}};
  EXPECT_THROW(cfd::solve_planform_reynolds(p, kAir), microcomp::InputError);
}
