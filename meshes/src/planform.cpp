// Planform builders (tethered valve, concentric discs, polygon with holes) and
// sub-mesh extraction. Geometry tests (segment intersection, point in polygon)
// use CGAL's exact predicates, so a touching or crossing outline is detected
// exactly, not within a tolerance; CGAL stays inside meshes/src. The geometry
// helpers live in planform_internal.hpp, shared with planform_polygon_valve.cpp.
#include "microcomp/meshes/planform.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "planform_internal.hpp"

namespace microcomp::meshes {
namespace {

using namespace planform_detail;  // the helpers shared with planform_polygon_valve.cpp

// ---------------------------------------------------------------- tethered valve

/// The outline of one arm, built from its centreline (see tethered_valve_domain).
struct ArmOutline {
  Point2 root_right, root_left;  // crossing points of the side lines with the rim r2
  double angle_right = 0.0;      // polar angles of the crossing points, rad
  double angle_left = 0.0;
  std::vector<Point2> right, left;  // side polylines from the rim to the anchor end
  std::vector<int> right_segment;   // segment index of right edge k (right[k] -> right[k+1])
  std::vector<int> left_segment;
  Point2 seed;  // strictly inside the arm (middle of the last segment)
};

/// Builds the side polylines of arm k and checks what can be checked arm by arm.
/// Side line s (+1 left, -1 right) of segment i: c_i + s (w_i/2) n_i + t d_i, with
/// c_i the segment start on the centreline, d_i its heading and n_i the left normal.
/// Joins: consecutive side lines meet at their intersection (a miter; for
/// unequal widths the intersection of the two offset lines); parallel headings
/// (turn 0) with unequal widths get a step perpendicular to the centreline.
/// First segment: its side lines start where they leave the rim circle (the
/// larger root of |p + t d| = r2), extended back inward if the root point is on
/// the rim, so the arm meets the disc without a sliver. A side line that misses the
/// rim altogether (a first segment leaving a rim root tangentially) starts with the
/// segment's start cap, from the root point on the rim.
ArmOutline build_arm(const TetheredValvePlanform& v, int k, const std::string& field) {
  const TetherArm& arm = v.arms[k];
  const std::string af = field + "." + idx("arms", k);
  const double r2 = v.plate_radius;
  const std::vector<Point2> c = arm_centerline(v, k);
  const int ns = static_cast<int>(arm.segments.size());
  std::vector<Point2> d(ns), n(ns);
  for (int i = 0; i < ns; ++i) {
    const Point2 e{c[i + 1].x - c[i].x, c[i + 1].y - c[i].y};
    d[i] = scale(e, 1.0 / norm(e));
    n[i] = {-d[i].y, d[i].x};
  }
  // Parameter of side line (i, s) at the rim crossing, 0 at the segment start.
  auto rim_parameter = [&](double s) -> std::optional<double> {
    const Point2 p = add(c[0], scale(n[0], s * 0.5 * arm.segments[0].width));
    const double b = dot(p, d[0]), q = dot(p, p) - r2 * r2;
    const double disc = b * b - q;
    if (disc <= 0.0) return std::nullopt;
    return -b + std::sqrt(disc);
  };

  ArmOutline out;
  for (double s : {-1.0, 1.0}) {
    std::vector<Point2>& side = s > 0 ? out.left : out.right;
    std::vector<int>& seg = s > 0 ? out.left_segment : out.right_segment;
    const std::string sname = s > 0 ? "left" : "right";
    std::optional<double> t0 = rim_parameter(s);
    // A first segment leaving the rim tangentially (or nearly): the side on the
    // outer side of the turn runs outside the disc and never meets the rim. The arm
    // is then closed by the first segment's start cap, from the root point on the
    // rim out to that side line.
    const Point2 side_start = add(c[0], scale(n[0], s * 0.5 * arm.segments[0].width));
    const bool root_on_rim = std::abs(norm(c[0]) - r2) <= 1e-9 * r2;
    const bool capped = !t0 && root_on_rim && norm(side_start) > r2;
    if (capped) t0 = 0.0;
    MICROCOMP_REQUIRE(t0.has_value(), af + ".segments[0]",
                      "the " + sname +
                          " side line of the first segment misses the plate rim (heading " +
                          "too oblique to the radius: turn " +
                          format_number(arm.segments[0].turn_degrees) + " deg)");
    if (capped) {
      side.push_back(c[0]);
      seg.push_back(0);
    }
    double t_start = *t0;
    for (int i = 0; i < ns; ++i) {
      const double hi = 0.5 * arm.segments[i].width;
      const Point2 pi = add(c[i], scale(n[i], s * hi));
      double t_end = arm.segments[i].length;
      std::optional<Point2> step_to;  // start of the next side line after a step join
      double t_next = 0.0;
      if (i + 1 < ns) {
        const double hj = 0.5 * arm.segments[i + 1].width;
        const Point2 pj = add(c[i + 1], scale(n[i + 1], s * hj));
        const double den = cross(d[i], d[i + 1]);
        if (std::abs(den) <= 1e-12) {
          // Parallel headings: the side lines coincide (equal widths: no vertex)
          // or are offset (a perpendicular step at the joint).
          t_next = 0.0;
          if (std::abs(hi - hj) > 1e-12 * std::max(hi, hj)) step_to = pj;
        } else {
          // pi + t d_i = pj + u d_j  ->  t = ((pj - pi) x d_j) / (d_i x d_j)
          const Point2 w{pj.x - pi.x, pj.y - pi.y};
          t_end = cross(w, d[i + 1]) / den;
          t_next = cross(w, d[i]) / den;
        }
      }
      MICROCOMP_REQUIRE(t_end > t_start, af + "." + idx("segments", i),
                        "too short for its width and the turns at its ends: its " + sname +
                            " side folds back (side length " + mm(t_end - t_start) + ")");
      if (i == 0) side.push_back(add(pi, scale(d[i], t_start)));
      const bool merged = i + 1 < ns && !step_to && std::abs(cross(d[i], d[i + 1])) <= 1e-12;
      if (!merged) {
        side.push_back(add(pi, scale(d[i], t_end)));
        seg.push_back(i);
        if (step_to) {
          side.push_back(*step_to);
          seg.push_back(i + 1);
        }
      }
      t_start = t_next;
    }
  }
  out.root_right = out.right.front();
  out.root_left = out.left.front();
  out.angle_right = std::atan2(out.root_right.y, out.root_right.x);
  out.angle_left = std::atan2(out.root_left.y, out.root_left.x);
  // Seed: the middle of the last segment's centreline outside the rim (only a
  // one-segment arm rooted inside the plate starts inside it).
  double t0 = 0.0;
  if (ns == 1) {
    const double b = dot(c[0], d[0]), q = dot(c[0], c[0]) - r2 * r2;
    t0 = std::max(0.0, -b + std::sqrt(std::max(0.0, b * b - q)));
  }
  out.seed = add(c[ns - 1], scale(d[ns - 1], 0.5 * (t0 + arm.segments[ns - 1].length)));
  return out;
}

/// The closed ring of one arm, counter-clockwise: right side out to the anchor,
/// anchor cap, left side back, then the rim arc (root interface) from the left
/// crossing back to the right crossing, clockwise along the circle (root_arc:
/// its interior points, right to left).
std::vector<Point2> arm_ring(const ArmOutline& a, const std::vector<Point2>& root_arc) {
  std::vector<Point2> ring = a.right;
  ring.insert(ring.end(), a.left.rbegin(), a.left.rend());
  ring.insert(ring.end(), root_arc.rbegin(), root_arc.rend());
  return ring;
}

struct ValveGeometry {
  std::vector<ArmOutline> arms;
  std::vector<std::vector<Point2>> root_arcs;  // interior points of arc right -> left (ccw)
  std::vector<int> order;                      // arms sorted by the angle of the right crossing
};

/// Validates the planform and builds every outline (so validate and the domain
/// builder share one truth).
ValveGeometry build_valve(const TetheredValvePlanform& v, double boundary_size,
                          const std::string& field) {
  MICROCOMP_REQUIRE(std::isfinite(v.plate_radius) && v.plate_radius > 0.0, field + ".plate_radius",
                    "must be > 0 m, got " + format_number(v.plate_radius));
  MICROCOMP_REQUIRE(std::isfinite(v.seat_hole_radius) && v.seat_hole_radius >= 0.0,
                    field + ".seat_hole_radius",
                    "must be >= 0 m, got " + format_number(v.seat_hole_radius));
  MICROCOMP_REQUIRE(
      v.seat_hole_radius < v.plate_radius, field + ".seat_hole_radius",
      "must be < the plate radius " + mm(v.plate_radius) + ", got " + mm(v.seat_hole_radius));
  MICROCOMP_REQUIRE(!v.arms.empty(), field + ".arms", "needs at least one arm");
  const double r2 = v.plate_radius;
  for (std::size_t k = 0; k < v.arms.size(); ++k) {
    const TetherArm& arm = v.arms[k];
    const std::string af = field + "." + idx("arms", k);
    MICROCOMP_REQUIRE(std::isfinite(arm.root_angle_degrees), af + ".root_angle_degrees",
                      "must be finite");
    MICROCOMP_REQUIRE(std::isfinite(arm.root_radius) && arm.root_radius >= 0.0, af + ".root_radius",
                      "must be >= 0 m (0 = the plate rim), got " + format_number(arm.root_radius));
    MICROCOMP_REQUIRE(arm.root_radius <= r2, af,
                      "does not reach the plate: root radius " + mm(arm.root_radius) +
                          " > plate radius " + mm(r2));
    MICROCOMP_REQUIRE(!arm.segments.empty(), af + ".segments", "needs at least one segment");
    for (std::size_t i = 0; i < arm.segments.size(); ++i) {
      const BeamSegment& s = arm.segments[i];
      const std::string sf = af + "." + idx("segments", i);
      MICROCOMP_REQUIRE(std::isfinite(s.length) && s.length > 0.0, sf + ".length",
                        "must be > 0 m, got " + format_number(s.length));
      MICROCOMP_REQUIRE(std::isfinite(s.width) && s.width > 0.0, sf + ".width",
                        "must be > 0 m, got " + format_number(s.width));
      MICROCOMP_REQUIRE(
          std::isfinite(s.turn_degrees) && s.turn_degrees > -180.0 && s.turn_degrees < 180.0,
          sf + ".turn_degrees", "must be in (-180, 180) deg, got " + format_number(s.turn_degrees));
    }
  }

  ValveGeometry g;
  const double step = circle_step(r2, boundary_size);
  std::vector<std::vector<Point2>> rings;
  for (std::size_t k = 0; k < v.arms.size(); ++k) {
    const std::string af = field + "." + idx("arms", k);
    ArmOutline a = build_arm(v, static_cast<int>(k), field);
    const double sweep = ccw_sweep(a.angle_right, a.angle_left);
    MICROCOMP_REQUIRE(sweep < kPi, af,
                      "its root is wider than half the plate rim (the arm root must face outward)");
    // Every side edge but the first lies outside the plate disc (the first starts
    // on the rim by construction and leaves it); the cap too.
    for (int s = 0; s < 2; ++s) {
      const std::vector<Point2>& side = s ? a.left : a.right;
      const std::vector<int>& seg = s ? a.left_segment : a.right_segment;
      for (std::size_t e = 1; e + 1 < side.size(); ++e) {
        const double dist = distance_to_origin(side[e], side[e + 1]);
        MICROCOMP_REQUIRE(dist > r2, af + "." + idx("segments", seg[e]),
                          std::string("re-enters the plate disc: its ") + (s ? "left" : "right") +
                              " side comes within " + mm(dist) + " of the centre < plate radius " +
                              mm(r2));
      }
    }
    const double dcap = distance_to_origin(a.right.back(), a.left.back());
    MICROCOMP_REQUIRE(dcap > r2, af + "." + idx("segments", v.arms[k].segments.size() - 1),
                      "re-enters the plate disc: the anchor end comes within " + mm(dcap) +
                          " of the centre < plate radius " + mm(r2));
    std::vector<Point2> arc = arc_interior(r2, a.angle_right, sweep, step);
    const std::vector<Point2> ring = arm_ring(a, arc);
    if (const auto hit = ring_self_intersection(ring))
      throw InputError(af, "self-intersects (edges " + std::to_string(hit->first) + " and " +
                               std::to_string(hit->second) + " of its outline)");
    MICROCOMP_REQUIRE(polygon_area(ring) > 0.0, af,
                      "outline is clockwise: the arm turns back across its own root");
    MICROCOMP_REQUIRE(side_of(to_cgal(ring), a.seed) == CGAL::ON_BOUNDED_SIDE, af,
                      "its centreline does not run inside its outline outside the plate");
    g.root_arcs.push_back(std::move(arc));
    g.arms.push_back(std::move(a));
    rings.push_back(ring);
  }
  for (std::size_t j = 1; j < rings.size(); ++j)
    for (std::size_t i = 0; i < j; ++i) {
      const bool overlap = rings_intersect(rings[j], rings[i]).has_value() ||
                           side_of(to_cgal(rings[i]), rings[j][0]) != CGAL::ON_UNBOUNDED_SIDE ||
                           side_of(to_cgal(rings[j]), rings[i][0]) != CGAL::ON_UNBOUNDED_SIDE;
      MICROCOMP_REQUIRE(!overlap, field + "." + idx("arms", j),
                        "overlaps arm " + std::to_string(i));
    }
  g.order.resize(v.arms.size());
  for (std::size_t k = 0; k < g.order.size(); ++k) g.order[k] = static_cast<int>(k);
  std::stable_sort(g.order.begin(), g.order.end(),
                   [&](int a, int b) { return g.arms[a].angle_right < g.arms[b].angle_right; });
  return g;
}

}  // namespace

TetheredValvePlanform TetheredValvePlanform::symmetric(double plate_radius, double seat_hole_radius,
                                                       int count, std::vector<BeamSegment> segments,
                                                       double first_root_angle_degrees) {
  MICROCOMP_REQUIRE(count >= 1, "valve.tether.count", "must be >= 1, got " + std::to_string(count));
  TetheredValvePlanform v;
  v.plate_radius = plate_radius;
  v.seat_hole_radius = seat_hole_radius;
  for (int k = 0; k < count; ++k) {
    TetherArm a;
    a.root_angle_degrees = first_root_angle_degrees + 360.0 * k / count;
    a.segments = segments;
    v.arms.push_back(std::move(a));
  }
  return v;
}

void TetheredValvePlanform::validate(const std::string& field) const {
  build_valve(*this, 0.0, field);
}

std::vector<Point2> arm_centerline(const TetheredValvePlanform& valve, int arm) {
  MICROCOMP_REQUIRE(arm >= 0 && arm < static_cast<int>(valve.arms.size()), "arm",
                    "index " + std::to_string(arm) + " out of range [0, " +
                        std::to_string(valve.arms.size()) + ")");
  const TetherArm& a = valve.arms[arm];
  const double r = a.root_radius > 0.0 ? a.root_radius : valve.plate_radius;
  const double phi = a.root_angle_degrees * kDeg;
  std::vector<Point2> c{{r * std::cos(phi), r * std::sin(phi)}};
  double heading = phi;  // radially outward, then turned by each segment
  for (const BeamSegment& s : a.segments) {
    heading += s.turn_degrees * kDeg;
    c.push_back(add(c.back(), {s.length * std::cos(heading), s.length * std::sin(heading)}));
  }
  return c;
}

namespace {

/// The valve domain and the outlines it was built from (mesh_tethered_valve
/// refines at the outline corners).
std::pair<PlanarDomain, ValveGeometry> valve_domain(const TetheredValvePlanform& valve,
                                                    double boundary_size,
                                                    const std::string& field) {
  MICROCOMP_REQUIRE(std::isfinite(boundary_size) && boundary_size > 0.0, "mesh.boundary_size",
                    "must be > 0 m, got " + format_number(boundary_size));
  ValveGeometry g = build_valve(valve, boundary_size, field);
  const double r1 = valve.seat_hole_radius, r2 = valve.plate_radius;
  const double step = circle_step(r2, boundary_size);

  PlanarDomain d;
  d.add_point({0.0, 0.0});  // the plate centre, a mesh vertex for point loads
  if (r1 > 0.0) {
    const std::vector<Point2> hole = circle_polygon(r1, boundary_size);
    d.add_polygon(hole, std::vector<int>(hole.size(), valve_edges::hole_rim));
  }
  // Outer ring, counter-clockwise: for each arm in angular order, the right side
  // out, the anchor cap, the left side back, then the free rim arc to the next arm.
  std::vector<Point2> ring;
  std::vector<int> tags;
  std::vector<std::pair<int, int>> root_index(valve.arms.size());  // ring index of right, left
  const int na = static_cast<int>(g.order.size());
  for (int o = 0; o < na; ++o) {
    const int k = g.order[o];
    const ArmOutline& a = g.arms[k];
    root_index[k].first = static_cast<int>(ring.size());
    for (const Point2& p : a.right) ring.push_back(p), tags.push_back(valve_edges::arm_side);
    tags.back() = valve_edges::anchor_base + k;  // right end -> left end is the anchor cap
    for (auto it = a.left.rbegin(); it != a.left.rend(); ++it)
      ring.push_back(*it), tags.push_back(valve_edges::arm_side);
    root_index[k].second = static_cast<int>(ring.size()) - 1;
    tags.back() = valve_edges::plate_rim;
    const ArmOutline& next = g.arms[g.order[(o + 1) % na]];
    const double gap = na == 1 ? 2.0 * kPi - ccw_sweep(a.angle_right, a.angle_left)
                               : ccw_sweep(a.angle_left, next.angle_right);
    for (const Point2& p : arc_interior(r2, a.angle_left, gap, step))
      ring.push_back(p), tags.push_back(valve_edges::plate_rim);
  }
  // The arms are pairwise disjoint, so going once round the rim in angular order
  // sweeps exactly one turn: the sum of root arcs and gaps is 2 pi.
  double turn = 0.0;
  for (int o = 0; o < na; ++o) {
    const ArmOutline& a = g.arms[g.order[o]];
    turn += ccw_sweep(a.angle_right, a.angle_left);
    if (na > 1) turn += ccw_sweep(a.angle_left, g.arms[g.order[(o + 1) % na]].angle_right);
  }
  if (na == 1) turn = 2.0 * kPi;
  MICROCOMP_REQUIRE(std::abs(turn - 2.0 * kPi) < 1e-9, field + ".arms",
                    "arm roots overlap along the plate rim");
  if (const auto hit = ring_self_intersection(ring))
    throw InputError(field + ".arms", "the outer outline self-intersects (edges " +
                                          std::to_string(hit->first) + " and " +
                                          std::to_string(hit->second) + ")");
  const int first = d.add_polygon(ring, tags);
  // Rim arcs under the arm roots: interior interfaces between plate and arm.
  for (std::size_t k = 0; k < valve.arms.size(); ++k) {
    int prev = first + root_index[k].first;
    for (const Point2& p : g.root_arcs[k]) {
      const int id = d.add_point(p);
      d.segments.push_back({prev, id, valve_edges::plate_rim});
      prev = id;
    }
    d.segments.push_back({prev, first + root_index[k].second, valve_edges::plate_rim});
  }
  // Seeds: the annulus seed sits midway between the hole polygon (inside r1) and
  // the rim polygon (outside r2 cos(step/2)), clear of both.
  const double r_land = 0.5 * (r1 + r2 * std::cos(0.5 * step));
  if (r1 > 0.0) d.regions.push_back({{0.5 * r1, 0.0}, valve_regions::seat_hole});
  d.regions.push_back({{r_land, 0.0}, valve_regions::seat_land});
  for (std::size_t k = 0; k < valve.arms.size(); ++k)
    d.regions.push_back({g.arms[k].seed, valve_regions::arm_base + static_cast<int>(k)});
  return {std::move(d), std::move(g)};
}

}  // namespace

PlanarDomain tethered_valve_domain(const TetheredValvePlanform& valve, double boundary_size,
                                   const std::string& field) {
  return valve_domain(valve, boundary_size, field).first;
}

TriangleMesh mesh_tethered_valve(const TetheredValvePlanform& valve,
                                 const PlanformMeshOptions& options, const std::string& field) {
  check_mesh_options(options);
  valve.validate(field);  // before the automatic size reads the widths
  double w = std::numeric_limits<double>::max();
  for (const TetherArm& a : valve.arms)
    for (const BeamSegment& s : a.segments) w = std::min(w, s.width);
  const double h = valve_element_size(options, w, valve.plate_radius);
  double arm_area = 0.0;
  for (const TetherArm& a : valve.arms)
    for (const BeamSegment& s : a.segments) arm_area += s.length * s.width;
  check_valve_mesh_budget(options, h, std::numbers::pi * valve.plate_radius * valve.plate_radius,
                          arm_area, w, field);
  const auto [d, g] = valve_domain(valve, h, field);
  std::vector<Point2> refine;  // arm roots and anchor corners
  for (const ArmOutline& a : g.arms)
    refine.insert(refine.end(), {a.root_right, a.root_left, a.right.back(), a.left.back()});
  return triangulate(d, valve_mesh_criteria(options, h, valve.plate_radius, refine));
}

// ---------------------------------------------------------------- concentric discs

PlanarDomain concentric_disc_domain(const std::vector<double>& radii, double boundary_size,
                                    const std::string& field) {
  MICROCOMP_REQUIRE(!radii.empty(), field, "needs at least one radius");
  MICROCOMP_REQUIRE(std::isfinite(boundary_size) && boundary_size > 0.0, "mesh.boundary_size",
                    "must be > 0 m, got " + format_number(boundary_size));
  for (std::size_t k = 0; k < radii.size(); ++k) {
    MICROCOMP_REQUIRE(std::isfinite(radii[k]) && radii[k] > 0.0, idx(field, k),
                      "must be > 0 m, got " + format_number(radii[k]));
    if (k > 0)
      MICROCOMP_REQUIRE(
          radii[k] > radii[k - 1], idx(field, k),
          "radii must increase strictly: " + mm(radii[k]) + " <= " + mm(radii[k - 1]));
  }
  PlanarDomain d;
  d.add_point({0.0, 0.0});  // the centre, a mesh vertex
  for (std::size_t k = 0; k < radii.size(); ++k) {
    const std::vector<Point2> c = circle_polygon(radii[k], boundary_size);
    d.add_polygon(c, std::vector<int>(c.size(), static_cast<int>(k)));
    // Seed between circle k-1 (polygon inside r_(k-1)) and the polygon of circle
    // k (outside r_k cos(step/2)); the centre disc's seed is off the centre vertex.
    const double inner = k == 0 ? 0.0 : radii[k - 1];
    const double outer = radii[k] * std::cos(0.5 * circle_step(radii[k], boundary_size));
    d.regions.push_back({{0.5 * (inner + outer), 0.0}, static_cast<int>(k)});
  }
  return d;
}

TriangleMesh mesh_concentric_discs(const std::vector<double>& radii,
                                   const PlanformMeshOptions& options, const std::string& field) {
  check_mesh_options(options);
  MICROCOMP_REQUIRE(!radii.empty(), field, "needs at least one radius");
  double h = options.element_size;
  if (h == 0.0) {
    // Automatic: 2.5 elements across the thinnest annulus, at least 8 across the outer radius.
    double t = radii[0];
    for (std::size_t k = 1; k < radii.size(); ++k) t = std::min(t, radii[k] - radii[k - 1]);
    h = std::min(t / 2.5, radii.back() / 8.0);
    MICROCOMP_REQUIRE(h > 0.0, field, "radii must be > 0 and increase strictly");
  }
  const PlanarDomain d = concentric_disc_domain(radii, h, field);
  MeshSizeCriteria c;
  c.min_angle_degrees = options.min_angle_degrees;
  c.max_size = h;
  return triangulate(d, c);
}

// ---------------------------------------------------------------- polygon with holes

namespace {

void check_ring(const std::vector<Point2>& ring, const std::string& f) {
  MICROCOMP_REQUIRE(ring.size() >= 3, f,
                    "needs at least 3 vertices, got " + std::to_string(ring.size()));
  for (std::size_t k = 0; k < ring.size(); ++k)
    MICROCOMP_REQUIRE(std::isfinite(ring[k].x) && std::isfinite(ring[k].y), idx(f, k),
                      "must be finite");
  std::vector<int> order(ring.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return ring[a].x < ring[b].x || (ring[a].x == ring[b].x && ring[a].y < ring[b].y);
  });
  for (std::size_t k = 1; k < order.size(); ++k) {
    const Point2 a = ring[order[k - 1]], b = ring[order[k]];
    if (a.x == b.x && a.y == b.y)
      throw InputError(f, "vertex " + std::to_string(std::max(order[k - 1], order[k])) +
                              " repeats vertex " +
                              std::to_string(std::min(order[k - 1], order[k])));
  }
  if (const auto hit = ring_self_intersection(ring))
    throw InputError(f, "self-intersects at edges " + std::to_string(hit->first) + " and " +
                            std::to_string(hit->second));
}

}  // namespace

void PolygonWithHoles::validate(const std::string& field) const {
  check_ring(outer, field + ".outer");
  const std::vector<CPoint> outer_c = to_cgal(outer);
  for (std::size_t h = 0; h < holes.size(); ++h) {
    const std::string hf = field + "." + idx("holes", h);
    check_ring(holes[h], hf);
    if (const auto hit = rings_intersect(holes[h], outer))
      throw InputError(hf, "is not strictly inside the outer ring: its edge " +
                               std::to_string(hit->first) + " meets outer edge " +
                               std::to_string(hit->second));
    MICROCOMP_REQUIRE(side_of(outer_c, holes[h][0]) == CGAL::ON_BOUNDED_SIDE, hf,
                      "is not strictly inside the outer ring");
    for (std::size_t j = 0; j < h; ++j) {
      const bool overlap = rings_intersect(holes[h], holes[j]).has_value() ||
                           side_of(to_cgal(holes[j]), holes[h][0]) != CGAL::ON_UNBOUNDED_SIDE ||
                           side_of(to_cgal(holes[h]), holes[j][0]) != CGAL::ON_UNBOUNDED_SIDE;
      MICROCOMP_REQUIRE(!overlap, hf, "overlaps hole " + std::to_string(j));
    }
  }
}

PlanarDomain polygon_domain(const PolygonWithHoles& polygon, const std::string& field) {
  polygon.validate(field);
  PlanarDomain d;
  d.add_polygon(polygon.outer, std::vector<int>(polygon.outer.size(), polygon.outer_tag));
  for (std::size_t h = 0; h < polygon.holes.size(); ++h)
    d.add_polygon(polygon.holes[h], std::vector<int>(polygon.holes[h].size(),
                                                     polygon.hole_tag_base + static_cast<int>(h)));
  d.regions.push_back({interior_point(polygon), polygon.region_tag});
  return d;
}

TriangleMesh mesh_polygon(const PolygonWithHoles& polygon, const PlanformMeshOptions& options,
                          const std::string& field) {
  check_mesh_options(options);
  const PlanarDomain d = polygon_domain(polygon, field);
  double h = options.element_size;
  if (h == 0.0) {
    // Automatic: a tenth of the bounding-box diagonal of the outer ring.
    double xmin = std::numeric_limits<double>::max(), xmax = -xmin, ymin = xmin, ymax = -xmin;
    for (const Point2& p : polygon.outer) {
      xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
      ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
    }
    h = 0.1 * std::hypot(xmax - xmin, ymax - ymin);
  }
  MeshSizeCriteria c;
  c.min_angle_degrees = options.min_angle_degrees;
  c.max_size = h;
  return triangulate(d, c);
}

// ---------------------------------------------------------------- sub-mesh

SubMesh extract_submesh(const TriangleMesh& mesh, const std::vector<int>& regions) {
  MICROCOMP_REQUIRE(!regions.empty(), "submesh.regions", "needs at least one region tag");
  const std::set<int> wanted(regions.begin(), regions.end());
  std::set<int> present;
  for (int r : mesh.triangle_region)
    if (wanted.count(r)) present.insert(r);
  for (std::size_t k = 0; k < regions.size(); ++k)
    MICROCOMP_REQUIRE(present.count(regions[k]) > 0, idx("submesh.regions", k),
                      "region " + std::to_string(regions[k]) + " has no triangle in the mesh");

  SubMesh sub;
  const int nv = mesh.vertex_count();
  std::vector<int> new_index(nv, -1);
  std::vector<int> kept;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    if (!wanted.count(mesh.triangle_region[t])) continue;
    kept.push_back(t);
    for (int v : mesh.triangles[t]) new_index[v] = 0;
  }
  // Compact numbering in parent order.
  for (int v = 0; v < nv; ++v) {
    if (new_index[v] < 0) continue;
    new_index[v] = static_cast<int>(sub.parent_vertex.size());
    sub.parent_vertex.push_back(v);
    sub.mesh.vertices.push_back(mesh.vertices[v]);
  }
  // Directed edges of the kept (counter-clockwise) triangles: the triangle is to
  // the left of a -> b. An undirected edge seen once is on the sub-mesh boundary.
  std::map<std::pair<int, int>, std::pair<int, int>> edge_use;  // key (min,max) -> (count, a)
  for (int t : kept) {
    const auto& tri = mesh.triangles[t];
    sub.mesh.triangles.push_back({new_index[tri[0]], new_index[tri[1]], new_index[tri[2]]});
    sub.mesh.triangle_region.push_back(mesh.triangle_region[t]);
    for (int i = 0; i < 3; ++i) {
      const int a = new_index[tri[i]], b = new_index[tri[(i + 1) % 3]];
      auto [it, inserted] = edge_use.try_emplace({std::min(a, b), std::max(a, b)}, 0, a);
      ++it->second.first;
    }
  }
  std::set<std::pair<int, int>> tagged;
  for (const TaggedEdge& e : mesh.edges) {
    const int a = new_index[e.a], b = new_index[e.b];
    if (a < 0 || b < 0) continue;
    const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
    auto it = edge_use.find(key);
    if (it == edge_use.end()) continue;  // both ends kept, but the edge is not in the sub-mesh
    TaggedEdge s;
    s.tag = e.tag;
    s.boundary = it->second.first == 1;
    if (s.boundary) {
      // Orient as in the one kept triangle: the sub-mesh lies to the left of a -> b.
      s.a = it->second.second;
      s.b = s.a == key.first ? key.second : key.first;
    } else {
      s.a = a;  // interior interface: the parent's orientation
      s.b = b;
    }
    tagged.insert(key);
    sub.mesh.edges.push_back(s);
  }
  // Boundary edges of the sub-mesh on no tagged parent edge (a cut through the
  // parent's interior): tag -1, in triangle order.
  for (int t = 0; t < sub.mesh.triangle_count(); ++t) {
    const auto& tri = sub.mesh.triangles[t];
    for (int i = 0; i < 3; ++i) {
      const int a = tri[i], b = tri[(i + 1) % 3];
      const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
      if (edge_use.at(key).first != 1 || tagged.count(key)) continue;
      sub.mesh.edges.push_back({a, b, -1, true});
    }
  }
  return sub;
}

namespace {

/// The region tags present in a mesh, ascending.
std::vector<int> present_regions(const TriangleMesh& mesh) {
  std::vector<int> tags(mesh.triangle_region.begin(), mesh.triangle_region.end());
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  return tags;
}

}  // namespace

std::vector<RegionName> valve_region_names(const TriangleMesh& mesh) {
  std::vector<RegionName> names;
  for (int tag : present_regions(mesh)) {
    if (tag == valve_regions::seat_hole)
      names.push_back({tag, "seat_hole"});
    else if (tag == valve_regions::seat_land)
      names.push_back({tag, "seat_land"});
    else if (tag >= valve_regions::arm_base)
      names.push_back({tag, "arm_" + std::to_string(tag - valve_regions::arm_base)});
  }
  return names;
}

std::vector<RegionName> concentric_disc_region_names(const TriangleMesh& mesh) {
  std::vector<RegionName> names;
  for (int tag : present_regions(mesh))
    names.push_back(
        {tag, tag == 0 ? std::string("centre_disc") : "annulus_" + std::to_string(tag)});
  return names;
}

}  // namespace microcomp::meshes
