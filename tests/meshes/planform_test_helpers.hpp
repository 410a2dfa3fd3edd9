// Test helpers shared by the planform mesh tests: region areas, the builders'
// circle step, the centre vertex, and catching an expected InputError.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace microcomp::test {

/// The builders' angular step on a circle of radius r: edges of about h, at least
/// 48 per full circle.
inline double circle_step(double r, double h) {
  return std::min(2.0 * std::numbers::pi / 48.0, h / r);
}

/// Area of each region's triangles, m^2.
inline std::map<int, double> region_area(const meshes::TriangleMesh& m) {
  std::map<int, double> a;
  for (int t = 0; t < m.triangle_count(); ++t) {
    const auto& v = m.triangles[t];
    const meshes::Point2 p = m.vertices[v[0]], q = m.vertices[v[1]], r = m.vertices[v[2]];
    a[m.triangle_region[t]] += 0.5 * ((q.x - p.x) * (r.y - p.y) - (r.x - p.x) * (q.y - p.y));
  }
  return a;
}

inline bool has_vertex_at_origin(const meshes::TriangleMesh& m) {
  return std::any_of(m.vertices.begin(), m.vertices.end(),
                     [](meshes::Point2 p) { return p.x == 0.0 && p.y == 0.0; });
}

/// Runs f, expects InputError, returns it.
template <class F>
InputError input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError("<none>", "<none>");
}

inline bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// Longest edge of the triangles at the mesh vertex at p (which must be one).
inline double longest_edge_at(const meshes::TriangleMesh& m, meshes::Point2 p) {
  int nearest = 0;
  for (int k = 1; k < m.vertex_count(); ++k)
    if (std::hypot(m.vertices[k].x - p.x, m.vertices[k].y - p.y) <
        std::hypot(m.vertices[nearest].x - p.x, m.vertices[nearest].y - p.y))
      nearest = k;
  // p is an input point the mesher keeps as a vertex: round-off on mm coordinates
  EXPECT_LT(std::hypot(m.vertices[nearest].x - p.x, m.vertices[nearest].y - p.y), 1e-15);
  double longest = 0.0;
  for (const auto& t : m.triangles)
    if (std::find(t.begin(), t.end(), nearest) != t.end())
      for (int i = 0; i < 3; ++i)
        longest = std::max(longest, std::hypot(m.vertices[t[(i + 1) % 3]].x - m.vertices[t[i]].x,
                                               m.vertices[t[(i + 1) % 3]].y - m.vertices[t[i]].y));
  return longest;
}

}  // namespace microcomp::test
