// Planform (DKT + LST triangle) plate: rigid-body and patch invariants, beam and
// circular-plate closed forms with observed convergence orders, bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/fem/planform_plate.hpp"
#include "microcomp/meshes/planform.hpp"
#include "test_planform_plate_helpers.hpp"

namespace mf = microcomp::fem;
namespace mm = microcomp::meshes;
using mf::testing::observed_order;

namespace {

// An irregular mesh: Delaunay-refined unit-ish square with an interior point cloud.
mm::TriangleMesh irregular_square(double h) {
  mm::PlanarDomain d;
  const mm::Point2 sq[] = {{0, 0}, {2e-3, 0}, {2e-3, 1.5e-3}, {0, 1.5e-3}};
  const int tags[] = {1, 2, 3, 4};
  d.add_polygon(sq, tags);
  d.regions = {{{1e-3, 0.7e-3}, 1}};
  mm::MeshSizeCriteria c;
  c.max_size = h;
  c.refine_near = {{{0.6e-3, 0.5e-3}, 0.3 * h, 0.5}};  // graded, so triangles differ in size
  return mm::triangulate(d, c);
}

// A laminate with membrane-bending coupling (B != 0): two layers of different E.
mf::PlanformSection bilayer() {
  mf::PlanformSection s;
  s.regions = {1};
  mf::Layer a, b;
  a.name = "bottom";
  a.youngs_modulus = 110e9;
  a.poisson_ratio = 0.27;
  a.density = 8500;
  a.thickness = 0.2e-3;
  b.name = "top";
  b.youngs_modulus = 63e9;
  b.poisson_ratio = 0.31;
  b.density = 7750;
  b.thickness = 0.15e-3;
  s.layers = {a, b};
  return s;
}

}  // namespace

// Rigid-body motions cost no energy: the free plate has exactly 6 zero eigenvalues
// (3 bending: w = 1, w = x, w = y; 3 membrane: u = 1, v = 1, in-plane rotation).
TEST(PlanformPlate, FreePlateHasSixRigidModesAndNoOther) {
  mf::PlanformPlateModel model;
  model.mesh = irregular_square(0.6e-3);
  model.sections = {bilayer()};
  const mf::PlanformMatrices m = mf::assemble_planform_matrices(model);
  const Eigen::MatrixXd K(m.stiffness), M(m.mass);
  ASSERT_LT(K.rows(), 600);  // dense eigen solve below
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  const Eigen::VectorXd lam = es.eigenvalues();
  std::printf("free plate (%d DOFs): lambda_1..7 / lambda_7 = ", static_cast<int>(K.rows()));
  for (int k = 0; k < 7; ++k) std::printf("%.2e ", lam(k) / lam(6));
  std::printf("\n");
  // Six zeros to round-off (cond(K) ~ 1e12 here: relative 1e-6 of the first elastic mode).
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(lam(k)), 1e-6 * lam(6)) << "k = " << k;
  // ... and the seventh is elastic: no spurious mechanism (a zero-energy mode would
  // sit near zero; the first elastic mode of this 2 x 1.5 mm plate is O(1e10) s^-2).
  EXPECT_GT(lam(6), 1e8);

  // The explicit rigid motions give K r = 0 (relative to |K| |r|, round-off 1e-12).
  const int V = model.mesh.vertex_count();
  const mm::QuadraticTriangleMesh q = mm::make_quadratic(model.mesh);
  for (int mode = 0; mode < 6; ++mode) {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(K.rows());
    for (int n = 0; n < q.node_count(); ++n) {
      const double x = q.nodes[n].x, y = q.nodes[n].y;
      const int iu = n < V ? 5 * n + 3 : 5 * V + 2 * (n - V);
      if (n < V) {
        if (mode == 0) r(5 * n) = 1.0;                     // w = 1
        if (mode == 1) r(5 * n) = x, r(5 * n + 2) = -1.0;  // w = x: theta_y = -dw/dx
        if (mode == 2) r(5 * n) = y, r(5 * n + 1) = 1.0;   // w = y: theta_x = dw/dy
      }
      if (mode == 3) r(iu) = 1.0;                // u = 1
      if (mode == 4) r(iu + 1) = 1.0;            // v = 1
      if (mode == 5) r(iu) = -y, r(iu + 1) = x;  // in-plane rotation
    }
    const double rel = (K * r).norm() / (K.norm() * r.norm());
    EXPECT_LT(rel, 1e-12) << "rigid mode " << mode;
  }
}

// Irons patch test: boundary DOFs from w = quadratic (constant curvature) and u, v
// linear (constant membrane strain) on an irregular mesh of a coupled laminate; the
// interior DOFs must reproduce the same field (to round-off).
TEST(PlanformPlate, ConstantCurvatureAndStrainPatchTest) {
  for (mf::MembraneInterpolation mem :
       {mf::MembraneInterpolation::quadratic, mf::MembraneInterpolation::linear}) {
    mf::PlanformPlateModel model;
    model.mesh = irregular_square(0.5e-3);
    model.sections = {bilayer()};
    model.membrane = mem;
    const mf::PlanformMatrices m = mf::assemble_planform_matrices(model);
    const int V = model.mesh.vertex_count();
    const mm::QuadraticTriangleMesh q = mm::make_quadratic(model.mesh);
    const bool lst = mem == mf::MembraneInterpolation::quadratic;
    const int n = static_cast<int>(m.stiffness.rows());
    // w = 0.5 a x^2 + b x y + 0.5 c y^2 + ..., u = e x + f y, v = g x + k y  (SI, small)
    const double a = 3.0, b = -1.5, c = 2.0, e = 1e-4, f = -2e-4, g = 0.5e-4, k = 3e-4;
    Eigen::VectorXd exact = Eigen::VectorXd::Zero(n);
    std::vector<char> boundary(n, 0);
    std::vector<char> on_edge(q.node_count(), 0);
    for (const auto& ed : q.edges) on_edge[ed.a] = on_edge[ed.b] = on_edge[ed.mid] = 1;
    for (int p = 0; p < q.node_count(); ++p) {
      const double x = q.nodes[p].x, y = q.nodes[p].y;
      if (p < V) {
        exact(5 * p) = 0.5 * a * x * x + b * x * y + 0.5 * c * y * y + 1e-5 * x;
        exact(5 * p + 1) = b * x + c * y;            // theta_x = dw/dy
        exact(5 * p + 2) = -(a * x + b * y + 1e-5);  // theta_y = -dw/dx
      }
      if (p >= V && !lst) continue;
      const int iu = p < V ? 5 * p + 3 : 5 * V + 2 * (p - V);
      exact(iu) = e * x + f * y;
      exact(iu + 1) = g * x + k * y;
      if (on_edge[p]) {
        const int first = p < V ? 5 * p : iu;
        const int last = p < V ? 5 * p + 4 : iu + 1;
        for (int i = first; i <= last; ++i) boundary[i] = 1;
      }
    }
    std::vector<int> in, bd;
    for (int i = 0; i < n; ++i) (boundary[i] ? bd : in).push_back(i);
    const Eigen::MatrixXd K(m.stiffness);
    Eigen::MatrixXd Kii(in.size(), in.size()), Kib(in.size(), bd.size());
    Eigen::VectorXd xb(bd.size()), xe(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) {
      xe(i) = exact(in[i]);
      for (std::size_t j = 0; j < in.size(); ++j) Kii(i, j) = K(in[i], in[j]);
      for (std::size_t j = 0; j < bd.size(); ++j) Kib(i, j) = K(in[i], bd[j]);
    }
    for (std::size_t j = 0; j < bd.size(); ++j) xb(j) = exact(bd[j]);
    ASSERT_GT(in.size(), 20u);  // the patch has interior nodes
    const Eigen::VectorXd xi = Kii.ldlt().solve(-Kib * xb);
    // Round-off of a ~1e10-conditioned interior solve: 1e-7 relative.
    const double err = (xi - xe).cwiseAbs().maxCoeff() / xe.cwiseAbs().maxCoeff();
    std::printf("patch test (%s membrane): max interior error %.2e\n", lst ? "LST" : "CST", err);
    EXPECT_LT(err, 1e-7);
  }
}

// Cantilever strip, nu = 0 (no anticlastic coupling: cylindrical bending is then an
// exact plate solution and the plate strip is an Euler-Bernoulli beam), uniform tip
// line load P: w_tip = P L^3 / (3 E I).
TEST(PlanformPlate, CantileverStripMatchesBeamTheoryAndConverges) {
  const double L = 10e-3, b = 1e-3, t = 0.1e-3, E = 100e9, P = 1e-3;
  const double I = b * t * t * t / 12.0, ref = P * L * L * L / (3.0 * E * I);
  std::vector<double> err, h;
  for (int nx : {8, 16, 32, 64}) {
    mf::PlanformPlateModel model;
    model.mesh = mf::testing::rectangle_mesh(L, b, nx, std::max(1, nx / 8));
    model.sections = {mf::testing::single_layer({1}, E, 0.0, 1000, t)};
    model.supports = {{4, mf::EdgeCondition::clamped}};
    const mf::PlanformPlate plate(model);
    mf::PlanformLoad load;
    load.point_forces = mf::testing::edge_line_load(model.mesh, 2, P);
    const auto s = plate.solve_static(load);
    const double tip = mf::testing::edge_mean(model.mesh, s.w, 2);
    err.push_back(std::abs(tip / ref - 1.0));
    h.push_back(L / nx);
    std::printf("cantilever nx = %2d: w_tip / (PL^3/3EI) - 1 = %+.3e\n", nx, tip / ref - 1.0);
  }
  // DKT represents the beam's linear curvature, but its discrete Kirchhoff
  // constraints on the diagonal edges leave an O(h^2) error.
  EXPECT_LT(err.back(), 0.01);  // the O(h^2) DKT error at h = L/64 (printed above)
  for (std::size_t i = 1; i < err.size(); ++i) {
    if (err[i] < 1e-10) continue;  // exact to round-off: no order to measure
    const double p = observed_order(err[i - 1], err[i], h[i - 1], h[i]);
    std::printf("  order %zu: %.2f\n", i, p);
    EXPECT_GT(p, 1.7);  // O(h^2) displacement convergence of DKT (band 1.7..2.5)
    EXPECT_LT(p, 2.5);
  }
}

// Fixed-guided beam by symmetry: a clamped-clamped strip of length 2L with a central
// line load 2P has zero slope at mid-span, so each half is a fixed-guided beam of
// length L under P: w_mid = P L^3 / (12 E I), k = 12 E I / L^3.
TEST(PlanformPlate, FixedGuidedStripMatchesTwelveEIOverLCubed) {
  const double L = 5e-3, b = 1e-3, t = 0.1e-3, E = 4.02e9, P = 1e-4;
  const double I = b * t * t * t / 12.0, k_ref = 12.0 * E * I / (L * L * L);
  std::vector<double> err, h;
  for (int nx : {16, 32, 64, 128}) {
    mf::PlanformPlateModel model;
    model.mesh = mf::testing::rectangle_mesh(2 * L, b, nx, std::max(1, nx / 16));
    model.sections = {mf::testing::single_layer({1}, E, 0.0, 1145, t)};
    model.supports = {{4, mf::EdgeCondition::clamped}, {2, mf::EdgeCondition::clamped}};
    const mf::PlanformPlate plate(model);
    mf::PlanformLoad load;
    const int ny = std::max(1, nx / 16);
    for (int j = 0; j <= ny; ++j) {
      const double share = (j == 0 || j == ny) ? 0.5 / ny : 1.0 / ny;  // trapezoidal line load
      load.point_forces.push_back({{L, b * j / ny}, 2 * P * share});
    }
    const auto s = plate.solve_static(load);
    double w_mid = 0.0;
    for (int j = 0; j <= ny; ++j) {
      w_mid += s.w[mf::testing::nearest_vertex(model.mesh, {L, b * j / ny})] / (ny + 1);
    }
    const double k = P / w_mid;
    err.push_back(std::abs(k / k_ref - 1.0));
    h.push_back(2 * L / nx);
    std::printf("fixed-guided nx = %2d: k / (12EI/L^3) - 1 = %+.3e\n", nx, k / k_ref - 1.0);
  }
  EXPECT_LT(err.back(), 0.02);  // the O(h^2) DKT error in k at h = 2L/128 (printed above)
  for (std::size_t i = 1; i < err.size(); ++i) {
    if (err[i] < 1e-10) continue;
    const double p = observed_order(err[i - 1], err[i], h[i - 1], h[i]);
    std::printf("  order %zu: %.2f\n", i, p);
    EXPECT_GT(p, 1.7);  // O(h^2) (band 1.7..2.5)
    EXPECT_LT(p, 2.5);
  }
}

// Clamped circular plate under uniform pressure: w(0) = q a^4 / (64 D).
TEST(PlanformPlate, ClampedCircularPlateUnderPressureConverges) {
  const double a = 5e-3, t = 0.1e-3, E = 70e9, nu = 0.3, q = 1e3;
  const double D = E * t * t * t / (12.0 * (1.0 - nu * nu)), ref = q * std::pow(a, 4) / (64.0 * D);
  std::vector<double> err, signed_err, h;
  for (int div : {8, 12, 16}) {
    mm::PlanformMeshOptions o;
    o.element_size = a / div;
    mf::PlanformPlateModel model;
    model.mesh = mm::mesh_concentric_discs({a}, o);
    model.sections = {mf::testing::single_layer({0}, E, nu, 2700, t)};
    model.supports = {{0, mf::EdgeCondition::clamped}};
    const mf::PlanformPlate plate(model);
    mf::PlanformLoad load;
    load.region_pressure = {{0, q}};
    const auto s = plate.solve_static(load);
    const double w0 = s.w[mf::testing::nearest_vertex(model.mesh, {0, 0})];
    err.push_back(std::abs(w0 / ref - 1.0));
    signed_err.push_back(w0 / ref - 1.0);
    h.push_back(a / div);
    std::printf("clamped disc h = a/%2d (%5d DOFs): w0 / (qa^4/64D) - 1 = %+.3e\n", div,
                plate.dof_count(), w0 / ref - 1.0);
  }
  // 0.5%: O(h^2) DKT and polygonal-boundary error at h = a/16 (-4.8e-4 already at a/12).
  EXPECT_LT(err.back(), 0.005);
  // Below a/8 the error changes sign (pre-asymptotic: +2.0e-3 at a/6, -4.8e-4 at a/12);
  // the order is asserted on the pairs whose errors share a sign.
  int pairs = 0;
  for (std::size_t i = 1; i < err.size(); ++i) {
    const double p = observed_order(err[i - 1], err[i], h[i - 1], h[i]);
    const bool same_sign = (signed_err[i - 1] > 0) == (signed_err[i] > 0);
    std::printf("  order %zu: %.2f%s\n", i, p, same_sign ? "" : " (sign change, not asserted)");
    if (!same_sign) continue;
    ++pairs;
    EXPECT_GT(p, 1.5);  // O(h^2) (DKT + polygonal boundary); band 1.5..2.5 on unstructured meshes
    EXPECT_LT(p, 2.5);
  }
  EXPECT_GE(pairs, 1);
}

// The planform plate has no rotational-spring edge: an elastic support is refused by
// its field, not silently taken as simply supported.
TEST(PlanformPlate, RejectsAnElasticEdgeSupportByItsField) {
  mf::PlanformPlateModel model;
  model.mesh = mf::testing::rectangle_mesh(10e-3, 1e-3, 8, 1);
  model.sections = {mf::testing::single_layer({1}, 100e9, 0.3, 1000, 0.1e-3)};
  model.supports = {{4, mf::EdgeCondition::clamped}, {2, mf::EdgeCondition::elastic}};
  try {
    const mf::PlanformPlate plate(model);
    FAIL() << "an elastic edge was accepted";
  } catch (const microcomp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("model.supports[1].condition"), std::string::npos)
        << e.what();
  }
}
