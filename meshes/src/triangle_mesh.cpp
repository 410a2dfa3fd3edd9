// PlanarDomain helpers, mesh quality and quadratic (P2) triangles. The CGAL
// mesher itself is in triangle_mesh_cgal.cpp.
#include "microcomp/meshes/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <utility>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "microcomp/meshes/triangle_kernel.hpp"

namespace microcomp::meshes {
int PlanarDomain::add_point(Point2 p) {
  points.push_back(p);
  return static_cast<int>(points.size()) - 1;
}

int PlanarDomain::add_polygon(std::span<const Point2> vertices, std::span<const int> segment_tags) {
  MICROCOMP_REQUIRE(vertices.size() >= 3, "domain.polygon", "needs at least 3 vertices");
  MICROCOMP_REQUIRE(segment_tags.size() == vertices.size(), "domain.polygon",
                    "needs one tag per segment (" + std::to_string(vertices.size()) + "), got " +
                        std::to_string(segment_tags.size()));
  const int first = static_cast<int>(points.size());
  const int n = static_cast<int>(vertices.size());
  for (const Point2& p : vertices) points.push_back(p);
  for (int k = 0; k < n; ++k) segments.push_back({first + k, first + (k + 1) % n, segment_tags[k]});
  return first;
}

void PlanarDomain::validate() const {
  MICROCOMP_REQUIRE(points.size() >= 3, "domain.points", "needs at least 3 points");
  for (std::size_t k = 0; k < points.size(); ++k)
    MICROCOMP_REQUIRE(std::isfinite(points[k].x) && std::isfinite(points[k].y),
                      "domain.points[" + std::to_string(k) + "]", "must be finite");
  const int n = static_cast<int>(points.size());
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const TaggedSegment& s = segments[k];
    const std::string f = "domain.segments[" + std::to_string(k) + "]";
    MICROCOMP_REQUIRE(s.a >= 0 && s.a < n && s.b >= 0 && s.b < n, f,
                      "point index out of range [0, " + std::to_string(n) + ")");
    MICROCOMP_REQUIRE(
        std::hypot(points[s.a].x - points[s.b].x, points[s.a].y - points[s.b].y) > 0.0, f,
        "has zero length");
  }
  MICROCOMP_REQUIRE(!segments.empty(), "domain.segments", "needs a closed boundary");
  MICROCOMP_REQUIRE(!regions.empty(), "domain.regions", "needs at least one region seed");
}

void MeshSizeCriteria::validate() const {
  MICROCOMP_REQUIRE(min_angle_degrees > 0.0 && min_angle_degrees <= 20.7, "mesh.min_angle_degrees",
                    "must be in (0, 20.7] for Delaunay refinement to terminate, got " +
                        format_number(min_angle_degrees));
  MICROCOMP_REQUIRE(std::isfinite(max_size) && max_size >= 0.0, "mesh.max_size",
                    "must be >= 0 m, got " + format_number(max_size));
  for (std::size_t k = 0; k < refine_near.size(); ++k) {
    MICROCOMP_REQUIRE(refine_near[k].size > 0.0, "mesh.refine_near[" + std::to_string(k) + "].size",
                      "must be > 0 m, got " + format_number(refine_near[k].size));
    MICROCOMP_REQUIRE(refine_near[k].growth >= 0.0,
                      "mesh.refine_near[" + std::to_string(k) + "].growth",
                      "must be >= 0, got " + format_number(refine_near[k].growth));
  }
}

MeshQuality mesh_quality(const TriangleMesh& mesh) {
  MeshQuality q;
  q.vertices = mesh.vertex_count();
  q.triangles = mesh.triangle_count();
  q.min_angle_degrees = 180.0;
  q.min_edge = std::numeric_limits<double>::max();
  for (const auto& t : mesh.triangles) {
    const Point2 p[3] = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    for (int i = 0; i < 3; ++i) {
      const Point2 a = p[i], b = p[(i + 1) % 3], c = p[(i + 2) % 3];
      const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - a.x, vy = c.y - a.y;
      const double angle =
          std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy) * 180.0 / std::numbers::pi;
      q.min_angle_degrees = std::min(q.min_angle_degrees, angle);
      q.max_angle_degrees = std::max(q.max_angle_degrees, angle);
      const double len = std::hypot(ux, uy);
      q.min_edge = std::min(q.min_edge, len);
      q.max_edge = std::max(q.max_edge, len);
    }
    q.area += triangle_geometry(p[0], p[1], p[2]).area;
  }
  if (mesh.triangles.empty()) q.min_angle_degrees = q.min_edge = 0.0;
  return q;
}

QuadraticTriangleMesh make_quadratic(const TriangleMesh& mesh) {
  QuadraticTriangleMesh q;
  q.nodes = mesh.vertices;
  q.vertex_count = mesh.vertex_count();
  q.triangle_region = mesh.triangle_region;
  std::map<std::pair<int, int>, int> midside;
  auto mid = [&](int a, int b) {
    const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
    auto it = midside.find(key);
    if (it != midside.end()) return it->second;
    const int id = static_cast<int>(q.nodes.size());
    q.nodes.push_back(Point2{0.5 * (mesh.vertices[a].x + mesh.vertices[b].x),
                             0.5 * (mesh.vertices[a].y + mesh.vertices[b].y)});
    midside.emplace(key, id);
    return id;
  };
  q.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    q.triangles.push_back({t[0], t[1], t[2], mid(t[0], t[1]), mid(t[1], t[2]), mid(t[2], t[0])});
  for (const TaggedEdge& e : mesh.edges) {
    QuadraticTriangleMesh::Edge qe;
    qe.a = e.a;
    qe.b = e.b;
    qe.mid = mid(e.a, e.b);
    qe.tag = e.tag;
    qe.boundary = e.boundary;
    q.edges.push_back(qe);
  }
  return q;
}

RefinedTriangleMesh refine_uniformly(const TriangleMesh& mesh) {
  // The midpoints are numbered exactly as make_quadratic numbers its midside
  // nodes, so a coarse P2 field's nodal values are the refined mesh's vertex values.
  const QuadraticTriangleMesh q = make_quadratic(mesh);
  RefinedTriangleMesh r;
  r.mesh.vertices = q.nodes;
  r.mesh.triangles.reserve(4 * q.triangles.size());
  r.mesh.triangle_region.reserve(4 * q.triangles.size());
  r.parent.reserve(4 * q.triangles.size());
  for (std::size_t t = 0; t < q.triangles.size(); ++t) {
    const auto& n = q.triangles[t];  // v0 v1 v2 m01 m12 m20
    const std::array<std::array<int, 3>, 4> children = {
        {{n[0], n[3], n[5]}, {n[3], n[1], n[4]}, {n[5], n[4], n[2]}, {n[3], n[4], n[5]}}};
    for (const auto& c : children) {
      r.mesh.triangles.push_back(c);
      r.mesh.triangle_region.push_back(q.triangle_region[t]);
      r.parent.push_back(static_cast<int>(t));
    }
  }
  r.mesh.edges.reserve(2 * q.edges.size());
  for (const QuadraticTriangleMesh::Edge& e : q.edges) {
    r.mesh.edges.push_back({e.a, e.mid, e.tag, e.boundary});
    r.mesh.edges.push_back({e.mid, e.b, e.tag, e.boundary});
  }
  return r;
}

void label_longest_edges(TriangleMesh& mesh) {
  const auto length2 = [&](int a, int b) {
    const Point2 &p = mesh.vertices[a], &q = mesh.vertices[b];
    return (p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y);
  };
  for (auto& t : mesh.triangles) {
    int longest = 0;  // edge k joins t[k] and t[k+1]
    for (int k = 1; k < 3; ++k)
      if (length2(t[k], t[(k + 1) % 3]) > length2(t[longest], t[(longest + 1) % 3])) longest = k;
    std::rotate(t.begin(), t.begin() + longest, t.end());
  }
}

namespace {
using EdgeKey = std::pair<int, int>;
EdgeKey edge_key(int a, int b) { return {std::min(a, b), std::max(a, b)}; }
}  // namespace

RefinedTriangleMesh refine_locally(const TriangleMesh& mesh, std::span<const char> marked) {
  MICROCOMP_REQUIRE(marked.size() == mesh.triangles.size(), "marked",
                    "needs one flag per triangle (" + std::to_string(mesh.triangles.size()) +
                        "), got " + std::to_string(marked.size()));
  // Edges to split, each with the midpoint vertex it will get.
  std::map<EdgeKey, int> split;
  for (std::size_t t = 0; t < marked.size(); ++t)
    if (marked[t] != 0) split.emplace(edge_key(mesh.triangles[t][0], mesh.triangles[t][1]), -1);
  // Closure: a triangle with any split edge splits its refinement edge too.
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& t : mesh.triangles) {
      const EdgeKey ref = edge_key(t[0], t[1]);
      if (split.count(ref) != 0) continue;
      if (split.count(edge_key(t[1], t[2])) != 0 || split.count(edge_key(t[2], t[0])) != 0) {
        split.emplace(ref, -1);
        grew = true;
      }
    }
  }
  RefinedTriangleMesh r;
  r.mesh.vertices = mesh.vertices;
  for (auto& [edge, mid] : split) {
    const Point2 &a = mesh.vertices[edge.first], &b = mesh.vertices[edge.second];
    mid = static_cast<int>(r.mesh.vertices.size());
    r.mesh.vertices.push_back({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)});
  }
  const auto midpoint = [&](int a, int b) {
    const auto it = split.find(edge_key(a, b));
    return it == split.end() ? -1 : it->second;
  };
  // Bisect on the refinement edge; a child bisects again where its refinement
  // edge (one of the parent's other edges) is split.
  const auto emit = [&](const std::array<int, 3>& t, int parent, auto&& self) -> void {
    const int m = midpoint(t[0], t[1]);
    if (m < 0) {
      r.mesh.triangles.push_back(t);
      r.mesh.triangle_region.push_back(mesh.triangle_region[parent]);
      r.parent.push_back(parent);
      return;
    }
    self(std::array<int, 3>{t[2], t[0], m}, parent, self);
    self(std::array<int, 3>{t[1], t[2], m}, parent, self);
  };
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    emit(mesh.triangles[t], static_cast<int>(t), emit);
  for (const TaggedEdge& e : mesh.edges) {
    const int m = midpoint(e.a, e.b);
    if (m < 0) {
      r.mesh.edges.push_back(e);
      continue;
    }
    r.mesh.edges.push_back({e.a, m, e.tag, e.boundary});
    r.mesh.edges.push_back({m, e.b, e.tag, e.boundary});
  }
  return r;
}

}  // namespace microcomp::meshes
