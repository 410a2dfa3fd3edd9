// Constrained Delaunay triangulation and Delaunay refinement of a PlanarDomain
// with CGAL Mesh_2. CGAL stays inside this file (it is slow to compile and must
// not leak into public headers).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace microcomp::meshes {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase =
    CGAL::Triangulation_vertex_base_with_info_2<int, Kernel,
                                                CGAL::Delaunay_mesh_vertex_base_2<Kernel>>;
using FaceBase = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using CgalPoint = Kernel::Point_2;
using SizeFunction = std::function<double(double, double)>;

// Delaunay_mesh_size_criteria_2 with the size bound evaluated at each triangle's
// centroid instead of one constant: a triangle is imperatively bad if its longest
// edge exceeds the local size, bad if the squared sine of its smallest angle is
// below B.
class SizeFieldCriteria : public CGAL::Delaunay_mesh_size_criteria_2<Cdt> {
  using Base = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;

 public:
  using Quality = Base::Quality;
  SizeFieldCriteria(double aspect_bound, const SizeFunction* size)
      : CGAL::Delaunay_mesh_criteria_2<Cdt>(aspect_bound), Base(aspect_bound, 0.0), size_(size) {}

  class Is_bad : public Base::Is_bad {
   public:
    Is_bad(double aspect_bound, const SizeFunction* size, const Geom_traits& traits)
        : Base::Is_bad(aspect_bound, 0.0, traits), size_(size) {}

    CGAL::Mesh_2::Face_badness operator()(const Quality q) const {
      return Base::Is_bad::operator()(q);
    }

    CGAL::Mesh_2::Face_badness operator()(const Cdt::Face_handle& fh, Quality& q) const {
      const CgalPoint& pa = fh->vertex(0)->point();
      const CgalPoint& pb = fh->vertex(1)->point();
      const CgalPoint& pc = fh->vertex(2)->point();
      const double a = CGAL::to_double(CGAL::squared_distance(pb, pc));
      const double b = CGAL::to_double(CGAL::squared_distance(pc, pa));
      const double c = CGAL::to_double(CGAL::squared_distance(pa, pb));
      double e[3] = {a, b, c};
      std::sort(e, e + 3);
      const double max_sq = e[2], second_sq = e[1];
      const double cx = (pa.x() + pb.x() + pc.x()) / 3.0;
      const double cy = (pa.y() + pb.y() + pc.y()) / 3.0;
      const double s = (*size_)(cx, cy);
      q.second = 0.0;
      if (s > 0.0) {
        q.second = max_sq / (s * s);
        if (q.size() > 1.0) {
          q.first = 1.0;
          return CGAL::Mesh_2::IMPERATIVELY_BAD;
        }
      }
      const double area2 = 2.0 * CGAL::to_double(CGAL::area(pa, pb, pc));
      q.first = (area2 * area2) / (max_sq * second_sq);  // sin^2 of the smallest angle
      return q.sine() < this->B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

   private:
    const SizeFunction* size_;
  };

  Is_bad is_bad_object() const { return Is_bad(this->bound(), size_, this->traits); }

 private:
  const SizeFunction* size_;
};

double distance_to_segment(Point2 p, Point2 a, Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double l2 = dx * dx + dy * dy;
  double t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

// Region tags: flood fill from each seed across unconstrained edges; faces no seed
// reaches stay at INT_MIN.
std::vector<int> flood_fill_regions(const Cdt& cdt, const std::vector<Cdt::Face_handle>& faces,
                                    const PlanarDomain& domain) {
  std::vector<int> region(faces.size(), std::numeric_limits<int>::min());
  std::map<Cdt::Face_handle, int> index_of;
  for (std::size_t k = 0; k < faces.size(); ++k) index_of[faces[k]] = static_cast<int>(k);
  for (const RegionSeed& seed : domain.regions) {
    const Cdt::Face_handle f0 = cdt.locate(CgalPoint(seed.point.x, seed.point.y));
    auto it = index_of.find(f0);
    if (it == index_of.end() || region[it->second] != std::numeric_limits<int>::min()) continue;
    std::deque<Cdt::Face_handle> queue{f0};
    region[it->second] = seed.tag;
    while (!queue.empty()) {
      const Cdt::Face_handle f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        if (f->is_constrained(i)) continue;
        const Cdt::Face_handle n = f->neighbor(i);
        auto jt = index_of.find(n);
        if (jt == index_of.end() || region[jt->second] != std::numeric_limits<int>::min()) continue;
        region[jt->second] = seed.tag;
        queue.push_back(n);
      }
    }
  }
  return region;
}

// Tagged edges: constrained edges, oriented with an in-domain face on the left, each
// with the tag of the input segment it lies on (within tol).
void tag_constrained_edges(const Cdt& cdt, const PlanarDomain& domain, double tol,
                           TriangleMesh& mesh) {
  for (auto e = cdt.finite_edges_begin(); e != cdt.finite_edges_end(); ++e) {
    Cdt::Face_handle f = e->first;
    int i = e->second;
    if (!f->is_constrained(i)) continue;
    Cdt::Face_handle g = f->neighbor(i);
    const bool f_in = !cdt.is_infinite(f) && f->is_in_domain();
    const bool g_in = !cdt.is_infinite(g) && g->is_in_domain();
    if (!f_in && !g_in) continue;
    if (!f_in) {
      const int j = g->index(f);
      f = g;
      i = j;
    }
    TaggedEdge te;
    te.a = f->vertex(Cdt::ccw(i))->info();
    te.b = f->vertex(Cdt::cw(i))->info();
    te.boundary = f_in != g_in;
    const Point2 pa = mesh.vertices[te.a], pb = mesh.vertices[te.b];
    te.tag = std::numeric_limits<int>::min();
    for (const TaggedSegment& s : domain.segments) {
      const Point2 sa = domain.points[s.a], sb = domain.points[s.b];
      if (distance_to_segment(pa, sa, sb) < tol && distance_to_segment(pb, sa, sb) < tol) {
        te.tag = s.tag;
        break;
      }
    }
    if (te.tag == std::numeric_limits<int>::min())
      throw SolverError("tagging the constrained edges of the refined mesh",
                        "an edge lies on no input segment");
    mesh.edges.push_back(te);
  }
}

}  // namespace

TriangleMesh triangulate(const PlanarDomain& domain, const MeshSizeCriteria& criteria) {
  domain.validate();
  criteria.validate();

  double xmin = std::numeric_limits<double>::max(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const Point2& p : domain.points) {
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  }
  const double diameter = std::hypot(xmax - xmin, ymax - ymin);
  const double tol = 1e-9 * diameter;

  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles;
  handles.reserve(domain.points.size());
  for (const Point2& p : domain.points) handles.push_back(cdt.insert(CgalPoint(p.x, p.y)));
  for (const TaggedSegment& s : domain.segments) cdt.insert_constraint(handles[s.a], handles[s.b]);

  std::vector<CgalPoint> seeds;
  for (std::size_t k = 0; k < domain.regions.size(); ++k) {
    const Point2 p = domain.regions[k].point;
    const Cdt::Face_handle f = cdt.locate(CgalPoint(p.x, p.y));
    MICROCOMP_REQUIRE(f != Cdt::Face_handle() && !cdt.is_infinite(f),
                      "domain.regions[" + std::to_string(k) + "]",
                      "seed point lies outside the domain");
    seeds.emplace_back(p.x, p.y);
  }

  // Local size bound: the smallest of the global bound, the field and the points.
  const SizeFunction size = [&criteria](double x, double y) {
    double s = criteria.max_size > 0.0 ? criteria.max_size : std::numeric_limits<double>::max();
    if (criteria.size_field) {
      const double f = criteria.size_field(Point2{x, y});
      if (f > 0.0) s = std::min(s, f);
    }
    for (const PointRefinement& r : criteria.refine_near)
      s = std::min(s, r.size + r.growth * std::hypot(x - r.point.x, y - r.point.y));
    return s == std::numeric_limits<double>::max() ? 0.0 : s;
  };
  const double sine = std::sin(criteria.min_angle_degrees * std::numbers::pi / 180.0);
  SizeFieldCriteria mesh_criteria(sine * sine, &size);
  CGAL::refine_Delaunay_mesh_2(cdt, seeds.begin(), seeds.end(), mesh_criteria, true);

  TriangleMesh mesh;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = -1;
  std::vector<Cdt::Face_handle> faces;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    faces.push_back(f);
    for (int i = 0; i < 3; ++i) {
      Cdt::Vertex_handle v = f->vertex(i);
      if (v->info() < 0) {
        v->info() = mesh.vertex_count();
        mesh.vertices.push_back(Point2{v->point().x(), v->point().y()});
      }
    }
  }
  MICROCOMP_REQUIRE(!faces.empty(), "domain.regions", "the seeded regions contain no triangle");

  const std::vector<int> region = flood_fill_regions(cdt, faces, domain);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const Cdt::Face_handle f = faces[k];
    mesh.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
    // A region reached by no seed cannot be in the domain (mark = true meshes seeded
    // components only); keep the first seed's tag as a guard.
    mesh.triangle_region.push_back(
        region[k] == std::numeric_limits<int>::min() ? domain.regions[0].tag : region[k]);
  }

  tag_constrained_edges(cdt, domain, tol, mesh);
  return mesh;
}

}  // namespace microcomp::meshes
