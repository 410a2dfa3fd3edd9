// 2-D Reynolds FE on planform meshes: an annulus (Table 3-6 radii) converges to
// the radial closed forms Q (Eq. 3-21) and W (Eq. 3-19) with observed order >= 2
// (Q against the exact flux of the meshed polygonal annulus, via conformal radii);
// isothermal compressible flow with and without slip converges to the p^2 closed
// form; Newton failure raises SolverError;
// a tilted plate moves the centre of pressure; a squeezed disc matches its
// closed-form load.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/radial_reynolds.hpp"
#include "microcomp/cfd/reynolds_2d.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace cfd = microcomp::cfd;
namespace mm = microcomp::meshes;
using std::numbers::pi;

namespace {
const microcomp::physics::Gas kAir{};
constexpr double kR1 = 0.5e-3, kR2 = 0.8e-3, kH = 10e-6, kDp = 5000.0;

std::vector<mm::Point2> circle(double r, int n) {
  std::vector<mm::Point2> v;
  for (int k = 0; k < n; ++k)
    v.push_back({r * std::cos(2 * pi * k / n), r * std::sin(2 * pi * k / n)});
  return v;
}

int inner_segments(int n) { return static_cast<int>(n * kR1 / kR2); }

// Annulus r1 < r < r2 (inner tag 1, outer tag 2), n segments on the outer circle.
mm::TriangleMesh annulus(int n) {
  mm::PlanarDomain d;
  const auto outer = circle(kR2, n), inner = circle(kR1, inner_segments(n));
  d.add_polygon(outer, std::vector<int>(outer.size(), 2));
  d.add_polygon(inner, std::vector<int>(inner.size(), 1));
  d.regions = {{{0.5 * (kR1 + kR2), 0.0}, 0}};
  mm::MeshSizeCriteria c;
  c.max_size = 2 * pi * kR2 / n;
  return mm::triangulate(d, c);
}

// The meshed domain is the annulus between two regular polygons inscribed in the
// circles (the mesher splits boundary segments on their chords). Its exact flux is
// the radial one with each circle replaced by the conformal radius of its polygon
// (Schwarz-Christoffel): the n-fold corrugation of one boundary decays like
// (r1/r2)^n across the gap (< 1e-6 here), so to that accuracy the polygonal
// annulus is the circular annulus between these radii.
// Interior conformal radius at the centre of a regular n-gon of circumradius r:
double polygon_inner_radius(double r, int n) {
  const double a = 1.0 / n;
  return r * std::tgamma(1 - a) / (std::tgamma(1 + a) * std::tgamma(1 - 2 * a));
}
// Logarithmic capacity (exterior conformal radius) of a regular n-gon of circumradius r:
double polygon_outer_capacity(double r, int n) {
  const double a = 1.0 / n;
  return r * std::tgamma(1 + a) / (std::tgamma(1 - a) * std::tgamma(1 + 2 * a));
}
// The radial gap equivalent to annulus(n).
cfd::RadialGap polygonal_gap(int n) {
  return {polygon_outer_capacity(kR1, inner_segments(n)), polygon_inner_radius(kR2, n), kH};
}
}  // namespace

TEST(PlanformReynolds, PolygonConformalRadiiMatchKnownValues) {
  // Square of side s = sqrt 2 (circumradius 1): interior conformal radius at the
  // centre 4 sqrt(pi) s / Gamma(1/4)^2, capacity Gamma(1/4)^2 s / (4 pi^1.5) (Polya-Szego).
  const double g2 = std::tgamma(0.25) * std::tgamma(0.25), s = std::sqrt(2.0);
  // Closed forms in std::tgamma: round-off only. The 1000-gon: 1 - (pi^2/3) / n^2 = 1 - 3.3e-6.
  EXPECT_NEAR(polygon_inner_radius(1.0, 4), 4 * std::sqrt(pi) * s / g2, 1e-12);
  EXPECT_NEAR(polygon_outer_capacity(1.0, 4), g2 * s / (4 * std::pow(pi, 1.5)), 1e-12);
  EXPECT_NEAR(polygon_inner_radius(1.0, 1000), 1.0, 1e-5);  // -> the circle
}

TEST(PlanformReynolds, AnnulusConvergesToRadialClosedFormAtSecondOrder) {
  const cfd::RadialGap gap{kR1, kR2, kH};
  const double q_exact = cfd::lubrication_flow(gap, kAir, kDp);  // Eq. 3-21
  const double w_exact =
      cfd::lubrication_load(gap, kDp) - pi * kR1 * kR1 * kDp;  // Eq. 3-19 minus the hole
  std::vector<double> eq, ew, eq_circle;
  for (int n : {48, 96, 192}) {
    const double q_polygon = cfd::lubrication_flow(polygonal_gap(n), kAir, kDp);
    cfd::PlanformReynoldsProblem p;
    p.mesh = annulus(n);
    p.gap_height = [](double, double) { return kH; };
    p.pressure_boundaries = {{1, kDp}, {2, 0.0}};
    const cfd::PlanformReynoldsSolution s = cfd::solve_planform_reynolds(p, kAir);
    ASSERT_TRUE(s.converged);
    // Conservation: the nodal reactions of a direct (LDLT) solve balance to round-off.
    EXPECT_NEAR(s.boundary_inflow[0] / -s.boundary_inflow[1], 1.0, 1e-9);
    eq.push_back(std::abs(s.boundary_inflow[0] / q_polygon - 1));
    eq_circle.push_back(std::abs(s.boundary_inflow[0] / q_exact - 1));
    ew.push_back(std::abs(s.load / w_exact - 1));
    // Mesh asymmetry: a fraction of the O(h^2) flow error (~3e-3 at n = 48).
    EXPECT_NEAR(s.center_x, 0.0,
                1e-3 * kR2);  // axisymmetric: centre on the axis (mesh asymmetry only)
  }
  for (std::size_t k = 1; k < eq.size(); ++k) {
    const double oq = std::log2(eq[k - 1] / eq[k]), ow = std::log2(ew[k - 1] / ew[k]);
    std::printf(
        "annulus level %zu: Q error %.3e (order %.2f; vs circles %.3e), W error %.3e (order "
        "%.2f)\n",
        k, eq[k], oq, eq_circle[k], ew[k], ow);
    // Q against the exact flux of the meshed (polygonal) domain: the residual flux is
    // superconvergent, O(h^2) with a one-signed error (discrete dissipation >= exact),
    // so the order is asserted at 2 minus 0.05 for the scatter of non-nested
    // unstructured Delaunay meshes (not for a lower asymptotic rate).
    EXPECT_GT(oq, 1.95);
    // W against the circles: FE and polygon errors, both O(h^2); same scatter margin.
    EXPECT_GT(ow, 1.95);
  }
  EXPECT_LT(eq.back(), 2e-3);
  // Against the circles the inscribed polygons shift the flow by (pi^2/3)(1/n1^2 - 1/n2^2)
  // / ln(r2/r1) ~ 3e-4 (n1 = 120 inner, n2 = 192 outer segments) beside the O(h^2) FE
  // error; W carries polygon terms of the same order.
  EXPECT_LT(eq_circle.back(), 2e-3);
  EXPECT_LT(ew.back(), 2e-3);
}

// Isothermal compressible flow, without and with first-order slip, through the
// annulus at a pressure ratio 2: the mass flow converges to the p^2 closed form.
void check_compressible_annulus(bool slip) {
  const double p_in = 2 * kAir.ambient_pressure, p_out = kAir.ambient_pressure;
  const cfd::RadialGap gap{kR1, kR2, kH};
  const double m_exact = cfd::compressible_lubrication_mass_flow(gap, kAir, p_in, p_out, slip);
  cfd::PlanformReynoldsOptions o;
  o.gas_model = cfd::GasModel::isothermal_compressible;
  o.slip = slip;
  std::vector<double> e, e_circle;
  for (int n : {48, 96, 192}) {
    // Uniform h: the equation is Laplace's in p^2/2 + 6 lambda_amb p_amb p / h, so the
    // polygonal domain's exact mass flow is the closed form on the equivalent radii.
    const double m_polygon =
        cfd::compressible_lubrication_mass_flow(polygonal_gap(n), kAir, p_in, p_out, slip);
    cfd::PlanformReynoldsProblem p;
    p.mesh = annulus(n);
    p.gap_height = [](double, double) { return kH; };
    p.pressure_boundaries = {{1, p_in - kAir.ambient_pressure}, {2, p_out - kAir.ambient_pressure}};
    const cfd::PlanformReynoldsSolution s = cfd::solve_planform_reynolds(p, kAir, o);
    ASSERT_TRUE(s.converged);
    EXPECT_GT(s.newton_iterations, 1);      // nonlinear: the first update is not the last
    EXPECT_LT(s.newton_update, o.rel_tol);  // the stop rule the solver reports
    // Conservation: Newton to rel_tol 1e-10, so the reactions balance to ~1e-10.
    EXPECT_NEAR(s.boundary_mass_inflow[0] / -s.boundary_mass_inflow[1], 1.0, 1e-9);
    // Volume flow is the mass flow over rho by definition: round-off.
    EXPECT_NEAR(s.boundary_inflow[0], s.boundary_mass_inflow[0] / kAir.density,
                1e-12 * s.boundary_inflow[0]);
    e.push_back(std::abs(s.boundary_mass_inflow[0] / m_polygon - 1));
    e_circle.push_back(std::abs(s.boundary_mass_inflow[0] / m_exact - 1));
  }
  for (std::size_t k = 1; k < e.size(); ++k) {
    const double order = std::log2(e[k - 1] / e[k]);
    std::printf("compressible%s level %zu: mass flow error %.3e (order %.2f; vs circles %.3e)\n",
                slip ? " + slip" : "", k, e[k], order, e_circle[k]);
    // Same superconvergent residual flux as the incompressible case (now of a smooth
    // nonlinear problem): order 2, with the 0.05 scatter margin of non-nested meshes.
    EXPECT_GT(order, 1.95);
  }
  // Against the true circles (FE + polygon error): below 1e-3 on the finest mesh; the
  // polygons alone give (pi^2/3)(1/n1^2 - 1/n2^2) / ln(r2/r1) ~ 3e-4 (n1 = 120, n2 = 192).
  EXPECT_LT(e_circle.back(), 1e-3);
}

TEST(PlanformReynolds, CompressibleAnnulusConvergesToP2ClosedForm) {
  check_compressible_annulus(false);
}

TEST(PlanformReynolds, CompressibleSlipAnnulusConvergesToClosedForm) {
  check_compressible_annulus(true);
}

TEST(PlanformReynolds, NewtonNotConvergedThrowsSolverError) {
  cfd::PlanformReynoldsProblem p;
  p.mesh = annulus(24);
  p.gap_height = [](double, double) { return kH; };
  p.pressure_boundaries = {{1, kAir.ambient_pressure}, {2, 0.0}};
  cfd::PlanformReynoldsOptions o;
  o.gas_model = cfd::GasModel::isothermal_compressible;
  o.max_newton = 1;  // the first update (from the incompressible guess) is far above rel_tol
  try {
    cfd::solve_planform_reynolds(p, kAir, o);
    ADD_FAILURE() << "expected SolverError";
  } catch (const microcomp::SolverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("iteration 1"), std::string::npos) << what;
    EXPECT_NE(what.find("relative update"), std::string::npos) << what;
  }
  o.max_newton = 0;
  EXPECT_THROW(cfd::solve_planform_reynolds(p, kAir, o), microcomp::InputError);
  o.max_newton = 50;
  p.pressure_boundaries = {{1, -2 * kAir.ambient_pressure}, {2, 0.0}};  // p_abs < 0
  EXPECT_THROW(cfd::solve_planform_reynolds(p, kAir, o), microcomp::InputError);
}

TEST(PlanformReynolds, TiltedPlateShiftsCentreOfPressureToTheNarrowSide) {
  cfd::PlanformReynoldsProblem p;
  p.mesh = annulus(48);
  // Plate tilted about the y axis: narrower gap at x > 0 (more resistance there,
  // so the pressure stays high further out on that side).
  p.gap_height = [](double x, double) { return kH * (1.0 - 0.5 * x / kR2); };
  p.pressure_boundaries = {{1, kDp}, {2, 0.0}};
  const cfd::PlanformReynoldsSolution s = cfd::solve_planform_reynolds(p, kAir);
  // A shift above the 1e-3 R mesh-asymmetry level of the symmetric checks; the moment is
  // round-off from its definition; in y only the mesh asymmetry remains.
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
    // (the nodal reactions are conservative): direct-solve round-off.
    EXPECT_NEAR(-s.boundary_inflow[0] / (-hdot * mm::mesh_quality(p.mesh).area), 1.0, 1e-9);
  }
  // The inscribed 128-gon lacks (2 pi^2/3) / n^2 = 4e-4 of the area, W ~ R^4 twice that,
  // plus the O(h^2) FE error.
  EXPECT_LT(err.back(), 3e-3);
  // Second order; 0.2 scatter margin with only two non-nested meshes.
  EXPECT_GT(std::log2(err[0] / err[1]), 1.8);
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
