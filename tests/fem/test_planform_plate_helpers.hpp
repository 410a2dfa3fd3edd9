// Meshes and models shared by the planform plate tests.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "microcomp/fem/planform_plate.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace microcomp::fem::testing {

/// Structured mesh of the rectangle [0, L] x [0, b]: nx x ny cells, each cut along the
/// diagonal (alternating direction so the mesh has no preferred diagonal). Edge tags:
/// 1 bottom (y = 0), 2 right (x = L), 3 top, 4 left (x = 0); region 1.
inline meshes::TriangleMesh rectangle_mesh(double L, double b, int nx, int ny) {
  meshes::TriangleMesh m;
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) m.vertices.push_back({L * i / nx, b * j / ny});
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int a = id(i, j), c = id(i + 1, j), d = id(i + 1, j + 1), e = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        m.triangles.push_back({a, c, d});
        m.triangles.push_back({a, d, e});
      } else {
        m.triangles.push_back({a, c, e});
        m.triangles.push_back({c, d, e});
      }
      m.triangle_region.push_back(1);
      m.triangle_region.push_back(1);
    }
  }
  for (int i = 0; i < nx; ++i) {
    m.edges.push_back({id(i, 0), id(i + 1, 0), 1, true});
    m.edges.push_back({id(i + 1, ny), id(i, ny), 3, true});
  }
  for (int j = 0; j < ny; ++j) {
    m.edges.push_back({id(nx, j), id(nx, j + 1), 2, true});
    m.edges.push_back({id(0, j + 1), id(0, j), 4, true});
  }
  return m;
}

/// One homogeneous isotropic layer.
inline PlanformSection single_layer(std::vector<int> regions, double E, double nu, double rho,
                                    double t) {
  PlanformSection s;
  s.regions = std::move(regions);
  Layer L;
  L.name = "plate";
  L.youngs_modulus = E;
  L.poisson_ratio = nu;
  L.density = rho;
  L.thickness = t;
  s.layers = {L};
  return s;
}

/// Uniform line load of total force P along the edges of `tag` (trapezoidal lumping:
/// exact work for a w that is linear along the edge).
inline std::vector<PointForce> edge_line_load(const meshes::TriangleMesh& m, int tag, double P) {
  double length = 0.0;
  for (const auto& e : m.edges) {
    if (e.tag == tag) {
      length +=
          std::hypot(m.vertices[e.b].x - m.vertices[e.a].x, m.vertices[e.b].y - m.vertices[e.a].y);
    }
  }
  std::vector<PointForce> f;
  for (const auto& e : m.edges) {
    if (e.tag != tag) continue;
    const double l =
        std::hypot(m.vertices[e.b].x - m.vertices[e.a].x, m.vertices[e.b].y - m.vertices[e.a].y);
    f.push_back({m.vertices[e.a], 0.5 * P * l / length});
    f.push_back({m.vertices[e.b], 0.5 * P * l / length});
  }
  return f;
}

/// Mean vertex w on the edges of `tag`, weighted by the edge lengths.
inline double edge_mean(const meshes::TriangleMesh& m, const std::vector<double>& w, int tag) {
  double sum = 0.0, length = 0.0;
  for (const auto& e : m.edges) {
    if (e.tag != tag) continue;
    const double l =
        std::hypot(m.vertices[e.b].x - m.vertices[e.a].x, m.vertices[e.b].y - m.vertices[e.a].y);
    sum += 0.5 * l * (w[e.a] + w[e.b]);
    length += l;
  }
  return sum / length;
}

/// Index of the vertex nearest to p.
inline int nearest_vertex(const meshes::TriangleMesh& m, meshes::Point2 p) {
  int best = 0;
  double d = 1e300;
  for (int v = 0; v < m.vertex_count(); ++v) {
    const double r = std::hypot(m.vertices[v].x - p.x, m.vertices[v].y - p.y);
    if (r < d) d = r, best = v;
  }
  return best;
}

/// Observed order log(e1/e2)/log(h1/h2).
inline double observed_order(double e1, double e2, double h1, double h2) {
  return std::log(e1 / e2) / std::log(h1 / h2);
}

}  // namespace microcomp::fem::testing
