// CGAL constrained Delaunay mesher: exact area and tagged boundary lengths of a
// polygon with a hole and two regions, the angle and size bounds, local
// refinement, P2 node counts (Euler), VTU output and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"
#include "microcomp/meshes/vtu.hpp"

namespace mm = microcomp::meshes;

namespace {

// Unit square [0,2]x[0,1] split by the interface x = 1 (tag 9) into regions 1 and 2,
// with a square hole [1.4,1.6]x[0.4,0.6] (tag 7) in region 2. Outer tags: bottom 1,
// right 2, top 3, left 4.
mm::PlanarDomain two_region_domain() {
  mm::PlanarDomain d;
  const int p0 = d.add_point({0, 0}), p1 = d.add_point({1, 0}), p2 = d.add_point({2, 0});
  const int p3 = d.add_point({2, 1}), p4 = d.add_point({1, 1}), p5 = d.add_point({0, 1});
  d.segments = {{p0, p1, 1}, {p1, p2, 1}, {p2, p3, 2}, {p3, p4, 3},
                {p4, p5, 3}, {p5, p0, 4}, {p1, p4, 9}};
  const mm::Point2 hole[] = {{1.4, 0.4}, {1.6, 0.4}, {1.6, 0.6}, {1.4, 0.6}};
  const int tags[] = {7, 7, 7, 7};
  d.add_polygon(hole, tags);
  d.regions = {{{0.5, 0.5}, 1}, {{1.2, 0.5}, 2}};
  return d;
}

std::map<int, double> tagged_length(const mm::TriangleMesh& m, bool boundary_only) {
  std::map<int, double> len;
  for (const auto& e : m.edges) {
    if (boundary_only && !e.boundary) continue;
    len[e.tag] +=
        std::hypot(m.vertices[e.b].x - m.vertices[e.a].x, m.vertices[e.b].y - m.vertices[e.a].y);
  }
  return len;
}

}  // namespace

TEST(TriangleMesh, PolygonWithHoleAndRegionsKeepsAreaTagsAndBounds) {
  mm::MeshSizeCriteria c;
  c.max_size = 0.1;
  const mm::TriangleMesh m = mm::triangulate(two_region_domain(), c);
  const mm::MeshQuality q = mm::mesh_quality(m);
  // Straight boundaries are preserved exactly: the area is exact to round-off.
  EXPECT_NEAR(q.area, 2.0 - 0.04, 1e-12);
  EXPECT_GE(q.min_angle_degrees, 20.0 - 1e-9);  // the refinement bound
  EXPECT_LE(q.max_edge, 0.1 * (1 + 1e-12));     // the size bound on the longest edge
  // at least half the area over the equilateral triangle of the size bound
  EXPECT_GT(q.triangles, 2.0 * 1.96 / (0.1 * 0.1 * std::sqrt(3.0) / 4.0) / 2.0 / 2.0);

  // Tagged edge chains cover their segments exactly.
  const auto len = tagged_length(m, false);
  EXPECT_NEAR(len.at(1), 2.0, 1e-12);
  EXPECT_NEAR(len.at(2), 1.0, 1e-12);
  EXPECT_NEAR(len.at(3), 2.0, 1e-12);
  EXPECT_NEAR(len.at(4), 1.0, 1e-12);
  EXPECT_NEAR(len.at(7), 0.8, 1e-12);
  EXPECT_NEAR(len.at(9), 1.0, 1e-12);
  EXPECT_EQ(tagged_length(m, true).count(9), 0u);  // the interface is not a boundary

  // Regions: area by tag; boundary edges have the domain on their left.
  double a1 = 0, a2 = 0;
  for (int t = 0; t < m.triangle_count(); ++t) {
    const auto& v = m.triangles[t];
    const auto p0 = m.vertices[v[0]], p1 = m.vertices[v[1]], p2 = m.vertices[v[2]];
    const double a = 0.5 * ((p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y));
    ASSERT_GT(a, 0.0);  // counter-clockwise
    (m.triangle_region[t] == 1 ? a1 : a2) += a;
  }
  EXPECT_NEAR(a1, 1.0, 1e-12);
  EXPECT_NEAR(a2, 0.96, 1e-12);
  for (const auto& e : m.edges) {
    if (!e.boundary || e.tag != 1) continue;
    EXPECT_GT(m.vertices[e.b].x, m.vertices[e.a].x);  // bottom edge runs +x with the domain above
  }
}

TEST(TriangleMesh, SizeFieldAndPointRefinementGradeTheMesh) {
  mm::PlanarDomain d;
  const mm::Point2 sq[] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const int tags[] = {1, 1, 1, 1};
  d.add_polygon(sq, tags);
  d.regions = {{{0.5, 0.5}, 0}};
  mm::MeshSizeCriteria c;
  c.size_field = [](mm::Point2 p) { return 0.02 + 0.2 * p.x; };
  c.refine_near = {{{1.0, 1.0}, 0.005, 0.3}};
  const mm::TriangleMesh m = mm::triangulate(d, c);
  // Every triangle respects the local bound at its centroid (that is the criterion).
  for (const auto& t : m.triangles) {
    const auto a = m.vertices[t[0]], b = m.vertices[t[1]], cc = m.vertices[t[2]];
    const double cx = (a.x + b.x + cc.x) / 3, cy = (a.y + b.y + cc.y) / 3;
    const double bound = std::min(0.02 + 0.2 * cx, 0.005 + 0.3 * std::hypot(cx - 1, cy - 1));
    const double lmax =
        std::max({std::hypot(a.x - b.x, a.y - b.y), std::hypot(b.x - cc.x, b.y - cc.y),
                  std::hypot(cc.x - a.x, cc.y - a.y)});
    EXPECT_LE(lmax, bound * (1 + 1e-9));
  }
  EXPECT_GE(mm::mesh_quality(m).min_angle_degrees, 20.0 - 1e-9);
}

TEST(TriangleMesh, QuadraticMeshHasOneNodePerEdgeAndVtuIsWritten) {
  mm::MeshSizeCriteria c;
  c.max_size = 0.2;
  const mm::TriangleMesh m = mm::triangulate(two_region_domain(), c);
  const mm::QuadraticTriangleMesh q = mm::make_quadratic(m);
  std::set<std::pair<int, int>> edges;
  for (const auto& t : m.triangles)
    for (int i = 0; i < 3; ++i)
      edges.insert({std::min(t[i], t[(i + 1) % 3]), std::max(t[i], t[(i + 1) % 3])});
  EXPECT_EQ(q.node_count(), m.vertex_count() + static_cast<int>(edges.size()));
  // Euler for a planar domain with one hole: V - E + F = 1 - 1 (F counts triangles).
  EXPECT_EQ(m.vertex_count() - static_cast<int>(edges.size()) + m.triangle_count(), 0);
  for (const auto& t : q.triangles) {  // midside nodes sit at the edge midpoints
    EXPECT_NEAR(q.nodes[t[3]].x, 0.5 * (q.nodes[t[0]].x + q.nodes[t[1]].x), 1e-15);
    EXPECT_NEAR(q.nodes[t[4]].y, 0.5 * (q.nodes[t[1]].y + q.nodes[t[2]].y), 1e-15);
  }
  std::vector<double> xs;
  for (const auto& p : q.nodes) xs.push_back(p.x);
  const mm::VtuField fields[] = {{"x_m", 1, xs}};
  std::ostringstream ss;
  mm::write_vtu(ss, q, fields);
  EXPECT_NE(ss.str().find("NumberOfCells=\"" + std::to_string(q.triangle_count()) + "\""),
            std::string::npos);
  EXPECT_TRUE(ss.str().ends_with("</VTKFile>\n"));
  const mm::VtuField bad[] = {{"x_m", 1, {1.0, 2.0}}};
  std::ostringstream rejected;
  EXPECT_THROW(mm::write_vtu(rejected, q, bad), microcomp::InputError);
  EXPECT_TRUE(rejected.str().empty()) << "a field of the wrong size is caught before any output";
}

TEST(TriangleMesh, BadInputThrowsInputError) {
  mm::PlanarDomain d = two_region_domain();
  mm::MeshSizeCriteria c;
  c.min_angle_degrees = 30.0;  // beyond what Delaunay refinement guarantees
  EXPECT_THROW(mm::triangulate(d, c), microcomp::InputError);
  c = {};
  d.regions.clear();
  EXPECT_THROW(mm::triangulate(d, c), microcomp::InputError);
  d = two_region_domain();
  d.segments.push_back({0, 99, 1});
  EXPECT_THROW(mm::triangulate(d, c), microcomp::InputError);
  d = two_region_domain();
  d.regions.push_back({{5.0, 5.0}, 3});
  EXPECT_THROW(mm::triangulate(d, c), microcomp::InputError);
}

namespace {

/// Every edge of a conforming mesh is shared by two triangles, or by one on the
/// boundary; a hanging node would leave an edge with one triangle inside.
std::map<std::pair<int, int>, int> edge_use(const mm::TriangleMesh& m) {
  std::map<std::pair<int, int>, int> use;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  return use;
}

double signed_area(const mm::TriangleMesh& m, const std::array<int, 3>& t) {
  const mm::Point2 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
  return 0.5 * ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
}

/// The refined mesh tiles its parents: every child is counter-clockwise, lies in
/// its parent, and the children of a parent add up to its area.
void expect_nested(const mm::TriangleMesh& coarse, const mm::RefinedTriangleMesh& r) {
  std::vector<double> area(coarse.triangles.size(), 0.0);
  ASSERT_EQ(r.parent.size(), r.mesh.triangles.size());
  for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
    const auto& child = r.mesh.triangles[t];
    const double a = signed_area(r.mesh, child);
    EXPECT_GT(a, 0.0);
    area[r.parent[t]] += a;
    const auto& p = coarse.triangles[r.parent[t]];
    const double parent_area = signed_area(coarse, p);
    for (int v : child) {  // area coordinates of each child vertex in the parent
      const mm::Point2 q = r.mesh.vertices[v];
      for (int k = 0; k < 3; ++k) {
        const mm::Point2 &b = coarse.vertices[p[(k + 1) % 3]], &c = coarse.vertices[p[(k + 2) % 3]];
        const double sub = 0.5 * ((c.x - b.x) * (q.y - b.y) - (q.x - b.x) * (c.y - b.y));
        EXPECT_GE(sub / parent_area, -1e-12);  // round-off for a vertex on a parent edge
      }
    }
    EXPECT_EQ(r.mesh.triangle_region[t], coarse.triangle_region[r.parent[t]]);
  }
  for (std::size_t t = 0; t < coarse.triangles.size(); ++t)
    EXPECT_NEAR(area[t], signed_area(coarse, coarse.triangles[t]),
                1e-12 * signed_area(coarse, coarse.triangles[t]));
}

void expect_conforming(const mm::TriangleMesh& m) {
  int boundary = 0;
  for (const auto& [edge, n] : edge_use(m)) {
    EXPECT_LE(n, 2);
    if (n == 1) ++boundary;
  }
  int tagged_boundary = 0;
  for (const auto& e : m.edges) tagged_boundary += e.boundary ? 1 : 0;
  // every boundary edge lies on a tagged input segment: no hanging nodes inside
  EXPECT_EQ(boundary, tagged_boundary);
}

double min_angle(const mm::TriangleMesh& m) { return mm::mesh_quality(m).min_angle_degrees; }

}  // namespace

TEST(TriangleMesh, UniformRefinementIsNestedConformingAndKeepsTags) {
  mm::MeshSizeCriteria c;
  c.max_size = 0.3;
  const mm::TriangleMesh coarse = mm::triangulate(two_region_domain(), c);
  const mm::RefinedTriangleMesh r = mm::refine_uniformly(coarse);
  EXPECT_EQ(r.mesh.triangle_count(), 4 * coarse.triangle_count());
  expect_nested(coarse, r);
  expect_conforming(r.mesh);
  // The refined vertices are the quadratic mesh's nodes, in its numbering.
  const mm::QuadraticTriangleMesh q = mm::make_quadratic(coarse);
  ASSERT_EQ(r.mesh.vertex_count(), q.node_count());
  for (int i = 0; i < q.node_count(); ++i) {
    EXPECT_EQ(r.mesh.vertices[i].x, q.nodes[i].x);
    EXPECT_EQ(r.mesh.vertices[i].y, q.nodes[i].y);
  }
  // Tagged lengths are kept; the four children are similar to the parent.
  const auto before = tagged_length(coarse, false), after = tagged_length(r.mesh, false);
  for (const auto& [tag, len] : before) EXPECT_NEAR(after.at(tag), len, 1e-12 * len);
  EXPECT_NEAR(min_angle(r.mesh), min_angle(coarse), 1e-9);  // similar: round-off in degrees
}

TEST(TriangleMesh, BisectionRefinesLocallyConformingAndWithBoundedAngles) {
  mm::MeshSizeCriteria c;
  c.max_size = 0.3;
  mm::TriangleMesh m = mm::triangulate(two_region_domain(), c);
  mm::label_longest_edges(m);
  for (const auto& t : m.triangles) {  // v0-v1 is the longest edge
    const auto len = [&](int a, int b) {
      return std::hypot(m.vertices[a].x - m.vertices[b].x, m.vertices[a].y - m.vertices[b].y);
    };
    EXPECT_GE(len(t[0], t[1]), len(t[1], t[2]));
    EXPECT_GE(len(t[0], t[1]), len(t[2], t[0]));
    EXPECT_GT(signed_area(m, t), 0.0);
  }
  const auto lengths = tagged_length(m, false);
  // Refine the triangles touching the corner (1, 0) twelve times.
  double min_after_four = 180.0;
  const int first = m.triangle_count();
  for (int round = 1; round <= 12; ++round) {
    std::vector<char> marked(m.triangles.size(), 0);
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      for (int v : m.triangles[t])
        if (std::hypot(m.vertices[v].x - 1.0, m.vertices[v].y) < 1e-12) marked[t] = 1;
    const mm::RefinedTriangleMesh r = mm::refine_locally(m, marked);
    expect_nested(m, r);
    expect_conforming(r.mesh);
    m = r.mesh;
    if (round == 4) min_after_four = min_angle(m);
  }
  // Local: twelve halvings of the corner's neighbourhood add a few hundred
  // triangles, not the 4^6 x a uniform refinement would.
  EXPECT_LT(m.triangle_count(), first + 1000);
  for (const auto& [tag, len] : lengths)
    EXPECT_NEAR(tagged_length(m, false).at(tag), len, 1e-12 * len);
  // Newest-vertex bisection makes at most four similarity classes of each first
  // triangle, all within the first generations: later rounds add no new angle.
  EXPECT_GE(min_angle(m), min_after_four - 1e-9);
  EXPECT_THROW(mm::refine_locally(m, std::vector<char>(3, 1)), microcomp::InputError);
}
