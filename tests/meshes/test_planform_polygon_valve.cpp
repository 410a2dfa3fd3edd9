// Valves given as an outline polygon (PolygonValvePlanform): the default tethered
// valve redrawn as its union outline meshes to the same regions, areas and tags as
// the tethered builder; orientation does not matter; holes in arms; local refinement;
// every bad outline names its feature.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/planform.hpp"
#include "planform_test_helpers.hpp"
#include "polygon_valve_outline.hpp"

namespace mm = microcomp::meshes;
namespace vr = mm::valve_regions;
namespace ve = mm::valve_edges;
using microcomp::test::circle_step;
using microcomp::test::contains;
using microcomp::test::has_vertex_at_origin;
using microcomp::test::input_error;
using microcomp::test::longest_edge_at;
using microcomp::test::region_area;
using polygon_valve_test::reversed;
using polygon_valve_test::union_outline;
using std::numbers::pi;

namespace {

constexpr double kR2 = 0.8e-3, kR1 = 0.5e-3, kW = 0.127e-3;

// The default valve: 3 arms of 0.25 mm radial, +90 deg and 1.2 mm, -90 deg and
// 0.25 mm, all 0.127 mm wide, roots at 90, 210, 330 deg.
mm::TetheredValvePlanform default_valve() {
  return mm::TetheredValvePlanform::symmetric(
      kR2, kR1, 3, {{0.25e-3, kW, 0.0}, {1.2e-3, kW, 90.0}, {0.25e-3, kW, -90.0}});
}

// Area-weighted centroid of each region's triangles: the centroid of the region
// itself, whatever the triangulation.
std::map<int, mm::Point2> region_centroid(const mm::TriangleMesh& m) {
  std::map<int, mm::Point2> c;
  std::map<int, double> a;
  for (int t = 0; t < m.triangle_count(); ++t) {
    const auto& v = m.triangles[t];
    const mm::Point2 p = m.vertices[v[0]], q = m.vertices[v[1]], r = m.vertices[v[2]];
    const double at = 0.5 * ((q.x - p.x) * (r.y - p.y) - (r.x - p.x) * (q.y - p.y));
    const int tag = m.triangle_region[t];
    a[tag] += at;
    c[tag].x += at * (p.x + q.x + r.x) / 3.0;
    c[tag].y += at * (p.y + q.y + r.y) / 3.0;
  }
  for (auto& [tag, p] : c) p = {p.x / a.at(tag), p.y / a.at(tag)};
  return c;
}

// Total length of the tagged edges, per (tag, boundary).
std::map<std::pair<int, bool>, double> tagged_length(const mm::TriangleMesh& m) {
  std::map<std::pair<int, bool>, double> len;
  for (const auto& e : m.edges)
    len[{e.tag, e.boundary}] +=
        std::hypot(m.vertices[e.b].x - m.vertices[e.a].x, m.vertices[e.b].y - m.vertices[e.a].y);
  return len;
}

double shoelace(const std::vector<mm::Point2>& r) {
  double a = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k)
    a += r[k].x * r[(k + 1) % r.size()].y - r[(k + 1) % r.size()].x * r[k].y;
  return 0.5 * a;
}

}  // namespace

TEST(PolygonValve, DefaultValveAsOutlineMatchesTheTetheredBuilder) {
  const mm::TetheredValvePlanform tv = default_valve();
  const double h = 50e-6;
  mm::PlanformMeshOptions o;
  o.element_size = h;
  const mm::PolygonValvePlanform pv = union_outline(tv, kW, circle_step(kR2, h));
  pv.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const mm::TriangleMesh pm = mm::mesh_polygon_valve(pv, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const mm::TriangleMesh tm = mm::mesh_tethered_valve(tv, o);
  const mm::MeshQuality pq = mm::mesh_quality(pm), tq = mm::mesh_quality(tm);
  std::printf(
      "outline valve (h = 50 um, %zu outline vertices): %d vertices, %d triangles, min angle "
      "%.2f deg, mesh %.3f s; tethered: %d vertices, %d triangles, min angle %.2f deg\n",
      pv.outline.outer.size(), pq.vertices, pq.triangles, pq.min_angle_degrees, seconds,
      tq.vertices, tq.triangles, tq.min_angle_degrees);
  EXPECT_GE(pq.min_angle_degrees, 20.0 - 1e-9);  // the refinement bound
  EXPECT_LE(pq.max_edge, h * (1 + 1e-9));        // the global size bound
  EXPECT_TRUE(has_vertex_at_origin(pm));         // point loads go there

  // Same regions, same areas: both domains have the same vertices on the rim and the
  // arm outlines (computed independently, equal to round-off), and a mesh covers its
  // domain exactly, so the areas agree to round-off (1e-9), far inside the polygon
  // error of the rim (pi r2^2 step^2 / 6 = 0.065 % of the disc here).
  const auto pa = region_area(pm), ta = region_area(tm);
  ASSERT_EQ(pa.size(), 5u);
  ASSERT_EQ(ta.size(), 5u);
  for (const auto& [tag, area] : ta) {
    ASSERT_EQ(pa.count(tag), 1u) << "region " << tag;
    std::printf("  region %2d: tethered %.6e m^2, outline %.6e m^2 (rel. diff %.1e)\n", tag, area,
                pa.at(tag), pa.at(tag) / area - 1.0);
    EXPECT_NEAR(pa.at(tag) / area, 1.0, 1e-9) << "region " << tag;
  }
  // Same region centroids (to round-off, 1e-9 r2): arm k is the same arm in both.
  const auto pc = region_centroid(pm), tc = region_centroid(tm);
  for (const auto& [tag, c] : tc) {
    EXPECT_NEAR(pc.at(tag).x, c.x, 1e-9 * kR2) << "region " << tag;
    EXPECT_NEAR(pc.at(tag).y, c.y, 1e-9 * kR2) << "region " << tag;
  }
  // The outline's own area is the mesh area (the mesh covers the outline exactly).
  EXPECT_NEAR(pq.area / shoelace(pv.outline.outer), 1.0, 1e-12);  // round-off of the sums
  // Same tagged lengths: anchors (one cap of width w each, straight), arm sides, rim
  // (free rim on the boundary, root arcs interior), hole circle.
  const auto pl = tagged_length(pm), tl = tagged_length(tm);
  ASSERT_EQ(pl.size(), tl.size());
  for (const auto& [key, len] : tl) {
    ASSERT_EQ(pl.count(key), 1u) << "tag " << key.first << " boundary " << key.second;
    EXPECT_NEAR(pl.at(key) / len, 1.0, 1e-9) << "tag " << key.first;  // round-off
  }
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(pl.at({ve::anchor_base + k, true}), kW, 1e-12 * kW);  // a straight cap

  // The automatic size: the refinement bound and the arm-width size rule (its meshing
  // time is printed; bench_meshes times the tethered builder).
  const auto t1 = std::chrono::steady_clock::now();
  const mm::TriangleMesh automatic = mm::mesh_polygon_valve(pv);
  const double auto_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const mm::MeshQuality aq = mm::mesh_quality(automatic);
  std::printf("automatic size: %d triangles, min angle %.2f deg, max edge %.1f um, %.3f s\n",
              aq.triangles, aq.min_angle_degrees, aq.max_edge * 1e6, auto_seconds);
  EXPECT_GE(aq.min_angle_degrees, 20.0 - 1e-9);  // the refinement bound
  // Automatic size min(w_est / 2.5, r2 / 8), w_est = min(root chord, 2 A / P) <= w.
  EXPECT_LE(aq.max_edge, kW / 2.5 * (1 + 1e-9));
}

TEST(PolygonValve, ClockwiseOutlineGivesTheSameMesh) {
  const double h = 80e-6;
  mm::PlanformMeshOptions o;
  o.element_size = h;
  const mm::PolygonValvePlanform ccw = union_outline(default_valve(), kW, circle_step(kR2, h));
  const mm::PolygonValvePlanform cw = reversed(ccw);
  ASSERT_LT(shoelace(cw.outline.outer), 0.0);
  const auto a = region_area(mm::mesh_polygon_valve(ccw, o));
  const auto b = region_area(mm::mesh_polygon_valve(cw, o));
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [tag, area] : a) EXPECT_NEAR(b.at(tag) / area, 1.0, 1e-12);  // round-off
  // The anchors still name the arm ends: arm k's anchor is one cap of width w.
  const auto len = tagged_length(mm::mesh_polygon_valve(cw, o));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(len.at({ve::anchor_base + k, true}), kW, 1e-12 * kW);
}

// The arm chains read back off the union outline are the tethered arms: every
// segment's length, width and turn and every root angle, in either ring orientation
// (exact geometry: round-off of the line intersections), and within the rounding of
// a CAD export (0.1 um grid: a length or width moves by about the grid, a turn by
// grid / segment length).
TEST(PolygonValve, ArmChainsOfTheOutlineAreTheTetheredArms) {
  const mm::TetheredValvePlanform tv = default_valve();
  const mm::PolygonValvePlanform exact = union_outline(tv, kW, circle_step(kR2, 80e-6));
  mm::PolygonValvePlanform cad = exact;
  const double grid = 1e-7;
  for (mm::Point2& p : cad.outline.outer)
    p = {std::round(p.x / grid) * grid, std::round(p.y / grid) * grid};
  struct Case {
    const char* name;
    mm::PolygonValvePlanform valve;
    double length_tol, angle_tol_degrees;
  };
  for (const Case& c :
       {Case{"exact", exact, 1e-15, 1e-9}, Case{"clockwise", reversed(exact), 1e-15, 1e-9},
        Case{"CAD grid", cad, 2 * grid, 2 * grid / 0.25e-3 * 180 / pi}}) {
    SCOPED_TRACE(c.name);
    const auto chains = mm::outline_arm_chains(c.valve);
    ASSERT_TRUE(chains.has_value());
    ASSERT_EQ(chains->size(), tv.arms.size());
    for (std::size_t k = 0; k < tv.arms.size(); ++k) {
      const mm::TetherArm &a = (*chains)[k], &b = tv.arms[k];
      EXPECT_NEAR(std::remainder(a.root_angle_degrees - b.root_angle_degrees, 360.0), 0.0,
                  c.angle_tol_degrees);
      ASSERT_EQ(a.segments.size(), b.segments.size());
      for (std::size_t i = 0; i < b.segments.size(); ++i) {
        EXPECT_NEAR(a.segments[i].length, b.segments[i].length, c.length_tol + 1e-12 * kR2);
        EXPECT_NEAR(a.segments[i].width, b.segments[i].width, c.length_tol + 1e-12 * kR2);
        EXPECT_NEAR(a.segments[i].turn_degrees, b.segments[i].turn_degrees, c.angle_tol_degrees);
      }
    }
  }
}

// An arm that is not a chain of constant-width beams gives no chains: a tapered end
// (one anchor corner moved out by 5 um: 0.02 rad on the 0.25 mm leg), or a hole in
// an arm (ArmsAreNumberedByRootAngleAndHoleInAnArm).
TEST(PolygonValve, ATaperedArmIsNoBeamChain) {
  mm::PolygonValvePlanform tapered = union_outline(default_valve(), kW, circle_step(kR2, 80e-6));
  const int corner = tapered.anchored_edges.front();
  mm::Point2& p = tapered.outline.outer[corner];
  const double r = std::hypot(p.x, p.y);
  p = {p.x * (1 + 5e-6 / r), p.y * (1 + 5e-6 / r)};
  ASSERT_NO_THROW(tapered.validate());
  EXPECT_FALSE(mm::outline_arm_chains(tapered).has_value());
}

TEST(PolygonValve, CadRoundedOutlineStillFindsTheRim) {
  // A CAD export with 4 decimals in mm: every coordinate rounded to 0.1 um, so the rim
  // vertices sit up to 0.07 um (9e-5 r2) off the circle, inside the 1e-4 r2 tolerance.
  const double h = 80e-6, grid = 1e-7;
  mm::PlanformMeshOptions o;
  o.element_size = h;
  const mm::PolygonValvePlanform exact = union_outline(default_valve(), kW, circle_step(kR2, h));
  mm::PolygonValvePlanform cad = exact;
  for (mm::Point2& p : cad.outline.outer)
    p = {std::round(p.x / grid) * grid, std::round(p.y / grid) * grid};
  const mm::TriangleMesh a = mm::mesh_polygon_valve(exact, o), b = mm::mesh_polygon_valve(cad, o);
  const auto aa = region_area(a), ba = region_area(b);
  ASSERT_EQ(ba.size(), 5u);
  // Moving every vertex by at most grid / sqrt(2) changes an area by at most that times
  // the perimeter of its boundary (outline ~ 12 mm: ~6e-10 m^2, 2e-4 of the plate).
  double perimeter = 0.0;
  const auto& r = exact.outline.outer;
  for (std::size_t k = 0; k < r.size(); ++k)
    perimeter += std::hypot(r[(k + 1) % r.size()].x - r[k].x, r[(k + 1) % r.size()].y - r[k].y);
  const double bound = perimeter * grid / std::sqrt(2.0);
  double total_a = 0.0, total_b = 0.0;
  for (const auto& [tag, area] : aa) total_a += area, total_b += ba.at(tag);
  EXPECT_LE(std::abs(total_b - total_a), bound);
  EXPECT_NEAR(ba.at(vr::seat_land), aa.at(vr::seat_land), 2 * pi * kR2 * grid);  // rim moved
  const auto len = tagged_length(b);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(len.at({ve::anchor_base + k, true}), kW, 2 * grid);  // both corners moved
}

TEST(PolygonValve, ArmsAreNumberedByRootAngleAndHoleInAnArm) {
  // Four straight radial arms (0.5 mm x 0.2 mm) at 45, 135, 225, 315 deg, drawn by
  // hand in the order 135, 225, 315, 45 deg, with a coarse 10 deg rim and a
  // rectangular 0.2 x 0.08 mm hole in the 45 deg arm.
  const double w = 0.2e-3, L = 0.5e-3, hw = 0.5 * w, rc = std::sqrt(kR2 * kR2 - hw * hw);
  mm::PolygonValvePlanform v;
  v.plate_radius = kR2;
  v.seat_hole_radius = kR1;
  std::vector<mm::Point2>& ring = v.outline.outer;
  const std::vector<double> roots{135.0, 225.0, 315.0, 45.0};
  const double gap_step = 10.0 * pi / 180.0;
  for (std::size_t k = 0; k < roots.size(); ++k) {
    const double phi = roots[k] * pi / 180.0;
    const mm::Point2 u{std::cos(phi), std::sin(phi)}, n{-u.y, u.x};
    auto at = [&](double r, double s) { return mm::Point2{r * u.x + s * n.x, r * u.y + s * n.y}; };
    ring.push_back(at(rc, -hw));
    ring.push_back(at(kR2 + L, -hw));
    v.anchored_edges.push_back(static_cast<int>(ring.size()) - 1);
    ring.push_back(at(kR2 + L, hw));
    ring.push_back(at(rc, hw));
    // Rim from this arm's left root to the next arm's right root, 90 deg further.
    const double a0 = phi + std::asin(hw / kR2), gap = pi / 2 - 2 * std::asin(hw / kR2);
    const int pieces = static_cast<int>(std::ceil(gap / gap_step));
    for (int i = 1; i < pieces; ++i)
      ring.push_back(
          {kR2 * std::cos(a0 + gap * i / pieces), kR2 * std::sin(a0 + gap * i / pieces)});
  }
  const double c = std::sqrt(0.5);  // 45 deg
  auto rot45 = [&](double r, double s) { return mm::Point2{c * (r - s), c * (r + s)}; };
  v.outline.holes = {{rot45(1.0e-3, -0.04e-3), rot45(1.2e-3, -0.04e-3), rot45(1.2e-3, 0.04e-3),
                      rot45(1.0e-3, 0.04e-3)}};
  // Without the hole every arm is one radial beam from the rim: L long, w wide, no turn,
  // rooted at its ray; with it the 45 deg arm is no beam chain.
  const mm::PolygonValvePlanform solid_arms = [v]() mutable {
    v.outline.holes.clear();
    return v;
  }();
  const auto chains = mm::outline_arm_chains(solid_arms);
  ASSERT_TRUE(chains.has_value());
  ASSERT_EQ(chains->size(), 4u);
  for (int k = 0; k < 4; ++k) {  // exact geometry: round-off of the line intersections
    const mm::TetherArm& a = (*chains)[k];
    EXPECT_NEAR(std::remainder(a.root_angle_degrees - (45.0 + 90.0 * k), 360.0), 0.0, 1e-9);
    ASSERT_EQ(a.segments.size(), 1u);
    EXPECT_NEAR(a.segments[0].length, L, 1e-12 * kR2);
    EXPECT_NEAR(a.segments[0].width, w, 1e-12 * kR2);
    EXPECT_NEAR(a.segments[0].turn_degrees, 0.0, 1e-9);
  }
  EXPECT_FALSE(mm::outline_arm_chains(v).has_value());
  mm::PlanformMeshOptions o;
  o.element_size = 40e-6;
  const mm::TriangleMesh m = mm::mesh_polygon_valve(v, o);
  const auto area = region_area(m);
  ASSERT_EQ(area.size(), 6u);
  // Arm k at root angle 45 + 90 k deg (numbered by angle, not by drawing order). Its
  // outline beyond the root chord r = rc is a w x (r2 + L - rc) strip; the region
  // ends at the root arc's chords, which bulge out of the root chord towards the rim,
  // so it is smaller by more than 0 and less than the circular segment of the root.
  const double theta = 2 * std::asin(hw / kR2);
  const double segment = 0.5 * kR2 * kR2 * (theta - std::sin(theta));
  const double hole = 0.2e-3 * 0.08e-3;
  for (int k = 0; k < 4; ++k) {
    const double strip = w * (kR2 + L - rc) - (k == 0 ? hole : 0.0);
    const double deficit = strip - area.at(vr::arm_base + k);
    EXPECT_GT(deficit, 0.0) << "arm " << k;
    EXPECT_LT(deficit, segment) << "arm " << k;
  }
  // Region arm_base + k is the arm at 45 + 90 k deg: each arm (with the hole on its
  // axis) is symmetric about its ray, so its centroid lies on it (round-off).
  const auto centroid = region_centroid(m);
  for (int k = 0; k < 4; ++k) {
    const mm::Point2 g = centroid.at(vr::arm_base + k);
    EXPECT_NEAR(std::atan2(g.y, g.x), std::remainder((45.0 + 90.0 * k) * pi / 180.0, 2 * pi), 1e-9)
        << "arm " << k;
  }
  // Total: the outline polygon minus the hole, exactly (the mesh covers the domain).
  EXPECT_NEAR(mm::mesh_quality(m).area / (shoelace(ring) - hole), 1.0, 1e-12);  // round-off
  // The hole's edges are free arm edges: arm_side boundary length = 4 arms x 2 sides
  // x L' (side from rc to r2 + L) + the hole perimeter.
  const auto len = tagged_length(m);
  EXPECT_NEAR(len.at({ve::arm_side, true}), 8 * (kR2 + L - rc) + 2 * (0.2e-3 + 0.08e-3),
              1e-12);  // round-off of the sums (m)
  // Anchor k is the cap of the arm at 45 + 90 k deg: all its vertices lie on the
  // line r . u_k = r2 + L (round-off of the rotated coordinates, 1e-12 relative).
  for (int k = 0; k < 4; ++k) {
    const double phi = (45.0 + 90.0 * k) * pi / 180.0;
    int count = 0;
    for (const auto& e : m.edges) {
      if (e.tag != ve::anchor_base + k) continue;
      ++count;
      for (int vtx : {e.a, e.b})
        EXPECT_NEAR(m.vertices[vtx].x * std::cos(phi) + m.vertices[vtx].y * std::sin(phi), kR2 + L,
                    1e-12 * (kR2 + L))
            << "anchor " << k;
    }
    EXPECT_GT(count, 0) << "anchor " << k;
  }
}

TEST(PolygonValve, RefinesAtAnchorsAndRoots) {
  const double h = 50e-6;
  mm::PlanformMeshOptions o;
  o.element_size = h;
  o.refine_fraction = 0.2;
  const mm::PolygonValvePlanform v = union_outline(default_valve(), kW, circle_step(kR2, h));
  const mm::TriangleMesh fine = mm::mesh_polygon_valve(v, o);
  o.refine_fraction = 1.0;  // no local refinement
  const mm::TriangleMesh plain = mm::mesh_polygon_valve(v, o);
  // Arm 0 (root 90 deg): anchor corners and the right root crossing.
  const auto& r = v.outline.outer;
  const int e = v.anchored_edges[0];
  for (const mm::Point2& c : {r[e], r[e + 1], r[0]}) {
    // Size bound 0.2 h + 0.3 * (centroid distance <= 2/3 edge): edges <= 0.25 h;
    // without refinement they reach the global bound.
    const double refined = longest_edge_at(fine, c), unrefined = longest_edge_at(plain, c);
    EXPECT_LE(refined, 0.25 * h) << c.x << ", " << c.y;
    EXPECT_GT(unrefined, 1.5 * refined) << c.x << ", " << c.y;
  }
}

TEST(PolygonValve, BadOutlinesNameTheFeature) {
  const std::string f = "valves[0].planform";
  const mm::PolygonValvePlanform good = union_outline(default_valve(), kW, circle_step(kR2, 50e-6));
  const int n = static_cast<int>(good.outline.outer.size());
  auto expect = [&](const mm::PolygonValvePlanform& v, const std::string& field,
                    const std::string& text) {
    const auto e = input_error([&] { v.validate(f); });
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_TRUE(contains(e.message(), text)) << e.what();
  };
  // Outline layout (arm 0): vertex 0 right root, 1..3 right side, 3 -> 4 the anchor
  // cap (anchored edge 3), 4..7 left side back to the left root 7, then rim vertices.
  ASSERT_EQ(good.anchored_edges[0], 3);
  {
    auto v = good;
    v.anchored_edges[1] = n + 5;
    expect(v, f + ".anchored_edges[1]",
           "edge " + std::to_string(n + 5) + " out of range [0, " + std::to_string(n) + ")");
  }
  {
    auto v = good;
    v.anchored_edges.push_back(3);
    expect(v, f + ".anchored_edges[3]", "repeats anchored_edges[0]");
  }
  {
    // Rim vertex 9 pulled in to 0.7 mm: edge 8 (vertex 8 on the rim -> 9) cuts into the disc.
    auto v = good;
    v.outline.outer[9].x *= 0.7 / 0.8;
    v.outline.outer[9].y *= 0.7 / 0.8;
    expect(v, f + ".outline", "cuts into the plate disc at edge 8");
  }
  {
    // A rim vertex dropped: the chord between its neighbours is inside r2 but still
    // short, which is a coarser rim, not an error; dropping the whole free rim between
    // arms 0 and 1 leaves a 110 deg chord that cuts the disc.
    auto v = good;
    const int first_rim = 8, next_arm = v.anchored_edges[1] - 3;
    v.outline.outer.erase(v.outline.outer.begin() + first_rim, v.outline.outer.begin() + next_arm);
    for (std::size_t i = 1; i < v.anchored_edges.size(); ++i)
      v.anchored_edges[i] -= next_arm - first_rim;
    expect(v, f + ".outline", "cuts into the plate disc at edge 7");
  }
  {
    auto v = good;
    v.anchored_edges.erase(v.anchored_edges.begin() + 1);
    expect(v, f + ".anchored_edges", "arm 1 (outline edges ");
    expect(v, f + ".anchored_edges", "has no anchored edge");
  }
  {
    auto v = good;
    v.anchored_edges[0] = 10;  // a rim chord
    expect(v, f + ".anchored_edges[0]", "edge 10 lies on the plate rim");
  }
  {
    // Swapping the two anchor corners makes the cap cross the sides: edges 2 and 4 cross.
    auto v = good;
    std::swap(v.outline.outer[3], v.outline.outer[4]);
    expect(v, f + ".outline.outer", "self-intersects at edges");
  }
  {
    auto v = good;
    v.outline.holes = {{{-0.1e-3, -0.1e-3}, {0.1e-3, -0.1e-3}, {0.1e-3, 0.1e-3}}};
    expect(v, f + ".outline.holes[0]", "holes are supported in the arms only");
  }
  {
    auto v = good;
    v.seat_hole_radius = kR2;
    expect(v, f + ".seat_hole_radius", "must be < the plate radius");
    v.plate_radius = 0.0;
    expect(v, f + ".plate_radius", "must be > 0 m");
  }
  {
    // The plate radius larger than the drawn disc: every rim vertex lies inside r2.
    auto v = good;
    v.plate_radius = 0.85e-3;
    expect(v, f + ".outline", "cuts into the plate disc at edge");
  }
  {
    // The plate radius smaller than the drawn disc: no edge follows the rim.
    auto v = good;
    v.plate_radius = 0.75e-3;
    expect(v, f + ".outline", "no edge follows the plate rim");
  }
  // The domain and mesh builders validate too, under the caller's prefix.
  auto v = good;
  v.anchored_edges.clear();
  EXPECT_EQ(input_error([&] { mm::polygon_valve_domain(v, 1e-5, f); }).field(),
            f + ".anchored_edges");
  EXPECT_EQ(input_error([&] { mm::mesh_polygon_valve(v, {}, f); }).field(), f + ".anchored_edges");
  EXPECT_EQ(input_error([&] { mm::polygon_valve_domain(good, 0.0, f); }).field(),
            "mesh.boundary_size");
}
