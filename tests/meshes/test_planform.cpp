// Planform builders: the tethered valve (areas against the analytic disc + arm
// areas, anchor lengths, regions, centre vertex, determinism), concentric discs
// (diaphragm radii), polygons with holes, sub-mesh extraction (seat land), and
// every bad-geometry case naming its feature.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/planform.hpp"
#include "planform_test_helpers.hpp"

namespace mm = microcomp::meshes;
namespace vr = mm::valve_regions;
namespace ve = mm::valve_edges;
using microcomp::test::circle_step;
using microcomp::test::contains;
using microcomp::test::has_vertex_at_origin;
using microcomp::test::input_error;
using microcomp::test::longest_edge_at;
using microcomp::test::region_area;
using std::numbers::pi;

namespace {

constexpr double kR2 = 0.8e-3, kR1 = 0.5e-3, kW = 0.1e-3;

// The default-like valve: 3 arms of 0.25 mm radial, +90 deg and 1.2 mm, -90 deg
// and 0.25 mm, all 0.1 mm wide.
std::vector<mm::BeamSegment> default_segments() {
  return {{0.25e-3, kW, 0.0}, {1.2e-3, kW, 90.0}, {0.25e-3, kW, -90.0}};
}
mm::TetheredValvePlanform default_valve() {
  return mm::TetheredValvePlanform::symmetric(kR2, kR1, 3, default_segments());
}

// Largest area deficit of a circle of radius r polygonised with chords of at
// most `step` radians: sum (r^2/2)(theta - sin theta) <= (r^2/2)(step^2/6) * 2 pi.
double polygon_deficit_bound(double r, double step) { return pi * r * r * step * step / 6.0; }

double edge_length(const mm::TriangleMesh& m, const mm::TaggedEdge& e) {
  return std::hypot(m.vertices[e.b].x - m.vertices[e.a].x, m.vertices[e.b].y - m.vertices[e.a].y);
}

std::map<int, double> tagged_length(const mm::TriangleMesh& m, int boundary /* -1 any */) {
  std::map<int, double> len;
  for (const auto& e : m.edges)
    if (boundary < 0 || e.boundary == (boundary == 1)) len[e.tag] += edge_length(m, e);
  return len;
}

// Area of one default arm outside the true rim: w * (centreline length) for a
// miter-joined strip of constant width, plus the sliver between the flat root
// end (at radius r2) and the rim arc the side lines are extended to:
// int_{-h}^{h} (r2 - sqrt(r2^2 - y^2)) dy, h = w/2.
double default_arm_area() {
  const double h = 0.5 * kW;
  const double sliver =
      2 * h * kR2 - (h * std::sqrt(kR2 * kR2 - h * h) + kR2 * kR2 * std::asin(h / kR2));
  return kW * (0.25e-3 + 1.2e-3 + 0.25e-3) + sliver;
}

}  // namespace

TEST(TetheredValve, CenterlineFollowsTurns) {
  const auto v = default_valve();
  const auto c = mm::arm_centerline(v, 0);  // root at 90 deg
  ASSERT_EQ(c.size(), 4u);
  // Hand-computed: out along +y, then heading 180 deg, then back to +y. Round-off only.
  const double tol = 1e-15;
  EXPECT_NEAR(c[0].x, 0.0, tol);
  EXPECT_NEAR(c[0].y, 0.8e-3, tol);
  EXPECT_NEAR(c[1].y, 1.05e-3, tol);
  EXPECT_NEAR(c[2].x, -1.2e-3, tol);
  EXPECT_NEAR(c[2].y, 1.05e-3, tol);
  EXPECT_NEAR(c[3].x, -1.2e-3, tol);
  EXPECT_NEAR(c[3].y, 1.3e-3, tol);
  // Arm 1 is arm 0 rotated by 120 deg.
  const auto c1 = mm::arm_centerline(v, 1);
  const double a = 2 * pi / 3;
  EXPECT_NEAR(c1[3].x, std::cos(a) * c[3].x - std::sin(a) * c[3].y, tol);
  EXPECT_NEAR(c1[3].y, std::sin(a) * c[3].x + std::cos(a) * c[3].y, tol);
}

TEST(TetheredValve, DefaultMeshHasRegionsAreaAnchorsAndCentre) {
  const auto v = default_valve();
  const mm::TriangleMesh m = mm::mesh_tethered_valve(v);
  const mm::MeshQuality q = mm::mesh_quality(m);
  const double h = std::min(kW / 2.5, kR2 / 8.0);  // the automatic element size
  EXPECT_GE(q.min_angle_degrees, 20.0 - 1e-9);     // the refinement bound
  EXPECT_LE(q.max_edge, h * (1 + 1e-9));           // the global size bound
  EXPECT_TRUE(has_vertex_at_origin(m));            // point loads go there

  const auto area = region_area(m);
  for (int r : {vr::seat_hole, vr::seat_land, vr::arm_base, vr::arm_base + 1, vr::arm_base + 2})
    EXPECT_GT(area.count(r) ? area.at(r) : 0.0, 0.0) << "region " << r;
  EXPECT_EQ(area.size(), 5u);

  // Total: disc + 3 arms, minus the chord deficit of the polygonised free rim
  // (0 < deficit <= bound); straight arm edges are exact.
  const double exact = pi * kR2 * kR2 + 3 * default_arm_area();
  const double bound2 = polygon_deficit_bound(kR2, circle_step(kR2, h));
  EXPECT_GT(exact - q.area, 0.0);
  EXPECT_LE(exact - q.area, bound2);
  // Seat hole: the inscribed polygon of r1.
  const double bound1 = polygon_deficit_bound(kR1, circle_step(kR1, h));
  EXPECT_GT(pi * kR1 * kR1 - area.at(vr::seat_hole), 0.0);
  EXPECT_LE(pi * kR1 * kR1 - area.at(vr::seat_hole), bound1);
  // Each arm region ends at the chords under its root, inside the true rim, so
  // it exceeds the analytic arm area by at most one circular segment of the root arc.
  const double root_sweep = 2 * std::asin(0.5 * kW / kR2);
  const double root_segment = 0.5 * kR2 * kR2 * (root_sweep - std::sin(root_sweep));
  for (int k = 0; k < 3; ++k) {
    const double a = area.at(vr::arm_base + k) - default_arm_area();
    EXPECT_GE(a, -1e-12 * default_arm_area()) << "arm " << k;  // round-off only below
    EXPECT_LE(a, root_segment) << "arm " << k;
  }

  // Anchors: each a straight cap of the last segment's width (exact up to
  // round-off), centred on the anchor point of the centreline.
  const auto boundary_len = tagged_length(m, 1);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(boundary_len.at(ve::anchor_base + k), kW, 1e-12 * kW) << "arm " << k;
    const mm::Point2 anchor = mm::arm_centerline(v, k).back();
    for (const auto& e : m.edges) {
      if (e.tag != ve::anchor_base + k) continue;
      EXPECT_TRUE(e.boundary);
      for (int p : {e.a, e.b})
        EXPECT_LE(std::hypot(m.vertices[p].x - anchor.x, m.vertices[p].y - anchor.y),
                  0.5 * kW * (1 + 1e-12));
    }
  }
  double anchors = 0.0;
  for (int k = 0; k < 3; ++k) anchors += boundary_len.at(ve::anchor_base + k);
  EXPECT_NEAR(anchors, 3 * kW, 3e-12 * kW);  // sum of the last segment widths, round-off

  // Hole rim: interior, perimeter of the inscribed polygon, 2 pi r1 (1 - O(step^2/24)).
  const auto interior_len = tagged_length(m, 0);
  const double s1 = circle_step(kR1, h);
  EXPECT_LE(interior_len.at(ve::hole_rim), 2 * pi * kR1);
  EXPECT_GE(interior_len.at(ve::hole_rim), 2 * pi * kR1 * (1 - s1 * s1 / 24));
  EXPECT_EQ(boundary_len.count(ve::hole_rim), 0u);
  // Plate rim: free arcs (boundary) + root arcs (interior) make the full 2 pi r2.
  const double s2 = circle_step(kR2, h);
  const double rim = boundary_len.at(ve::plate_rim) + interior_len.at(ve::plate_rim);
  EXPECT_LE(rim, 2 * pi * kR2);
  EXPECT_GE(rim, 2 * pi * kR2 * (1 - s2 * s2 / 24));
  // Root arcs: three chord chains across w each (chords of the arc 2 asin(w/2r2)); a chord
  // is shorter than its arc by sweep^2/24 = 6.5e-4 at most, hence 1e-3.
  EXPECT_NEAR(interior_len.at(ve::plate_rim), 3 * kR2 * root_sweep, 3 * kR2 * root_sweep * 1e-3);
}

TEST(TetheredValve, SameInputGivesIdenticalMesh) {
  const auto v = default_valve();
  const mm::TriangleMesh a = mm::mesh_tethered_valve(v), b = mm::mesh_tethered_valve(v);
  ASSERT_EQ(a.vertex_count(), b.vertex_count());
  ASSERT_EQ(a.triangle_count(), b.triangle_count());
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (int k = 0; k < a.vertex_count(); ++k) {
    EXPECT_EQ(a.vertices[k].x, b.vertices[k].x);  // bitwise: same operations, same order
    EXPECT_EQ(a.vertices[k].y, b.vertices[k].y);
  }
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_region, b.triangle_region);
  for (std::size_t k = 0; k < a.edges.size(); ++k) {
    EXPECT_EQ(a.edges[k].a, b.edges[k].a);
    EXPECT_EQ(a.edges[k].tag, b.edges[k].tag);
  }
}

TEST(TetheredValve, RefinesAtAnchorsAndRoots) {
  const auto v = default_valve();
  mm::PlanformMeshOptions o;
  o.element_size = 0.05e-3;
  o.refine_fraction = 0.2;
  const mm::TriangleMesh fine = mm::mesh_tethered_valve(v, o);
  o.refine_fraction = 1.0;  // no local refinement
  const mm::TriangleMesh plain = mm::mesh_tethered_valve(v, o);
  // Anchor corners of arm 0 (last heading +y, anchor at (-1.2, 1.3) mm) and the
  // right root corner (side line x = +w/2 meets the rim).
  const double h = 0.5 * kW;
  const std::vector<mm::Point2> corners{
      {-1.2e-3 - h, 1.3e-3}, {-1.2e-3 + h, 1.3e-3}, {h, std::sqrt(kR2 * kR2 - h * h)}};
  for (const mm::Point2& c : corners) {
    // Size bound 0.2 h_e + 0.3 * (centroid distance <= 2/3 edge): edges <= 0.25 h_e;
    // without refinement they reach the global 0.05 mm bound.
    const double refined = longest_edge_at(fine, c), unrefined = longest_edge_at(plain, c);
    EXPECT_LE(refined, 0.25 * o.element_size) << c.x << ", " << c.y;
    EXPECT_GT(unrefined, 1.5 * refined) << c.x << ", " << c.y;
  }
}

// The mesh budget is judged before any point is placed, from the area over
// equilateral triangles of the element size times 2.5: a refined valve mesh has
// between one and 2.5 times the triangles of a uniform one (checked here at
// 20 um), so a refused mesh would have been at least 0.4x the budget.
TEST(TetheredValve, MeshBudgetRefusesBeforeMeshing) {
  const mm::TetheredValvePlanform v = default_valve();
  const double area = pi * kR2 * kR2 + 3 * (0.25e-3 + 1.2e-3 + 0.25e-3) * kW;
  mm::PlanformMeshOptions o;
  o.element_size = 20e-6;
  const mm::TriangleMesh mesh = mm::mesh_tethered_valve(v, o);
  const double uniform = area / (std::sqrt(3.0) / 4.0 * o.element_size * o.element_size);
  EXPECT_GT(mesh.triangle_count(), uniform);
  EXPECT_LT(mesh.triangle_count(), 2.5 * uniform);

  o.element_size = 2e-6;  // about 2.7e6 triangles estimated
  const auto fine = input_error([&] { mm::mesh_tethered_valve(v, o, "valves[0].tether"); });
  EXPECT_EQ(fine.field(), "valves[0].tether.mesh_size");
  EXPECT_TRUE(contains(fine.message(), "more than the budget of 2e+06")) << fine.message();

  // Arms 1 nm wide: the automatic size (w / 2.5) would need ~1e13 triangles.
  const auto narrow = mm::TetheredValvePlanform::symmetric(
      kR2, kR1, 3, {{0.25e-3, 1e-9, 0.0}, {1.2e-3, 1e-9, 90.0}, {0.25e-3, 1e-9, -90.0}});
  const auto e = input_error([&] { mm::mesh_tethered_valve(narrow, {}, "valves[0].tether"); });
  EXPECT_EQ(e.field(), "valves[0].tether");
  EXPECT_TRUE(contains(e.message(), "the narrowest arm, 0.001 um wide")) << e.message();
}

TEST(TetheredValve, NoHoleCircleMeansOneSeatLandRegion) {
  auto v = default_valve();
  v.seat_hole_radius = 0.0;
  const mm::TriangleMesh m = mm::mesh_tethered_valve(v);
  const auto area = region_area(m);
  EXPECT_EQ(area.count(vr::seat_hole), 0u);
  const double h = std::min(kW / 2.5, kR2 / 8.0);
  EXPECT_NEAR(area.at(vr::seat_land), pi * kR2 * kR2,
              polygon_deficit_bound(kR2, circle_step(kR2, h)));  // the rim polygon deficit
  EXPECT_TRUE(has_vertex_at_origin(m));
}

TEST(TetheredValve, BadGeometryNamesTheFeature) {
  const std::string f = "valves[0].tether";
  auto expect = [&](mm::TetheredValvePlanform v, const std::string& field,
                    const std::string& text) {
    const auto e = input_error([&] { v.validate(f); });
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_TRUE(contains(e.message(), text)) << e.what();
  };
  {
    auto v = default_valve();
    v.arms[1].segments[2].width = 0.0;
    expect(v, f + ".arms[1].segments[2].width", "must be > 0 m, got 0");
  }
  {
    auto v = default_valve();
    v.arms[0].segments[1].length = -1e-4;
    expect(v, f + ".arms[0].segments[1].length", "must be > 0 m");
  }
  {
    auto v = default_valve();
    v.arms[2].segments[1].turn_degrees = 180.0;
    expect(v, f + ".arms[2].segments[1].turn_degrees", "(-180, 180)");
  }
  {
    auto v = default_valve();
    v.arms[2].root_radius = 0.9e-3;
    expect(v, f + ".arms[2]", "does not reach the plate: root radius 0.9 mm > plate radius 0.8 mm");
  }
  {
    auto v = default_valve();
    v.seat_hole_radius = kR2;
    expect(v, f + ".seat_hole_radius", "must be < the plate radius");
  }
  {
    auto v = default_valve();
    v.arms.clear();
    expect(v, f + ".arms", "at least one arm");
  }
  {
    // A square spiral whose last segment crosses its first one.
    mm::TetheredValvePlanform v;
    v.plate_radius = kR2;
    v.seat_hole_radius = kR1;
    v.arms = {{0.0, 0.0, {{0.6e-3, kW, 0}, {0.4e-3, kW, 90}, {0.3e-3, kW, 90}, {0.6e-3, kW, 90}}}};
    expect(v, f + ".arms[0]", "self-intersects");
  }
  {
    // Turning back by 135 deg after 0.2 mm: the second segment passes 0.707 mm
    // from the centre, inside the 0.8 mm plate.
    mm::TetheredValvePlanform v;
    v.plate_radius = kR2;
    v.arms = {{0.0, 0.0, {{0.2e-3, kW, 0}, {1.0e-3, kW, 135}}}};
    expect(v, f + ".arms[0].segments[1]", "re-enters the plate disc");
  }
  {
    // A 0.02 mm segment between two 90 deg turns of a 0.1 mm wide arm folds back.
    mm::TetheredValvePlanform v;
    v.plate_radius = kR2;
    v.arms = {{0.0, 0.0, {{0.25e-3, kW, 0}, {0.02e-3, kW, 90}, {0.3e-3, kW, 90}}}};
    expect(v, f + ".arms[0].segments[1]", "folds back");
  }
  {
    // Roots 5 deg apart (0.07 mm of rim) with 0.1 mm wide arms: the roots overlap.
    mm::TetheredValvePlanform v;
    v.plate_radius = kR2;
    v.arms = {{90.0, 0.0, {{0.5e-3, kW, 0}}}, {95.0, 0.0, {{0.5e-3, kW, 0}}}};
    expect(v, f + ".arms[1]", "overlaps arm 0");
  }
  {
    // Arm 0 runs clockwise over the root of the radial arm 1 at 45 deg.
    mm::TetheredValvePlanform v;
    v.plate_radius = kR2;
    v.arms = {{90.0, 0.0, {{0.25e-3, kW, 0}, {1.2e-3, kW, -90}}}, {45.0, 0.0, {{0.8e-3, kW, 0}}}};
    expect(v, f + ".arms[1]", "overlaps arm 0");
  }
  {
    // Rooted inside the plate and heading 89 deg off the radius: the right side line
    // misses the rim, and a root off the rim has no start cap to close it with.
    mm::TetheredValvePlanform v;
    v.plate_radius = kR2;
    v.arms = {{0.0, kR2 - 0.25 * kW, {{0.5e-3, kW, 89.0}}}};
    expect(v, f + ".arms[0].segments[0]", "misses the plate rim");
  }
  // The domain and mesh builders validate too, under the caller's prefix.
  auto v = default_valve();
  v.arms[1].segments[0].width = -1.0;
  EXPECT_EQ(input_error([&] { mm::tethered_valve_domain(v, 1e-5, f); }).field(),
            f + ".arms[1].segments[0].width");
  EXPECT_EQ(input_error([&] { mm::mesh_tethered_valve(v, {}, f); }).field(),
            f + ".arms[1].segments[0].width");
  mm::PlanformMeshOptions o;
  o.element_size = -1.0;
  EXPECT_EQ(input_error([&] { mm::mesh_tethered_valve(default_valve(), o); }).field(),
            "mesh.element_size");
}

// Arms leaving the rim tangentially (a common drawing): 0.8 mm along the rim, then
// -90 deg out for 0.3 mm. The outer side line misses the rim, so the start cap
// closes the arm; the inner half of the first segment overlaps the disc near the
// root, and the meshed area is the exact union less the free rim's chord deficit.
TEST(TetheredValve, TangentialFirstSegmentIsClosedByItsStartCap) {
  const double L1 = 0.8e-3, L2 = 0.3e-3;
  const auto v =
      mm::TetheredValvePlanform::symmetric(kR2, kR1, 3, {{L1, kW, 90.0}, {L2, kW, -90.0}}, 0.0);
  const mm::TriangleMesh m = mm::mesh_tethered_valve(v);
  const double h = std::min(kW / 2.5, kR2 / 8.0);
  // Overlap of the half-strip [0, L1] x [0, w/2 inward] with the disc:
  // int_0^t* (w/2 - r2 + sqrt(r2^2 - t^2)) dt, t* where the inner side line meets the rim.
  const double half = 0.5 * kW, ts = std::sqrt(kR2 * kR2 - (kR2 - half) * (kR2 - half));
  const double overlap = (half - kR2) * ts + 0.5 * (ts * std::sqrt(kR2 * kR2 - ts * ts) +
                                                    kR2 * kR2 * std::asin(ts / kR2));
  const double exact = pi * kR2 * kR2 + 3 * (kW * (L1 + L2) - overlap);
  const double area = mm::mesh_quality(m).area;
  EXPECT_GT(exact - area, 0.0);
  EXPECT_LE(exact - area, polygon_deficit_bound(kR2, circle_step(kR2, h)));
  const auto regions = region_area(m);
  for (int k = 0; k < 3; ++k) EXPECT_GT(regions.at(vr::arm_base + k), 0.0) << k;
  // The cap is a free edge of the arm and the anchors are there.
  for (int k = 0; k < 3; ++k) EXPECT_GT(tagged_length(m, 1)[ve::anchor_base + k], 0.0) << k;
}

TEST(TetheredValve, RootInsidePlateAndUnequalWidths) {
  // Root at r = 0.6 mm (inside the plate), a narrowing straight arm (step join)
  // then a 60 deg turn (miter of unequal offsets): valid, meshed, area consistent.
  mm::TetheredValvePlanform v;
  v.plate_radius = kR2;
  v.seat_hole_radius = kR1;
  v.arms = {{30.0, 0.6e-3, {{0.5e-3, 0.12e-3, 0}, {0.3e-3, 0.08e-3, 0}, {0.4e-3, 0.08e-3, 60}}}};
  v.validate();
  const mm::TriangleMesh m = mm::mesh_tethered_valve(v);
  const mm::MeshQuality q = mm::mesh_quality(m);
  EXPECT_GE(q.min_angle_degrees, 20.0 - 1e-9);  // the refinement bound
  const auto area = region_area(m);
  // Arm area, in the frame of the root direction (x radial): segment 0 (w 0.12 mm)
  // from the rim arc to x = 1.1 mm, int_{-h}^{h} (1.1 mm - sqrt(r2^2 - y^2)) dy;
  // segment 1 after the step: 0.3 x 0.08 mm; segment 2 after an equal-width miter
  // (which conserves w L): 0.4 x 0.08 mm.
  const double h = 0.06e-3;
  const double first =
      2 * h * 1.1e-3 - (h * std::sqrt(kR2 * kR2 - h * h) + kR2 * kR2 * std::asin(h / kR2));
  const double exact = first + 0.3e-3 * 0.08e-3 + 0.4e-3 * 0.08e-3;
  // The meshed arm ends at the root chords, inside the true rim: it exceeds the
  // exact area by at most the circular segment of the root arc.
  const double sweep = 2 * std::asin(h / kR2);
  const double excess = area.at(vr::arm_base) - exact;
  EXPECT_GE(excess, -1e-12 * exact);  // round-off only below
  EXPECT_LE(excess, 0.5 * kR2 * kR2 * (sweep - std::sin(sweep)));
  EXPECT_NEAR(tagged_length(m, 1).at(ve::anchor_base), 0.08e-3, 1e-12 * 0.08e-3);  // straight cap
}

TEST(TetheredValve, RotationAcrossTheBranchCutKeepsTheArea) {
  // Roots at 180 deg straddle the atan2 branch cut; the outlines are the default
  // ones rotated, so the polygon pieces and the area agree to round-off.
  const double a0 = mm::mesh_quality(mm::mesh_tethered_valve(default_valve())).area;
  const auto v = mm::TetheredValvePlanform::symmetric(kR2, kR1, 3, default_segments(), 180.0);
  EXPECT_NEAR(mm::mesh_quality(mm::mesh_tethered_valve(v)).area, a0, 1e-9 * a0);  // round-off
  // One arm alone: disc + one arm, still within the rim polygon deficit.
  const auto one = mm::TetheredValvePlanform::symmetric(kR2, kR1, 1, default_segments(), 180.0);
  const mm::TriangleMesh m = mm::mesh_tethered_valve(one);
  const double h = std::min(kW / 2.5, kR2 / 8.0);
  const double deficit = pi * kR2 * kR2 + default_arm_area() - mm::mesh_quality(m).area;
  EXPECT_GT(deficit, 0.0);  // inscribed rim polygon
  EXPECT_LE(deficit, polygon_deficit_bound(kR2, circle_step(kR2, h)));
  EXPECT_EQ(region_area(m).size(), 3u);
}

TEST(TetheredValve, ShortArmRootedInsideThePlateKeepsItsRegion) {
  // One 0.3 mm segment from r = 0.6 mm: only 0.1 mm sticks out of the 0.8 mm rim,
  // the centreline middle lies inside the plate; the arm must still be its own region.
  mm::TetheredValvePlanform v;
  v.plate_radius = kR2;
  v.arms = {{0.0, 0.6e-3, {{0.3e-3, kW, 0}}}};
  const auto area = region_area(mm::mesh_tethered_valve(v));
  ASSERT_EQ(area.count(vr::arm_base), 1u);
  // Rim arc to x = 0.9 mm: int_{-h}^{h} (0.9 mm - sqrt(r2^2 - y^2)) dy, plus at most
  // the circular segment under the root chords.
  const double h = 0.5 * kW, sweep = 2 * std::asin(h / kR2);
  const double exact =
      2 * h * 0.9e-3 - (h * std::sqrt(kR2 * kR2 - h * h) + kR2 * kR2 * std::asin(h / kR2));
  EXPECT_GE(area.at(vr::arm_base) - exact, -1e-12 * exact);  // round-off only below
  EXPECT_LE(area.at(vr::arm_base) - exact, 0.5 * kR2 * kR2 * (sweep - std::sin(sweep)));
}

TEST(ConcentricDiscs, DiaphragmAreasTagsAndAngles) {
  const std::vector<double> radii{7.5e-3, 10e-3};
  const mm::TriangleMesh m = mm::mesh_concentric_discs(radii);
  const mm::MeshQuality q = mm::mesh_quality(m);
  const double h = std::min(2.5e-3 / 2.5, 10e-3 / 8.0);  // automatic size
  EXPECT_GE(q.min_angle_degrees, 20.0 - 1e-9);           // the refinement bound
  EXPECT_LE(q.max_edge, h * (1 + 1e-9));                 // the size bound
  EXPECT_TRUE(has_vertex_at_origin(m));
  const auto area = region_area(m);
  ASSERT_EQ(area.size(), 2u);
  const double b0 = polygon_deficit_bound(7.5e-3, circle_step(7.5e-3, h));
  const double b1 = polygon_deficit_bound(10e-3, circle_step(10e-3, h));
  EXPECT_GT(pi * 7.5e-3 * 7.5e-3 - area.at(0), 0.0);  // inscribed polygon: always below
  EXPECT_LE(pi * 7.5e-3 * 7.5e-3 - area.at(0), b0);
  // Annulus: outer deficit minus inner deficit.
  EXPECT_NEAR(area.at(1), pi * (1e-4 - 7.5e-3 * 7.5e-3), b0 + b1);
  const auto interior = tagged_length(m, 0), boundary = tagged_length(m, 1);
  EXPECT_EQ(boundary.count(0), 0u);  // circle 0 is an interface
  EXPECT_EQ(interior.count(1), 0u);  // circle 1 is the outer boundary
  const double s0 = circle_step(7.5e-3, h), s1 = circle_step(10e-3, h);
  EXPECT_NEAR(interior.at(0), 2 * pi * 7.5e-3, 2 * pi * 7.5e-3 * s0 * s0 / 24);  // chord perimeter
  EXPECT_NEAR(boundary.at(1), 2 * pi * 10e-3, 2 * pi * 10e-3 * s1 * s1 / 24);
}

TEST(ConcentricDiscs, BadRadii) {
  EXPECT_EQ(input_error([] { mm::mesh_concentric_discs({}, {}, "diaphragm.radii"); }).field(),
            "diaphragm.radii");
  EXPECT_EQ(input_error([] {
              mm::concentric_disc_domain({1e-3, 1e-3}, 1e-4, "diaphragm.radii");
            }).field(),
            "diaphragm.radii[1]");
  EXPECT_EQ(input_error([] { mm::concentric_disc_domain({-1e-3}, 1e-4); }).field(),
            "disc.radii[0]");
  EXPECT_EQ(input_error([] {
              mm::concentric_disc_domain({2e-3, 1e-3}, 1e-4);
            }).field(),
            "disc.radii[1]");
}

TEST(PolygonWithHoles, LShapeWithTwoHolesIsExact) {
  mm::PolygonWithHoles p;
  // L-shape (area 3) clockwise, to exercise "any orientation"; two square holes.
  p.outer = {{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}};
  p.holes = {{{0.2, 0.2}, {0.6, 0.2}, {0.6, 0.6}, {0.2, 0.6}},
             {{1.2, 0.2}, {1.8, 0.2}, {1.8, 0.4}, {1.2, 0.4}}};
  p.region_tag = 7;
  mm::PlanformMeshOptions o;
  o.element_size = 0.1;
  const mm::TriangleMesh m = mm::mesh_polygon(p, o);
  const mm::MeshQuality q = mm::mesh_quality(m);
  EXPECT_NEAR(q.area, 3.0 - 0.16 - 0.12, 1e-12);  // straight edges: exact to round-off
  EXPECT_GE(q.min_angle_degrees, 20.0 - 1e-9);    // the refinement bound
  EXPECT_TRUE(std::all_of(m.triangle_region.begin(), m.triangle_region.end(),
                          [](int r) { return r == 7; }));
  const auto len = tagged_length(m, 1);
  EXPECT_NEAR(len.at(1), 8.0, 1e-12);    // outer perimeter, exact
  EXPECT_NEAR(len.at(100), 1.6, 1e-12);  // hole 0
  EXPECT_NEAR(len.at(101), 1.6, 1e-12);  // hole 1
}

TEST(PolygonWithHoles, BadPolygonsNameTheRing) {
  auto check = [](mm::PolygonWithHoles p, const std::string& field, const std::string& text) {
    const auto e = input_error([&] { p.validate(); });
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_TRUE(contains(e.message(), text)) << e.what();
  };
  const std::vector<mm::Point2> square{{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  auto outer = [](std::vector<mm::Point2> ring) {
    mm::PolygonWithHoles p;
    p.outer = std::move(ring);
    return p;
  };
  check(outer({{0, 0}, {1, 0}}), "polygon.outer", "at least 3 vertices");
  check(outer({{0, 0}, {1, 0}, {1, 1}, {1, 0}}), "polygon.outer", "vertex 3 repeats vertex 1");
  check(outer({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), "polygon.outer",
        "self-intersects at edges 0 and 2");
  check(outer({{0, 0}, {2, 0}, {1, 0}, {1, 1}}), "polygon.outer", "self-intersects");  // folds
  mm::PolygonWithHoles p = outer(square);
  p.holes = {{{5, 5}, {6, 5}, {6, 6}}};
  check(p, "polygon.holes[0]", "not strictly inside the outer ring");
  p.holes = {{{3, 1}, {5, 1}, {5, 2}, {3, 2}}};  // crosses the outer ring
  check(p, "polygon.holes[0]", "meets outer edge 1");
  p.holes = {{{0, 1}, {1, 1}, {1, 2}}};  // touches the outer ring: not strictly inside
  check(p, "polygon.holes[0]", "not strictly inside");
  p.holes = {{{1, 1}, {2, 1}, {2, 2}, {1, 2}}, {{1.5, 1.5}, {3, 1.5}, {3, 3}}};
  check(p, "polygon.holes[1]", "overlaps hole 0");
  p.holes = {{{1, 1}, {3, 1}, {3, 3}, {1, 3}}, {{1.5, 1.5}, {2, 1.5}, {2, 2}}};  // nested
  check(p, "polygon.holes[1]", "overlaps hole 0");
  p.holes = {{{1, 1}, {2, 1}, {2, 2}}, {{1, 1}, {1.5, 3}, {1, 3}}};  // sharing a vertex
  check(p, "polygon.holes[1]", "overlaps hole 0");
  const auto e = input_error([&] { mm::polygon_domain(p, "valves[1].plate"); });
  EXPECT_EQ(e.field(), "valves[1].plate.holes[1]");
}

TEST(ExtractSubmesh, SeatLandIsTheAnnulusWithRimTags) {
  const mm::TriangleMesh m = mm::mesh_tethered_valve(default_valve());
  const mm::SubMesh s = mm::extract_submesh(m, {vr::seat_land});
  const double h = std::min(kW / 2.5, kR2 / 8.0);
  const double s1 = circle_step(kR1, h), s2 = circle_step(kR2, h);

  // Vertices: compact, in parent order, same coordinates.
  ASSERT_EQ(s.parent_vertex.size(), s.mesh.vertices.size());
  EXPECT_TRUE(std::is_sorted(s.parent_vertex.begin(), s.parent_vertex.end()));
  for (std::size_t k = 0; k < s.parent_vertex.size(); ++k) {
    EXPECT_EQ(s.mesh.vertices[k].x, m.vertices[s.parent_vertex[k]].x);
    EXPECT_EQ(s.mesh.vertices[k].y, m.vertices[s.parent_vertex[k]].y);
  }
  EXPECT_FALSE(has_vertex_at_origin(s.mesh));  // the centre belongs to the seat hole only

  // Area: pi (r2^2 - r1^2) within the outer minus the inner polygon deficit.
  const double area = mm::mesh_quality(s.mesh).area;
  EXPECT_NEAR(area, pi * (kR2 * kR2 - kR1 * kR1),
              polygon_deficit_bound(kR2, s2) + polygon_deficit_bound(kR1, s1));
  EXPECT_NEAR(area, region_area(m).at(vr::seat_land), 1e-12 * area);  // same triangles

  // Boundary: hole rim and plate rim only, every edge a boundary edge, oriented
  // with the annulus on the left (ccw round the rim, cw round the hole).
  std::map<int, double> len;
  for (const auto& e : s.mesh.edges) {
    EXPECT_TRUE(e.boundary);
    EXPECT_TRUE(e.tag == ve::hole_rim || e.tag == ve::plate_rim) << "tag " << e.tag;
    const mm::Point2 a = s.mesh.vertices[e.a], b = s.mesh.vertices[e.b];
    const double turn = a.x * b.y - a.y * b.x;  // > 0: counter-clockwise about the centre
    if (e.tag == ve::plate_rim) {
      EXPECT_GT(turn, 0.0);
    } else {
      EXPECT_LT(turn, 0.0);
    }
    len[e.tag] += edge_length(s.mesh, e);
  }
  EXPECT_NEAR(len.at(ve::hole_rim), 2 * pi * kR1, 2 * pi * kR1 * s1 * s1 / 24);  // chord perimeter
  EXPECT_NEAR(len.at(ve::plate_rim), 2 * pi * kR2, 2 * pi * kR2 * s2 * s2 / 24);
  // Every sub-mesh boundary edge is one of these (the annulus has no other boundary):
  // Euler for an annulus, V - E + F = 0.
  std::set<std::pair<int, int>> edges;
  for (const auto& t : s.mesh.triangles)
    for (int i = 0; i < 3; ++i)
      edges.insert({std::min(t[i], t[(i + 1) % 3]), std::max(t[i], t[(i + 1) % 3])});
  EXPECT_EQ(s.mesh.vertex_count() - static_cast<int>(edges.size()) + s.mesh.triangle_count(), 0);
}

TEST(ExtractSubmesh, InteriorInterfacesStayAndUntaggedCutsGetMinusOne) {
  // Unit square, two triangles (region 1 lower right, region 2 upper left),
  // diagonal tagged 5 (interior), bottom edge tagged 3.
  mm::TriangleMesh m;
  m.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.triangle_region = {1, 2};
  m.edges = {{0, 2, 5, false}, {0, 1, 3, true}};
  const mm::SubMesh both = mm::extract_submesh(m, {1, 2});
  ASSERT_EQ(both.mesh.triangle_count(), 2);
  int interior = 0, untagged = 0;
  for (const auto& e : both.mesh.edges) {
    if (e.tag == 5) {
      EXPECT_FALSE(e.boundary);
      ++interior;
    }
    if (e.tag == -1) {
      EXPECT_TRUE(e.boundary);
      ++untagged;
    }
  }
  EXPECT_EQ(interior, 1);
  EXPECT_EQ(untagged, 3);  // right, top, left

  const mm::SubMesh upper = mm::extract_submesh(m, {2});
  EXPECT_EQ(upper.parent_vertex, (std::vector<int>{0, 2, 3}));
  ASSERT_EQ(upper.mesh.edges.size(), 3u);
  // The diagonal becomes a boundary with tag 5, oriented 0 -> 2 (parent 0 -> 2):
  // triangle (0, 2, 3) lies to its left.
  EXPECT_EQ(upper.mesh.edges[0].tag, 5);
  EXPECT_TRUE(upper.mesh.edges[0].boundary);
  EXPECT_EQ(upper.mesh.edges[0].a, 0);
  EXPECT_EQ(upper.mesh.edges[0].b, 1);
  EXPECT_EQ(upper.mesh.edges[1].tag, -1);
  EXPECT_EQ(upper.mesh.edges[2].tag, -1);

  const mm::SubMesh lower = mm::extract_submesh(m, {1});
  // Diagonal seen from the lower triangle (0, 1, 2): oriented 2 -> 0.
  int diagonals = 0;
  for (const auto& e : lower.mesh.edges) {
    if (e.tag != 5) continue;
    EXPECT_EQ(std::make_pair(e.a, e.b), std::make_pair(2, 0));
    EXPECT_TRUE(e.boundary);
    ++diagonals;
  }
  EXPECT_EQ(diagonals, 1);

  EXPECT_EQ(input_error([&] { mm::extract_submesh(m, {}); }).field(), "submesh.regions");
  EXPECT_EQ(input_error([&] { mm::extract_submesh(m, {1, 9}); }).field(), "submesh.regions[1]");
}

// The VTU of a valve mesh names its regions as field data: one Int32 array per
// region present, holding its tag; a name that is not an identifier is refused
// before anything is written.
TEST(TetheredValve, VtuNamesEveryRegionAsFieldData) {
  const auto v = default_valve();
  const mm::TriangleMesh m = mm::mesh_tethered_valve(v);
  const std::vector<mm::RegionName> names = mm::valve_region_names(m);
  ASSERT_EQ(names.size(), 2 + v.arms.size());  // seat hole, seat land, each arm
  std::ostringstream vtu;
  mm::write_vtu(vtu, m, {}, {}, names);
  const std::string text = vtu.str();
  const std::string::size_type field_data = text.find("<FieldData>");
  ASSERT_NE(field_data, std::string::npos);
  EXPECT_LT(field_data, text.find("<Piece"));  // dataset-level field data, before the piece
  EXPECT_NE(text.find("Name=\"region_seat_hole\" NumberOfTuples=\"1\" format=\"ascii\">1<"),
            std::string::npos);
  EXPECT_NE(text.find("Name=\"region_seat_land\" NumberOfTuples=\"1\" format=\"ascii\">2<"),
            std::string::npos);
  for (std::size_t k = 0; k < v.arms.size(); ++k)
    EXPECT_NE(text.find("Name=\"region_arm_" + std::to_string(k) +
                        "\" NumberOfTuples=\"1\" format=\"ascii\">" +
                        std::to_string(mm::valve_regions::arm_base + static_cast<int>(k)) + "<"),
              std::string::npos)
        << "arm " << k;
  const mm::RegionName bad[] = {{1, "seat hole"}};
  std::ostringstream rejected;
  EXPECT_THROW(mm::write_vtu(rejected, m, {}, {}, bad), microcomp::InputError);
  EXPECT_TRUE(rejected.str().empty());
}
