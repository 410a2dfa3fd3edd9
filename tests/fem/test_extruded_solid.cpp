// The solid element against the closed forms of bars (bar_section.hpp and
// Timoshenko beam theory) over the width-to-thickness ratios valve arms are
// drawn with, and its convergence order.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "microcomp/fem/bar_section.hpp"
#include "microcomp/fem/extruded_solid.hpp"
#include "test_planform_plate_helpers.hpp"

namespace microcomp::fem {
namespace {

constexpr double kE = 4.02e9, kNu = 0.22, kRho = 1145.0, kT = 100e-6;
constexpr double kG = kE / (2.0 * (1.0 + kNu));
// Edge tags of testing::rectangle_mesh: 2 the far end x = L, 4 the root x = 0.
constexpr int kFarEnd = 2, kRoot = 4;

struct Bar {
  double length, width;
  int nx, ny, layers;
};

ExtrudedSolidModel bar_model(const Bar& b) {
  ExtrudedSolidModel m;
  m.planform = testing::rectangle_mesh(b.length, b.width, b.nx, b.ny);
  m.thickness = kT;
  m.layers = b.layers;
  m.material = {kE, kNu, kRho};
  m.supports = {SolidFaceSupport::clamped(kRoot)};
  return m;
}

// A bar meshed with elements of about `size` along it, `per_short` quadratic
// elements across the short side of its section.
Bar bar(double width_over_t, double length, int per_short) {
  const double w = width_over_t * kT, short_side = std::min(w, kT);
  const double h = short_side / per_short;
  const int ny = std::max(1, static_cast<int>(std::lround(w / h)));
  const int layers = std::max(1, static_cast<int>(std::lround(kT / h)));
  const int nx =
      std::max(4, static_cast<int>(std::lround(length / (2.0 * std::max(h, 0.25 * kT)))));
  return {length, w, nx, ny, layers};
}

// Mean u_z of the far end face under a uniform shear traction of total force P
// along z (the work-conjugate tip deflection), m.
double tip_deflection(const ExtrudedSolid& solid, const Bar& b, double P) {
  const double tau = P / (b.width * kT);
  const SolidStaticSolution x = solid.solve_static(solid.side_load(
      kFarEnd, [tau](const Eigen::Vector3d&) { return Eigen::Vector3d(0, 0, tau); }));
  const Eigen::VectorXd unit = solid.side_load(
      kFarEnd, [&](const Eigen::Vector3d&) { return Eigen::Vector3d(0, 0, 1.0 / (b.width * kT)); });
  return unit.dot(x.dofs);  // int u_z dA / A
}

double timoshenko_cantilever(const Bar& b, double P) {
  const double I = b.width * kT * kT * kT / 12.0, A = b.width * kT;
  const double kappa = rectangle_shear_coefficient(kNu);
  return P * std::pow(b.length, 3) / (3.0 * kE * I) + P * b.length / (kappa * kG * A);
}

double timoshenko_fixed_guided(const Bar& b, double P) {
  const double I = b.width * kT * kT * kT / 12.0, A = b.width * kT;
  const double kappa = rectangle_shear_coefficient(kNu);
  return P * std::pow(b.length, 3) / (12.0 * kE * I) + P * b.length / (kappa * kG * A);
}

// Beam theory leaves out the root's restraint of the section's warping and
// anticlastic bending, a relative error of order (t/L)^2 and nu^2 max(w, t) / L;
// at L = 12 max(w, t) that is a few 1e-3, so the bars are checked to 1 %.
class BarBending : public ::testing::TestWithParam<double> {};

TEST_P(BarBending, CantileverTipDeflectionIsTimoshenkos) {
  const double r = GetParam();
  const Bar b = bar(r, 12.0 * std::max(r, 1.0) * kT, 2);
  const ExtrudedSolid solid(bar_model(b));
  const double fe = tip_deflection(solid, b, 1e-3), beam = timoshenko_cantilever(b, 1e-3);
  RecordProperty("fe_over_timoshenko", std::to_string(fe / beam));
  EXPECT_NEAR(fe / beam, 1.0, 0.01) << "w/t = " << r;
}

TEST_P(BarBending, FixedGuidedDeflectionIsTimoshenkos) {
  const double r = GetParam();
  const Bar b = bar(r, 12.0 * std::max(r, 1.0) * kT, 2);
  ExtrudedSolidModel m = bar_model(b);
  // Guided end: no axial or lateral motion (the face cannot rotate), free along z.
  SolidFaceSupport guided;
  guided.edge_tag = kFarEnd;
  guided.displacement = {0.0, 0.0, std::nullopt};
  m.supports.push_back(guided);
  const ExtrudedSolid solid(m);
  const double fe = tip_deflection(solid, b, 1e-3), beam = timoshenko_fixed_guided(b, 1e-3);
  RecordProperty("fe_over_timoshenko", std::to_string(fe / beam));
  EXPECT_NEAR(fe / beam, 1.0, 0.01) << "w/t = " << r;
}

// Twist rate between L/3 and 2L/3 (away from the warping restraint at the clamp
// and the load at the end) under a torque T applied as a linear traction.
double torsional_rigidity(const Bar& b) {
  const ExtrudedSolid solid(bar_model(b));
  const double w = b.width, T = 1e-6;
  const double polar = w * kT * (w * w + kT * kT) / 12.0;
  const SolidStaticSolution x =
      solid.solve_static(solid.side_load(kFarEnd, [&](const Eigen::Vector3d& p) {
        return Eigen::Vector3d(0.0, -(p.z() - kT / 2) * T / polar, (p.y() - w / 2) * T / polar);
      }));
  auto twist_at = [&](double xs) {
    double num = 0.0, den = 0.0;
    const auto& q = solid.planform();
    for (int i = 0; i < q.node_count(); ++i) {
      if (std::abs(q.nodes[i].x - xs) > 1e-9 * b.length) continue;
      for (int l = 0; l < solid.levels(); ++l) {
        const Eigen::Vector3d p = solid.node_position(l, i);
        const Eigen::Vector3d u = x.node.row(l * q.node_count() + i);
        const double y = p.y() - w / 2, z = p.z() - kT / 2;
        num += y * u.z() - z * u.y();
        den += y * y + z * z;
      }
    }
    return num / den;
  };
  const double x1 = b.length / 3.0, x2 = 2.0 * b.length / 3.0;
  return T * (x2 - x1) / (twist_at(x2) - twist_at(x1));
}

TEST_P(BarBending, TorsionalRigidityIsSaintVenants) {
  const double r = GetParam();
  // The clamp's warping restraint decays within about a quarter of the long side of
  // the section, so L = 6 max(w, t) leaves the middle third free of it.
  Bar b = bar(r, 6.0 * std::max(r, 1.0) * kT, 3);
  b.nx = 3 * ((b.nx + 2) / 3);  // sections at L/3 and 2L/3 are mesh lines
  const double gj = torsional_rigidity(b);
  const double exact = kG * saint_venant_torsion_constant(b.width, kT);
  RecordProperty("fe_over_saint_venant", std::to_string(gj / exact));
  EXPECT_NEAR(gj / exact, 1.0, 0.01) << "w/t = " << r;
}

INSTANTIATE_TEST_SUITE_P(WidthOverThickness, BarBending,
                         ::testing::Values(0.3, 0.6, 1.0, 2.0, 5.0));

TEST(SaintVenantSeries, MatchesTheTabulatedCoefficients) {
  // Timoshenko & Goodier, Table 6: J = beta a b^3 for a / b = 1, 2, 3, 5, 10 (3 digits).
  const std::vector<std::pair<double, double>> table = {
      {1.0, 0.141}, {2.0, 0.229}, {3.0, 0.263}, {5.0, 0.291}, {10.0, 0.312}};
  for (const auto& [ratio, beta] : table) {
    EXPECT_NEAR(saint_venant_torsion_constant(ratio, 1.0) / ratio, beta, 5e-4) << ratio;
    EXPECT_NEAR(saint_venant_torsion_constant(1.0, ratio) / ratio, beta, 5e-4) << ratio;
  }
  // The plate strip's w t^3 / 3 is the limit of a wide strip.
  EXPECT_NEAR(strip_torsion_ratio(1000.0, 1.0), 1.0, 1e-3);
}

TEST(SolidConvergence, TorsionConvergesAtTheQuadraticElementsOrder) {
  // Square section: the twist rate error halves h three times.
  std::vector<double> error;
  for (int n : {1, 2, 4}) {
    Bar b{12.0 * kT, kT, 12, n, n};
    const double exact = kG * saint_venant_torsion_constant(kT, kT);
    error.push_back(std::abs(torsional_rigidity(b) / exact - 1.0));
  }
  const double order = std::log2(error[1] / error[2]);
  RecordProperty("order", std::to_string(order));
  std::printf("torsion errors %.3e %.3e %.3e, order %.2f\n", error[0], error[1], error[2], order);
  EXPECT_GT(order, 2.5);
}

TEST(SolidModes, BendingModesAreOutOfPlaneAndInPlaneModesAreNot) {
  // A bar narrower than thick: its first mode bends in the plane (E t w^3 / 12 < E w t^3 / 12).
  const Bar b = bar(0.5, 20.0 * kT, 2);
  const ExtrudedSolid solid(bar_model(b));
  const SolidModes modes = solid.solve_modes(2);
  EXPECT_LT(solid.out_of_plane_fraction(modes.shapes.col(0)), 1e-6);
  // Out-of-plane bending also moves material along x (u_x = -z dw/dx, the sections'
  // rotation): a share of order (t / L)^2 = 2.5e-3 of the kinetic energy.
  EXPECT_GT(solid.out_of_plane_fraction(modes.shapes.col(1)), 1.0 - 5e-3);
  // Euler-Bernoulli cantilever: f1 = 1.8751^2 sqrt(E I / (rho A L^4)) / (2 pi) with the
  // in-plane I = t w^3 / 12; shear and rotary inertia lower it by a relative amount of
  // order (w / L)^2 = 6e-4 (depth w = t / 2, L = 20 t), so 1 % holds.
  const double A = b.width * kT, L = b.length;
  const double in_plane =
      1.8751 * 1.8751 / (2 * std::numbers::pi) *
      std::sqrt(kE * kT * std::pow(b.width, 3) / 12.0 / (kRho * A * std::pow(L, 4)));
  EXPECT_NEAR(modes.frequency[0] / in_plane, 1.0, 0.01);
}

}  // namespace
}  // namespace microcomp::fem
