// The shared triangle kernel against exact results: the quadrature rules
// integrate every monomial up to their degree exactly over the reference
// triangle (int x^a y^b = a! b! / (a + b + 2)!), the affine geometry gives the
// shoelace area and gradients that reproduce linear fields, and the P2
// functions interpolate quadratics exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <span>

#include "microcomp/meshes/triangle_kernel.hpp"

namespace mm = microcomp::meshes;

namespace {

double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

// Largest total degree a rule integrates exactly on the unit right triangle.
int exact_degree(std::span<const mm::TrianglePoint> rule) {
  const mm::TriangleGeometry g = mm::triangle_geometry({0, 0}, {1, 0}, {0, 1});
  for (int degree = 0; degree <= 10; ++degree)
    for (int a = 0; a <= degree; ++a) {
      const int b = degree - a;
      double sum = 0.0;
      for (const mm::TrianglePoint& q : rule) {
        const mm::Point2 p = g.point_at(q.L);
        sum += q.w * g.area * std::pow(p.x, a) * std::pow(p.y, b);
      }
      const double exact = factorial(a) * factorial(b) / factorial(a + b + 2);
      // The tabulated points and weights carry 15 digits.
      if (std::abs(sum - exact) > 1e-13) return degree - 1;
    }
  return 10;
}

}  // namespace

TEST(TriangleKernel, RulesAreExactToTheirDegree) {
  EXPECT_EQ(exact_degree(mm::triangle_rule_degree2()), 2);
  EXPECT_EQ(exact_degree(mm::triangle_rule_degree5()), 5);
  EXPECT_EQ(exact_degree(mm::triangle_rule_degree6()), 6);
}

TEST(TriangleKernel, GeometryGivesTheShoelaceAreaAndExactGradients) {
  const mm::Point2 a{0.3, -0.2}, b{2.1, 0.4}, c{0.9, 1.7};
  const mm::TriangleGeometry g = mm::triangle_geometry(a, b, c);
  const double shoelace = 0.5 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
  // Exact relations on O(1) coordinates: every bound below is a few ulp of round-off.
  EXPECT_NEAR(g.area, shoelace, 1e-15);
  EXPECT_NEAR(mm::triangle_geometry(a, c, b).area, -shoelace, 1e-15);  // clockwise: negative
  // f = 2 - 3x + 5y has grad (-3, 5): sum_i f(p_i) grad L_i reproduces it.
  const auto f = [](const mm::Point2& p) { return 2.0 - 3.0 * p.x + 5.0 * p.y; };
  double fx = 0.0, fy = 0.0;
  for (int i = 0; i < 3; ++i) {
    fx += f(g.vertices[i]) * g.dLdx[i];
    fy += f(g.vertices[i]) * g.dLdy[i];
  }
  EXPECT_NEAR(fx, -3.0, 1e-14);
  EXPECT_NEAR(fy, 5.0, 1e-14);
}

TEST(TriangleKernel, P2FunctionsInterpolateQuadraticsWithTheirGradients) {
  const mm::TriangleGeometry g = mm::triangle_geometry({0.3, -0.2}, {2.1, 0.4}, {0.9, 1.7});
  const auto f = [](double x, double y) {
    return 1.0 + x - 2.0 * y + 0.5 * x * x - x * y + 3.0 * y * y;
  };
  // Nodal values: corners, then mid-sides 01, 12, 20.
  std::array<mm::Point2, 6> nodes;
  for (int i = 0; i < 3; ++i) nodes[i] = g.vertices[i];
  for (int m = 0; m < 3; ++m) {
    const mm::Point2 p = g.vertices[m], q = g.vertices[(m + 1) % 3];
    nodes[3 + m] = {0.5 * (p.x + q.x), 0.5 * (p.y + q.y)};
  }
  for (const mm::TrianglePoint& q : mm::triangle_rule_degree5()) {
    const mm::P2Values v = mm::p2_shape(q.L, g);
    const mm::Point2 x = g.point_at(q.L);
    double value = 0.0, dx = 0.0, dy = 0.0, unity = 0.0;
    for (int a = 0; a < 6; ++a) {
      const double fa = f(nodes[a].x, nodes[a].y);
      value += v.N[a] * fa, dx += v.dx[a] * fa, dy += v.dy[a] * fa, unity += v.N[a];
    }
    // Quadratics are interpolated exactly: round-off of O(1) sums of six terms.
    EXPECT_NEAR(unity, 1.0, 1e-14);
    EXPECT_NEAR(value, f(x.x, x.y), 1e-13);
    EXPECT_NEAR(dx, 1.0 + x.x - x.y, 1e-13);
    EXPECT_NEAR(dy, -2.0 - x.x + 6.0 * x.y, 1e-13);
  }
}
