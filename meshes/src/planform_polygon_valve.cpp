// Valves given as an outline polygon (PolygonValvePlanform): the outline is split
// into the plate disc (bounded by the rim chords of the outline and the root arcs of
// r2 under the arms) and the arms (the chains of outline edges outside the disc),
// and tagged exactly as the tethered builder tags its planform (valve_regions,
// valve_edges), so fem/ and cfd/ treat both the same. The geometry helpers
// (circles, exact intersection predicates, region seeds) are the tethered builder's,
// from planform_internal.hpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/planform.hpp"
#include "planform_internal.hpp"

namespace microcomp::meshes {
namespace {

using namespace planform_detail;  // NOLINT(google-build-using-namespace): private helpers

// A vertex within kRimTolerance * r2 of the rim circle lies on it: CAD exports round
// coordinates (4 decimals in mm: 0.05 um, 6e-5 of a 0.8 mm radius), and computed
// crossing points carry round-off of ~1e-16 r2. 80 nm on the default plate is far
// below any feature of the valve. No other outline point may come closer to the centre
// than r2 (1 - kRimTolerance), nor an arm edge touch the rim within it.
constexpr double kRimTolerance = 1e-4;
// Longest rim chord: 30 deg. A chord of angle theta misses (theta - sin theta) /
// theta = theta^2 / 6 = 4.6 % of its sector's area at 30 deg; anything longer is not
// a polygonised circle but a cut through the disc.
constexpr double kMaxRimChord = kPi / 6.0;

/// One arm: a chain of outline edges outside the disc between two rim vertices.
struct OutlineArm {
  int root_right = 0;  // ccw ring vertex where the arm leaves the rim (the chain starts)
  int root_left = 0;   // ccw ring vertex where it comes back (the chain ends)
  double angle_right = 0.0, sweep = 0.0;  // polar angle of root_right and the root arc, rad
  double root_angle = 0.0;                // middle of the root arc, in [0, 2 pi)
  std::vector<Point2> chain;              // outline vertices root_right .. root_left, ccw
  std::vector<Point2> ring;               // arm ring, ccw: the chain, then the root arc back
  std::vector<int> holes;                 // outline holes inside this arm
  std::vector<int> anchored;              // ccw ring edges anchored
  double width = 0.0;                     // narrowest-width estimate, m (automatic size)
  std::string name;                       // "arm 1 (outline edges 12..19)"
};

struct OutlineValve {
  std::vector<Point2> ring;       // outer ring, counter-clockwise
  std::vector<int> original;      // user index of ccw ring edge j
  std::vector<int> edge_arm;      // arm of ccw ring edge j, -1 for a rim chord
  std::vector<OutlineArm> arms;   // numbered by root angle
  double rim_inner_radius = 0.0;  // closest approach of the rim chords to the centre, m
};

double degrees(double rad) { return rad / kDeg; }

/// The closed ring of one arm, counter-clockwise: its outline chain out and back,
/// then the root arc of r2 (split into pieces of at most `step`) back to the start.
std::vector<Point2> arm_ring(const OutlineArm& a, double r2, double step) {
  std::vector<Point2> ring = a.chain;
  const std::vector<Point2> arc = arc_interior(r2, a.angle_right, a.sweep, step);
  ring.insert(ring.end(), arc.rbegin(), arc.rend());
  return ring;
}

/// Validates the outline valve and splits it into disc and arms (validate and the
/// domain builder share this one truth).
// The anchored-edge list: not empty, every index an outer edge, no repeats.
void check_anchored_edge_list(const std::vector<int>& anchored, int n, const std::string& af) {
  MICROCOMP_REQUIRE(!anchored.empty(), af, "needs at least one anchored (clamped) outer edge");
  for (std::size_t i = 0; i < anchored.size(); ++i) {
    const int e = anchored[i];
    MICROCOMP_REQUIRE(e >= 0 && e < n, idx(af, i),
                      "edge " + std::to_string(e) + " out of range [0, " + std::to_string(n) +
                          ") of the outer ring");
    for (std::size_t j = 0; j < i; ++j)
      MICROCOMP_REQUIRE(
          anchored[j] != e, idx(af, i),
          "edge " + std::to_string(e) + " repeats anchored_edges[" + std::to_string(j) + "]");
  }
}

// Numbers the arms by the polar angle of their root, marks each outline edge with its
// arm, and closes each arm's ring by the coarsest root arc (for containment, seeds and
// the width estimate).
void number_arms(std::vector<OutlineArm>& arms, OutlineValve& g, double r2) {
  const int n = static_cast<int>(g.ring.size());
  std::stable_sort(arms.begin(), arms.end(), [](const OutlineArm& a, const OutlineArm& b) {
    return a.root_angle < b.root_angle;
  });
  // Arm rings (closed by the coarsest root arc, for containment and seeds).
  const double coarse_step = circle_step(r2, 0.0);
  for (std::size_t k = 0; k < arms.size(); ++k) {
    OutlineArm& a = arms[k];
    a.name = "arm " + std::to_string(k) + " " + a.name;
    for (int j = a.root_right; j != a.root_left; j = (j + 1) % n)
      g.edge_arm[j] = static_cast<int>(k);
    a.ring = arm_ring(a, r2, coarse_step);
    double perimeter = 0.0;
    for (std::size_t i = 0; i < a.ring.size(); ++i) {
      const Point2 p = a.ring[i], q = a.ring[(i + 1) % a.ring.size()];
      perimeter += norm({q.x - p.x, q.y - p.y});
    }
    const Point2 pr = g.ring[a.root_right], pl = g.ring[a.root_left];
    // 2 A / P = w L / (L + w) for a w x L strip; the root chord is w for a straight root.
    a.width = std::min(norm({pl.x - pr.x, pl.y - pr.y}), 2.0 * polygon_area(a.ring) / perimeter);
  }
}

// Holes: supported in the arms only; each goes to the arm that contains it.
void place_holes(const std::vector<std::vector<Point2>>& holes, double r2, double tol,
                 const std::string& of, std::vector<OutlineArm>& arms) {
  for (std::size_t h = 0; h < holes.size(); ++h) {
    const std::vector<Point2>& hole = holes[h];
    const std::string hf = of + "." + idx("holes", h);
    for (std::size_t i = 0; i < hole.size(); ++i) {
      const double d = distance_to_origin(hole[i], hole[(i + 1) % hole.size()]);
      MICROCOMP_REQUIRE(d > r2 + tol, hf,
                        "cuts into the plate disc at its edge " + std::to_string(i) +
                            " (it comes within " + mm(d) +
                            " of the centre): holes are supported in the arms only, outside r2");
    }
    MICROCOMP_REQUIRE(side_of(to_cgal(hole), {0.0, 0.0}) == CGAL::ON_UNBOUNDED_SIDE, hf,
                      "surrounds the plate disc: holes are supported in the arms only");
    bool placed = false;
    for (OutlineArm& a : arms) {
      if (side_of(to_cgal(a.ring), hole[0]) != CGAL::ON_BOUNDED_SIDE) continue;
      a.holes.push_back(static_cast<int>(h));
      placed = true;
      break;
    }
    MICROCOMP_REQUIRE(placed, hf, "lies in no arm (between the plate rim and the root arcs)");
  }
}

// Anchors: on arms, at least one per arm (user edge e is ccw edge e or n - 1 - e).
void assign_anchors(const std::vector<int>& anchored, bool ccw, const std::vector<char>& rim,
                    const std::string& af, const OutlineValve& g, std::vector<OutlineArm>& arms) {
  const int n = static_cast<int>(g.ring.size());
  for (std::size_t i = 0; i < anchored.size(); ++i) {
    const int e = anchored[i];
    const int j = ccw ? e : n - 1 - e;
    MICROCOMP_REQUIRE(!rim[j], idx(af, i),
                      "edge " + std::to_string(e) +
                          " lies on the plate rim (a chord of r2 between the arms), not on an arm");
    arms[g.edge_arm[j]].anchored.push_back(j);
  }
  for (const OutlineArm& a : arms)
    MICROCOMP_REQUIRE(!a.anchored.empty(), af,
                      a.name + " has no anchored edge: every arm must be clamped (root at " +
                          format_number(degrees(a.root_angle)) + " deg)");
}

/// The arms of the counter-clockwise ring: maximal chains of non-rim edges, each
/// from a rim vertex out and back; adds each root's sweep to `turn`.
std::vector<OutlineArm> trace_arms(const OutlineValve& g, const std::vector<char>& rim, bool ccw,
                                   const std::string& of, double& turn) {
  const int n = static_cast<int>(g.ring.size());
  std::vector<OutlineArm> arms;
  for (int s = 0; s < n; ++s) {
    if (rim[s] || !rim[(s - 1 + n) % n]) continue;  // s starts a chain
    OutlineArm a;
    a.root_right = s;
    int e = s;
    while (!rim[(e + 1) % n]) e = (e + 1) % n;
    a.root_left = (e + 1) % n;
    const Point2 pr = g.ring[a.root_right], pl = g.ring[a.root_left];
    a.angle_right = std::atan2(pr.y, pr.x);
    a.sweep = ccw_sweep(a.angle_right, std::atan2(pl.y, pl.x));
    a.root_angle = std::fmod(a.angle_right + 0.5 * a.sweep + 2.0 * kPi, 2.0 * kPi);
    const int first = ccw ? g.original[s] : g.original[e];
    const int last = ccw ? g.original[e] : g.original[s];
    a.name = "(outline edges " + std::to_string(first) + ".." + std::to_string(last) + ")";
    MICROCOMP_REQUIRE(
        a.sweep > 0.0 && a.sweep < kPi, of,
        "the arm " + a.name + " has a root spanning " + format_number(degrees(a.sweep)) +
            " deg of the rim; it must be in (0, 180) deg (the arm root must face outward)");
    turn += a.sweep;
    for (int j = s;; j = (j + 1) % n) {
      a.chain.push_back(g.ring[j]);
      if (j == a.root_left) break;
    }
    arms.push_back(std::move(a));
  }
  return arms;
}

OutlineValve build_outline_valve(const PolygonValvePlanform& v, const std::string& field) {
  const double r2 = v.plate_radius, r1 = v.seat_hole_radius;
  MICROCOMP_REQUIRE(std::isfinite(r2) && r2 > 0.0, field + ".plate_radius",
                    "must be > 0 m, got " + format_number(r2));
  MICROCOMP_REQUIRE(std::isfinite(r1) && r1 >= 0.0, field + ".seat_hole_radius",
                    "must be >= 0 m, got " + format_number(r1));
  MICROCOMP_REQUIRE(r1 < r2, field + ".seat_hole_radius",
                    "must be < the plate radius " + mm(r2) + ", got " + mm(r1));
  const std::string of = field + ".outline";
  v.outline.validate(of);
  const std::vector<Point2>& outer = v.outline.outer;
  const int n = static_cast<int>(outer.size());
  const std::string af = field + ".anchored_edges";
  check_anchored_edge_list(v.anchored_edges, n, af);

  // Work on the counter-clockwise ring (the disc to the left of every edge); ccw edge
  // j is user edge original[j], ccw vertex j user vertex (ccw ? j : (n - j) mod n).
  OutlineValve g;
  const bool ccw = polygon_area(outer) > 0.0;
  g.ring.resize(n);
  g.original.resize(n);
  for (int j = 0; j < n; ++j) {
    g.ring[j] = ccw ? outer[j] : outer[(n - j) % n];
    g.original[j] = ccw ? j : n - 1 - j;
  }
  auto vertex_name = [&](int j) { return "vertex " + std::to_string(ccw ? j : (n - j) % n); };
  auto edge_name = [&](int j) { return "edge " + std::to_string(g.original[j]); };
  auto at = [&](int j) { return g.ring[(j % n + n) % n]; };

  const double tol = kRimTolerance * r2;
  std::vector<char> on_rim(n), rim(n);
  for (int j = 0; j < n; ++j) on_rim[j] = std::abs(norm(g.ring[j]) - r2) <= tol;
  g.rim_inner_radius = r2;
  double turn = 0.0;  // angle swept round the centre by the rim chords and the root arcs
  for (int j = 0; j < n; ++j) {
    const Point2 a = at(j), b = at(j + 1);
    if (on_rim[j] && on_rim[(j + 1) % n]) {
      // Both ends on the circle: a chord of the polygonised rim, which must run
      // counter-clockwise round the disc and stay short.
      const double span = std::atan2(cross(a, b), dot(a, b));
      MICROCOMP_REQUIRE(
          span > 0.0 && span <= kMaxRimChord, of,
          "cuts into the plate disc at " + edge_name(j) + ": it joins two rim vertices " +
              format_number(degrees(span)) + " deg apart (a rim chord spans (0, " +
              format_number(degrees(kMaxRimChord)) + "] deg counter-clockwise round the disc)");
      rim[j] = 1;
      turn += span;
      g.rim_inner_radius = std::min(g.rim_inner_radius, distance_to_origin(a, b));
      continue;
    }
    const double d = distance_to_origin(a, b);
    MICROCOMP_REQUIRE(d >= r2 - tol, of,
                      "cuts into the plate disc at " + edge_name(j) + ": it comes within " + mm(d) +
                          " of the centre, inside the plate radius " + mm(r2));
    // An arm edge may reach the rim only at its ends (the root crossings).
    MICROCOMP_REQUIRE(on_rim[j] || on_rim[(j + 1) % n] || d > r2 + tol, of,
                      "touches the plate rim at " + edge_name(j) + " (it comes within " + mm(d) +
                          " of the centre): an arm must leave the rim at a vertex on r2");
  }
  const bool any_rim = std::any_of(rim.begin(), rim.end(), [](char c) { return c != 0; });
  const bool all_rim = std::all_of(rim.begin(), rim.end(), [](char c) { return c != 0; });
  MICROCOMP_REQUIRE(
      any_rim, of,
      "no edge follows the plate rim r = " + mm(r2) +
          ": between the arms the outline must run along the rim circle, its vertices on r2");
  MICROCOMP_REQUIRE(!all_rim, of, "has no arm: every outer edge lies on the plate rim");
  for (int j = 0; j < n; ++j)
    MICROCOMP_REQUIRE(!on_rim[j] || rim[j] || rim[(j - 1 + n) % n], of,
                      "touches the plate rim at " + vertex_name(j) +
                          " between two arm edges: arms must not meet the rim or each other there");

  // Arms: maximal chains of non-rim edges, each from a rim vertex out and back.
  g.edge_arm.assign(n, -1);
  std::vector<OutlineArm> arms = trace_arms(g, rim, ccw, of, turn);
  // The disc is whole iff going once round the outline sweeps the rim exactly once.
  MICROCOMP_REQUIRE(
      std::abs(turn - 2.0 * kPi) < 1e-9, of,
      "does not go round the plate rim exactly once (the rim chords and arm roots sweep " +
          format_number(degrees(turn)) + " deg)");
  MICROCOMP_REQUIRE(side_of(to_cgal(outer), {0.0, 0.0}) == CGAL::ON_BOUNDED_SIDE, of,
                    "does not contain the plate centre");

  number_arms(arms, g, r2);
  const double coarse_step = circle_step(r2, 0.0);

  place_holes(v.outline.holes, r2, tol, of, arms);

  assign_anchors(v.anchored_edges, ccw, rim, af, g, arms);

  // The hole circle (an inscribed polygon, inside r1) must clear the disc polygon:
  // the rim chords and the root-arc chords (>= r2 cos(step / 2), coarsest step).
  const double inner = std::min(g.rim_inner_radius, r2 * std::cos(0.5 * coarse_step));
  MICROCOMP_REQUIRE(
      r1 < inner, field + ".seat_hole_radius",
      "must lie inside the plate rim polygon: " + mm(r1) + " >= its inner radius " + mm(inner));
  g.rim_inner_radius = inner;
  g.arms = std::move(arms);
  return g;
}

// The domain of an already built (validated) outline valve g.
std::pair<PlanarDomain, OutlineValve> outline_valve_domain(const PolygonValvePlanform& valve,
                                                           OutlineValve g, double boundary_size) {
  MICROCOMP_REQUIRE(std::isfinite(boundary_size) && boundary_size > 0.0, "mesh.boundary_size",
                    "must be > 0 m, got " + format_number(boundary_size));
  const double r1 = valve.seat_hole_radius, r2 = valve.plate_radius;
  const double step = circle_step(r2, boundary_size);
  const int n = static_cast<int>(g.ring.size());

  PlanarDomain d;
  d.add_point({0.0, 0.0});  // the plate centre, a mesh vertex for point loads
  if (r1 > 0.0) {
    const std::vector<Point2> hole = circle_polygon(r1, boundary_size);
    d.add_polygon(hole, std::vector<int>(hole.size(), valve_edges::hole_rim));
  }
  std::vector<int> tags(n, valve_edges::plate_rim);
  for (int j = 0; j < n; ++j)
    if (g.edge_arm[j] >= 0) tags[j] = valve_edges::arm_side;
  for (std::size_t k = 0; k < g.arms.size(); ++k)
    for (int j : g.arms[k].anchored) tags[j] = valve_edges::anchor_base + static_cast<int>(k);
  const int first = d.add_polygon(g.ring, tags);
  // Rim arcs under the arm roots: interior interfaces between plate and arm, with
  // vertices exactly on the two root crossings (they are outline vertices).
  for (const OutlineArm& a : g.arms) {
    int prev = first + a.root_right;
    for (const Point2& p : arc_interior(r2, a.angle_right, a.sweep, step)) {
      const int id = d.add_point(p);
      d.segments.push_back({prev, id, valve_edges::plate_rim});
      prev = id;
    }
    d.segments.push_back({prev, first + a.root_left, valve_edges::plate_rim});
  }
  for (const std::vector<Point2>& hole : valve.outline.holes)
    d.add_polygon(hole, std::vector<int>(hole.size(), valve_edges::arm_side));
  // Seeds: the land seed midway between the hole polygon (inside r1) and the disc
  // polygon (outside rim_inner_radius; the disc is star-shaped about the centre).
  const double r_land = 0.5 * (r1 + std::min(g.rim_inner_radius, r2 * std::cos(0.5 * step)));
  if (r1 > 0.0) d.regions.push_back({{0.5 * r1, 0.0}, valve_regions::seat_hole});
  d.regions.push_back({{r_land, 0.0}, valve_regions::seat_land});
  for (std::size_t k = 0; k < g.arms.size(); ++k) {
    PolygonWithHoles arm;  // the arm region exactly as meshed: the root arc at `step`
    arm.outer = arm_ring(g.arms[k], r2, step);
    for (int h : g.arms[k].holes) arm.holes.push_back(valve.outline.holes[h]);
    d.regions.push_back({interior_point(arm), valve_regions::arm_base + static_cast<int>(k)});
  }
  return {std::move(d), std::move(g)};
}

// The centreline of a pair of parallel side edges: a point on it (the midpoint of
// any two points, one on each line) and the common direction.
struct Midline {
  Point2 point, direction;
};

// Where a point p + s d of the line meets the line q + t e (they are not parallel).
Point2 line_intersection(Point2 p, Point2 d, Point2 q, Point2 e) {
  const double s = cross(add(q, scale(p, -1.0)), e) / cross(d, e);
  return add(p, scale(d, s));
}

double heading_change_degrees(Point2 from, Point2 to) {
  return degrees(std::atan2(cross(from, to), dot(from, to)));
}

// One arm as a chain of beams, or nothing when its sides do not pair up.
std::optional<TetherArm> arm_chain(const OutlineArm& a, int ring_size, double r2) {
  constexpr double kParallel = 2e-3;  // rad: CAD rounding, 0.05 um on a 25 um edge
  if (!a.holes.empty() || a.anchored.size() != 1) return std::nullopt;
  const std::vector<Point2>& chain = a.chain;
  const int cap = (a.anchored.front() - a.root_right + ring_size) % ring_size;  // its start
  const int edges = cap;  // side edges per side
  if (edges < 1 || static_cast<int>(chain.size()) != 2 * edges + 2) return std::nullopt;
  const auto right = [&](int i) { return chain[i]; };
  const auto left = [&](int i) { return chain[chain.size() - 1 - i]; };
  std::vector<Midline> lines;
  std::vector<double> widths;
  for (int i = 0; i < edges; ++i) {
    const Point2 dr = add(right(i + 1), scale(right(i), -1.0));
    const Point2 dl = add(left(i + 1), scale(left(i), -1.0));
    const double lr = norm(dr), ll = norm(dl);
    if (lr <= 0.0 || ll <= 0.0) return std::nullopt;
    const Point2 ur = scale(dr, 1.0 / lr), ul = scale(dl, 1.0 / ll);
    if (std::abs(cross(ur, ul)) > kParallel || dot(ur, ul) <= 0.0) return std::nullopt;
    const Point2 u = scale(add(ur, ul), 1.0 / norm(add(ur, ul)));
    // Width: the left edge's two ends from the right edge's line, averaged.
    widths.push_back(0.5 * std::abs(cross(u, add(left(i), scale(right(i), -1.0))) +
                                    cross(u, add(left(i + 1), scale(right(i), -1.0)))));
    lines.push_back({scale(add(right(i), left(i)), 0.5), u});
  }
  // Joints: the root on r2 (the root of |m + t u| = r2 nearest to m), the midline
  // crossings, the anchored edge.
  std::vector<Point2> joints;
  const Midline& first = lines.front();
  const double b = dot(first.point, first.direction);
  const double q = dot(first.point, first.point) - r2 * r2;
  if (b * b - q < 0.0) return std::nullopt;
  const double t0 = std::abs(-b + std::sqrt(b * b - q)) < std::abs(-b - std::sqrt(b * b - q))
                        ? -b + std::sqrt(b * b - q)
                        : -b - std::sqrt(b * b - q);
  joints.push_back(add(first.point, scale(first.direction, t0)));
  for (int i = 1; i < edges; ++i) {
    const Midline &m0 = lines[i - 1], &m1 = lines[i];
    if (std::abs(cross(m0.direction, m1.direction)) < 1e-9) return std::nullopt;
    joints.push_back(line_intersection(m0.point, m0.direction, m1.point, m1.direction));
  }
  const Point2 cap_dir = add(left(edges), scale(right(edges), -1.0));
  joints.push_back(
      line_intersection(lines.back().point, lines.back().direction, right(edges), cap_dir));
  TetherArm arm;
  arm.root_angle_degrees = degrees(std::atan2(joints.front().y, joints.front().x));
  Point2 heading = scale(joints.front(), 1.0 / norm(joints.front()));  // radially out
  for (int i = 0; i < edges; ++i) {
    const Point2 d = add(joints[i + 1], scale(joints[i], -1.0));
    if (dot(d, lines[i].direction) <= 0.0) return std::nullopt;  // a side folds back
    arm.segments.push_back({norm(d), widths[i], heading_change_degrees(heading, d)});
    heading = d;
  }
  return arm;
}

}  // namespace

std::optional<std::vector<TetherArm>> outline_arm_chains(const PolygonValvePlanform& valve,
                                                         const std::string& field) {
  const OutlineValve g = build_outline_valve(valve, field);
  std::vector<TetherArm> arms;
  for (const OutlineArm& a : g.arms) {
    std::optional<TetherArm> arm =
        arm_chain(a, static_cast<int>(g.ring.size()), valve.plate_radius);
    if (!arm) return std::nullopt;
    arms.push_back(std::move(*arm));
  }
  return arms;
}

void PolygonValvePlanform::validate(const std::string& field) const {
  build_outline_valve(*this, field);
}

PlanarDomain polygon_valve_domain(const PolygonValvePlanform& valve, double boundary_size,
                                  const std::string& field) {
  return outline_valve_domain(valve, build_outline_valve(valve, field), boundary_size).first;
}

TriangleMesh mesh_polygon_valve(const PolygonValvePlanform& valve,
                                const PlanformMeshOptions& options, const std::string& field) {
  check_mesh_options(options);
  OutlineValve outline = build_outline_valve(valve, field);  // once: validates, finds the arms
  double w = std::numeric_limits<double>::max();
  for (const OutlineArm& a : outline.arms) w = std::min(w, a.width);
  const double h = valve_element_size(options, w, valve.plate_radius);
  double area = std::abs(polygon_area(valve.outline.outer));
  for (const auto& hole : valve.outline.holes) area -= std::abs(polygon_area(hole));
  const double disc = std::numbers::pi * valve.plate_radius * valve.plate_radius;
  check_valve_mesh_budget(options, h, disc, std::max(area - disc, 0.0), w, field);
  const auto [d, g] = outline_valve_domain(valve, std::move(outline), h);
  const int n = static_cast<int>(g.ring.size());
  std::vector<Point2> refine;  // arm roots and anchor corners
  for (const OutlineArm& a : g.arms) {
    refine.push_back(g.ring[a.root_right]);
    refine.push_back(g.ring[a.root_left]);
    std::set<int> corners;  // anchored edges may share an end
    for (int j : a.anchored) corners.insert(j), corners.insert((j + 1) % n);
    for (int j : corners) refine.push_back(g.ring[j]);
  }
  return triangulate(d, valve_mesh_criteria(options, h, valve.plate_radius, refine));
}

}  // namespace microcomp::meshes
