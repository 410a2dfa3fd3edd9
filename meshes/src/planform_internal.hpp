// Geometry helpers shared by the planform builders (planform.cpp: tethered valve,
// discs, polygons; planform_polygon_valve.cpp: valves given as an outline).
// Private to meshes/src: it pulls in CGAL, which no public header may.
// Intersections and point-in-polygon tests use CGAL's exact predicates, so a
// touching or crossing outline is detected exactly, not within a tolerance.
#pragma once

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "microcomp/meshes/planform.hpp"

namespace microcomp::meshes::planform_detail {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CPoint = Kernel::Point_2;
using CSegment = Kernel::Segment_2;

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDeg = kPi / 180.0;
// Fewest edges on a full circle: the inscribed 48-gon misses (2 pi/48)^2/6 = 0.29 %
// of the disc area, small enough for an automatic coarse mesh.
inline constexpr int kMinCircleEdges = 48;

inline std::string mm(double v) { return format_number(v * 1e3) + " mm"; }
inline std::string um(double v) { return format_number(v * 1e6) + " um"; }
inline std::string idx(const std::string& name, std::size_t k) {
  return name + "[" + std::to_string(k) + "]";
}

inline CPoint cp(Point2 p) { return CPoint(p.x, p.y); }
inline Point2 add(Point2 a, Point2 b) { return {a.x + b.x, a.y + b.y}; }
inline Point2 scale(Point2 a, double s) { return {a.x * s, a.y * s}; }
inline double cross(Point2 a, Point2 b) { return a.x * b.y - a.y * b.x; }
inline double dot(Point2 a, Point2 b) { return a.x * b.x + a.y * b.y; }
inline double norm(Point2 a) { return std::hypot(a.x, a.y); }

inline double distance_to_origin(Point2 a, Point2 b) {
  const Point2 d{b.x - a.x, b.y - a.y};
  const double l2 = dot(d, d);
  const double t = l2 > 0.0 ? std::clamp(-dot(a, d) / l2, 0.0, 1.0) : 0.0;
  return norm(add(a, scale(d, t)));
}

/// Angular step of a polygonised circle of radius r: edges of about
/// boundary_size, at least kMinCircleEdges per full turn.
inline double circle_step(double r, double boundary_size) {
  double step = 2.0 * kPi / kMinCircleEdges;
  if (boundary_size > 0.0) step = std::min(step, boundary_size / r);
  return step;
}

inline std::vector<Point2> circle_polygon(double r, double boundary_size) {
  const int n = static_cast<int>(std::ceil(2.0 * kPi / circle_step(r, boundary_size) - 1e-9));
  std::vector<Point2> p(n);
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * kPi * k / n;
    p[k] = {r * std::cos(a), r * std::sin(a)};
  }
  return p;
}

/// Interior points of the counter-clockwise arc of radius r from angle a0 over
/// sweep (> 0), split into equal pieces of at most `step`; end points excluded.
inline std::vector<Point2> arc_interior(double r, double a0, double sweep, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil(sweep / step - 1e-9)));
  std::vector<Point2> p;
  for (int k = 1; k < n; ++k) {
    const double a = a0 + sweep * k / n;
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return p;
}

inline bool boxes_overlap(Point2 a, Point2 b, Point2 c, Point2 d) {
  return std::max(a.x, b.x) >= std::min(c.x, d.x) && std::max(c.x, d.x) >= std::min(a.x, b.x) &&
         std::max(a.y, b.y) >= std::min(c.y, d.y) && std::max(c.y, d.y) >= std::min(a.y, b.y);
}

inline bool segments_intersect(Point2 a, Point2 b, Point2 c, Point2 d) {
  if (!boxes_overlap(a, b, c, d)) return false;
  return CGAL::do_intersect(CSegment(cp(a), cp(b)), CSegment(cp(c), cp(d)));
}

/// First pair of edges (i, j), i < j, of a closed ring that meet other than at
/// the shared vertex of two neighbours (edge k joins vertex k to k+1 mod n).
/// Neighbours meet improperly when they fold back onto each other.
inline std::optional<std::pair<int, int>> ring_self_intersection(const std::vector<Point2>& ring) {
  const int n = static_cast<int>(ring.size());
  auto v = [&](int k) { return ring[(k % n + n) % n]; };
  for (int i = 0; i < n; ++i) {
    // Neighbours i, i+1 share v(i+1): they overlap iff collinear and folding back.
    const Point2 a = v(i), m = v(i + 1), b = v(i + 2);
    if (CGAL::orientation(cp(a), cp(m), cp(b)) == CGAL::COLLINEAR &&
        dot({a.x - m.x, a.y - m.y}, {b.x - m.x, b.y - m.y}) > 0.0)
      return std::make_pair(std::min(i, (i + 1) % n), std::max(i, (i + 1) % n));
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through vertex 0
      if (segments_intersect(v(i), v(i + 1), v(j), v(j + 1))) return std::make_pair(i, j);
    }
  return std::nullopt;
}

/// Exact point-in-polygon test against a simple ring.
inline CGAL::Bounded_side side_of(const std::vector<CPoint>& ring, Point2 p) {
  return CGAL::bounded_side_2(ring.begin(), ring.end(), cp(p), Kernel());
}

inline std::vector<CPoint> to_cgal(const std::vector<Point2>& ring) {
  std::vector<CPoint> c;
  c.reserve(ring.size());
  for (const Point2& p : ring) c.push_back(cp(p));
  return c;
}

/// First pair (i, j) of an edge of ring a and an edge of ring b that intersect.
inline std::optional<std::pair<int, int>> rings_intersect(const std::vector<Point2>& a,
                                                          const std::vector<Point2>& b) {
  const int na = static_cast<int>(a.size()), nb = static_cast<int>(b.size());
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j)
      if (segments_intersect(a[i], a[(i + 1) % na], b[j], b[(j + 1) % nb]))
        return std::make_pair(i, j);
  return std::nullopt;
}

inline double polygon_area(const std::vector<Point2>& ring) {
  double a = 0.0;
  for (std::size_t k = 0; k < ring.size(); ++k) a += cross(ring[k], ring[(k + 1) % ring.size()]);
  return 0.5 * a;
}

inline void check_mesh_options(const PlanformMeshOptions& o) {
  MICROCOMP_REQUIRE(std::isfinite(o.element_size) && o.element_size >= 0.0, "mesh.element_size",
                    "must be >= 0 m (0 = automatic), got " + format_number(o.element_size));
  MICROCOMP_REQUIRE(o.refine_fraction > 0.0 && o.refine_fraction <= 1.0, "mesh.refine_fraction",
                    "must be in (0, 1], got " + format_number(o.refine_fraction));
  MICROCOMP_REQUIRE(std::isfinite(o.refine_growth) && o.refine_growth >= 0.0, "mesh.refine_growth",
                    "must be >= 0, got " + format_number(o.refine_growth));
  MICROCOMP_REQUIRE(
      std::isfinite(o.plate_element_size) && o.plate_element_size >= 0.0, "mesh.plate_element_size",
      "must be >= 0 m (0 = element_size), got " + format_number(o.plate_element_size));
  MICROCOMP_REQUIRE(std::isfinite(o.elements_across_arm) && o.elements_across_arm > 0.0,
                    "mesh.elements_across_arm",
                    "must be > 0, got " + format_number(o.elements_across_arm));
  MICROCOMP_REQUIRE(std::isfinite(o.elements_across_radius) && o.elements_across_radius > 0.0,
                    "mesh.elements_across_radius",
                    "must be > 0, got " + format_number(o.elements_across_radius));
}

/// The valve meshers' element size: options.element_size, or automatically
/// elements_across_arm across the narrowest arm and at least elements_across_radius
/// across the plate radius.
inline double valve_element_size(const PlanformMeshOptions& o, double narrowest_width,
                                 double plate_radius) {
  return o.element_size > 0.0 ? o.element_size
                              : std::min(narrowest_width / o.elements_across_arm,
                                         plate_radius / o.elements_across_radius);
}

/// Meshing budget of a valve planform: beyond it, meshing alone takes tens of
/// seconds and gigabytes (and no structural model of it fits the solve budget).
constexpr double kMaxValveTriangles = 2.0e6;
/// Triangles of a refined valve mesh per triangle of a uniform one of the same
/// element size over the same area: the refinement at arm roots and anchors
/// and the narrow arms roughly double the count (2.2 to 2.4 on the built-in
/// valve at 65 and 20 um).
constexpr double kRefinementFactor = 2.5;

/// Refuses, before any point is placed, a valve mesh whose estimated triangle
/// count (kRefinementFactor x area over equilateral triangles of side h, with
/// the disc at plate_element_size if given) exceeds kMaxValveTriangles.
/// disc_area: the plate disc; arm_area: the rest of the planform, m^2.
inline void check_valve_mesh_budget(const PlanformMeshOptions& o, double h, double disc_area,
                                    double arm_area, double narrowest_width,
                                    const std::string& field) {
  auto triangle = [](double side) { return std::sqrt(3.0) / 4.0 * side * side; };
  const double disc_h = o.plate_element_size > 0.0 ? o.plate_element_size : h;
  const double estimate =
      kRefinementFactor * (disc_area / triangle(disc_h) + arm_area / triangle(h));
  if (!(estimate > kMaxValveTriangles)) return;
  const std::string why = o.element_size > 0.0
                              ? "element size " + um(h)
                              : "the automatic element size " + um(h) + " (the narrowest arm, " +
                                    um(narrowest_width) + " wide, / 2.5)";
  throw InputError(o.element_size > 0.0 ? field + ".mesh_size" : field,
                   "a mesh at " + why + " would have about " + format_number(estimate) +
                       " triangles, more than the budget of " + format_number(kMaxValveTriangles) +
                       ": give a larger mesh_size or wider arms");
}

/// Refinement criteria of a valve mesh of element size h, refined to
/// refine_fraction * h at each point (arm roots, anchor corners).
/// On the plate disc (r < plate_radius) the bound is o.plate_element_size if given.
inline MeshSizeCriteria valve_mesh_criteria(const PlanformMeshOptions& o, double h,
                                            double plate_radius,
                                            const std::vector<Point2>& refine_points) {
  MeshSizeCriteria c;
  c.min_angle_degrees = o.min_angle_degrees;
  c.max_size = std::max(h, o.plate_element_size);
  if (o.plate_element_size > 0.0) {
    const double disc = o.plate_element_size;
    c.size_field = [h, disc, plate_radius](Point2 p) {
      return std::hypot(p.x, p.y) < plate_radius ? disc : h;
    };
  }
  for (Point2 p : refine_points)
    c.refine_near.push_back({p, o.refine_fraction * h, o.refine_growth});
  return c;
}

/// Counter-clockwise angle from `from` to `to`, rad, in [0, 2 pi).
inline double ccw_sweep(double from, double to) {
  double s = std::fmod(to - from, 2.0 * kPi);
  if (s < 0.0) s += 2.0 * kPi;
  return s;
}

/// Interior point of the polygon with holes: the centroid of the largest
/// triangle of a constrained triangulation of its rings whose nesting depth
/// (number of rings crossed from outside) is odd, i.e. inside outer, outside holes.
inline Point2 interior_point(const PolygonWithHoles& p) {
  using Fb = CGAL::Triangulation_face_base_with_info_2<
      int, Kernel, CGAL::Constrained_triangulation_face_base_2<Kernel>>;
  using Tds = CGAL::Triangulation_data_structure_2<CGAL::Triangulation_vertex_base_2<Kernel>, Fb>;
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
  Cdt cdt;
  auto insert_ring = [&](const std::vector<Point2>& r) {
    for (std::size_t k = 0; k < r.size(); ++k)
      cdt.insert_constraint(cp(r[k]), cp(r[(k + 1) % r.size()]));
  };
  insert_ring(p.outer);
  for (const auto& h : p.holes) insert_ring(h);
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::deque<std::pair<Cdt::Face_handle, int>> queue{{cdt.infinite_face(), 0}};
  // Breadth-first over depths: faces reached without crossing a constraint get
  // the same depth; crossing one adds 1.
  while (!queue.empty()) {
    auto [start, depth] = queue.front();
    queue.pop_front();
    if (start->info() != -1) continue;
    std::deque<Cdt::Face_handle> same{start};
    start->info() = depth;
    while (!same.empty()) {
      const Cdt::Face_handle f = same.front();
      same.pop_front();
      for (int i = 0; i < 3; ++i) {
        const Cdt::Face_handle n = f->neighbor(i);
        if (n->info() != -1) continue;
        if (cdt.is_constrained(Cdt::Edge(f, i))) {
          queue.push_back({n, depth + 1});
        } else {
          n->info() = depth;
          same.push_back(n);
        }
      }
    }
  }
  double best = -1.0;
  Point2 seed;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() % 2 != 1) continue;
    const CPoint a = f->vertex(0)->point(), b = f->vertex(1)->point(), c = f->vertex(2)->point();
    const double area = std::abs(CGAL::to_double(CGAL::area(a, b, c)));
    if (area > best) {
      best = area;
      seed = {(a.x() + b.x() + c.x()) / 3.0, (a.y() + b.y() + c.y()) / 3.0};
    }
  }
  return seed;
}
}  // namespace microcomp::meshes::planform_detail
