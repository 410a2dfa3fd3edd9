// What every finite element on a straight-sided triangle needs, once for fem and
// cfd: the geometry of the affine map (area and the constant gradients of the
// area coordinates L0, L1, L2), quadrature rules in area coordinates, and the
// quadratic (P2) shape functions with their x, y derivatives.
#pragma once

#include <array>

#include "microcomp/meshes/triangle_mesh.hpp"

namespace microcomp::meshes {

/// A quadrature point in area coordinates; the weights of a rule sum to 1, so
/// int f dA ~ area * sum w f(L).
struct TrianglePoint {
  std::array<double, 3> L;
  double w;
};

/// Degree 2, 3 interior points (the midpoints of the medians' thirds).
inline const std::array<TrianglePoint, 3>& triangle_rule_degree2() {
  static const std::array<TrianglePoint, 3> r = {{{{2.0 / 3, 1.0 / 6, 1.0 / 6}, 1.0 / 3},
                                                  {{1.0 / 6, 2.0 / 3, 1.0 / 6}, 1.0 / 3},
                                                  {{1.0 / 6, 1.0 / 6, 2.0 / 3}, 1.0 / 3}}};
  return r;
}

/// Dunavant degree 5, 7 points: exact for the degree-4 products of P2 functions.
inline const std::array<TrianglePoint, 7>& triangle_rule_degree5() {
  static const std::array<TrianglePoint, 7> r = [] {
    const double a1 = 0.059715871789770, b1 = 0.470142064105115, w1 = 0.132394152788506;
    const double a2 = 0.797426985353087, b2 = 0.101286507323456, w2 = 0.125939180544827;
    return std::array<TrianglePoint, 7>{{{{1.0 / 3, 1.0 / 3, 1.0 / 3}, 0.225},
                                         {{a1, b1, b1}, w1},
                                         {{b1, a1, b1}, w1},
                                         {{b1, b1, a1}, w1},
                                         {{a2, b2, b2}, w2},
                                         {{b2, a2, b2}, w2},
                                         {{b2, b2, a2}, w2}}};
  }();
  return r;
}

/// Dunavant degree 6, 12 points: exact for products of two cubics.
inline const std::array<TrianglePoint, 12>& triangle_rule_degree6() {
  static const std::array<TrianglePoint, 12> r = [] {
    std::array<TrianglePoint, 12> p{};
    std::size_t n = 0;
    const auto perm3 = [&](double a, double b, double w) {
      p[n++] = {{a, b, b}, w};
      p[n++] = {{b, a, b}, w};
      p[n++] = {{b, b, a}, w};
    };
    perm3(0.501426509658179, 0.249286745170910, 0.116786275726379);
    perm3(0.873821971016996, 0.063089014491502, 0.050844906370207);
    const double a = 0.053145049844817, b = 0.310352451033784, c = 0.636502499121399;
    const double w = 0.082851075618374;
    for (const std::array<double, 3>& L : std::array<std::array<double, 3>, 6>{
             {{a, b, c}, {a, c, b}, {b, a, c}, {b, c, a}, {c, a, b}, {c, b, a}}})
      p[n++] = {L, w};
    return p;
  }();
  return r;
}

/// The affine triangle (p0, p1, p2): signed area (> 0 counter-clockwise) and
/// dL_i/dx = (y_j - y_k) / 2A, dL_i/dy = (x_k - x_j) / 2A, (i, j, k) cyclic.
struct TriangleGeometry {
  std::array<Point2, 3> vertices;
  double area = 0.0;
  std::array<double, 3> dLdx{}, dLdy{};

  /// The point at area coordinates L.
  Point2 point_at(const std::array<double, 3>& L) const {
    return {L[0] * vertices[0].x + L[1] * vertices[1].x + L[2] * vertices[2].x,
            L[0] * vertices[0].y + L[1] * vertices[1].y + L[2] * vertices[2].y};
  }
  /// The area coordinates of p (inverse of point_at; outside the triangle some are < 0).
  std::array<double, 3> area_coordinates(const Point2& p) const {
    const double dx = p.x - vertices[0].x, dy = p.y - vertices[0].y;
    const double L1 = dLdx[1] * dx + dLdy[1] * dy, L2 = dLdx[2] * dx + dLdy[2] * dy;
    return {1.0 - L1 - L2, L1, L2};
  }
};

inline TriangleGeometry triangle_geometry(const Point2& p0, const Point2& p1, const Point2& p2) {
  TriangleGeometry g;
  g.vertices = {p0, p1, p2};
  const double two_a = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
  g.area = 0.5 * two_a;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    g.dLdx[i] = (g.vertices[j].y - g.vertices[k].y) / two_a;
    g.dLdy[i] = (g.vertices[k].x - g.vertices[j].x) / two_a;
  }
  return g;
}

/// P2 shape functions at area coordinates L, corners then mid-sides 01, 12, 20:
/// N_i = L_i (2 L_i - 1), N_ij = 4 L_i L_j, with their x, y derivatives.
struct P2Values {
  std::array<double, 6> N{}, dx{}, dy{};
};

inline P2Values p2_shape(const std::array<double, 3>& L, const std::array<double, 3>& dLdx,
                         const std::array<double, 3>& dLdy) {
  P2Values v;
  for (int a = 0; a < 3; ++a) {
    v.N[a] = L[a] * (2.0 * L[a] - 1.0);
    v.dx[a] = (4.0 * L[a] - 1.0) * dLdx[a];
    v.dy[a] = (4.0 * L[a] - 1.0) * dLdy[a];
  }
  for (int m = 0; m < 3; ++m) {
    const int i = m, j = (m + 1) % 3;
    v.N[3 + m] = 4.0 * L[i] * L[j];
    v.dx[3 + m] = 4.0 * (L[j] * dLdx[i] + L[i] * dLdx[j]);
    v.dy[3 + m] = 4.0 * (L[j] * dLdy[i] + L[i] * dLdy[j]);
  }
  return v;
}

inline P2Values p2_shape(const std::array<double, 3>& L, const TriangleGeometry& g) {
  return p2_shape(L, g.dLdx, g.dLdy);
}

}  // namespace microcomp::meshes
