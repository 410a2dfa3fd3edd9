// Two-dimensional triangle meshes of planar domains: the r-z plane of the valve
// gap (cfd/ Navier-Stokes), the planform of a valve plate (fem/, cfd/ Reynolds).
//
// A domain is a planar straight-line graph: points, tagged segments (outer
// boundary, hole boundaries and interior interfaces) and one seed point per
// region to mesh. Connected components without a seed are holes. The mesher is
// a constrained Delaunay triangulation followed by Delaunay refinement (Ruppert /
// Shewchuk, CGAL Mesh_2) until every triangle has its minimum angle above the
// bound and its longest edge below the local size. Every input segment is a
// chain of mesh edges that keeps its tag; every triangle keeps its region tag.
//
// Quadratic (6-node, P2) triangles add one node at the midpoint of every edge,
// for Taylor-Hood P2-P1 flow or quadratic plate elements. Coordinates are in m.
#pragma once

#include <array>
#include <functional>
#include <span>
#include <vector>

namespace microcomp::meshes {

struct Point2 {
  double x = 0.0;  ///< m (r in an axisymmetric r-z section)
  double y = 0.0;  ///< m (z in an axisymmetric r-z section)
};

/// A straight constraint between two points of a PlanarDomain.
struct TaggedSegment {
  int a = 0;    ///< index into PlanarDomain::points
  int b = 0;    ///< index into PlanarDomain::points
  int tag = 0;  ///< boundary or interface tag (user meaning: wall, inlet, ...)
};

/// A point strictly inside a region; the region's triangles get its tag.
struct RegionSeed {
  Point2 point;
  int tag = 0;
};

/// Planar straight-line graph. Segments may meet only at their end points.
struct PlanarDomain {
  std::vector<Point2> points;
  std::vector<TaggedSegment> segments;
  std::vector<RegionSeed> regions;  ///< at least one; components without a seed are holes

  /// Appends a point and returns its index.
  int add_point(Point2 p);
  /// Appends a closed polygon (any orientation); segment k joins vertex k to
  /// k+1 (mod n) and has tag segment_tags[k]. Returns the index of the first point.
  int add_polygon(std::span<const Point2> vertices, std::span<const int> segment_tags);

  /// Throws InputError ("domain.points", "domain.segments", "domain.regions")
  /// for out-of-range indices, zero-length segments, non-finite points or no region.
  void validate() const;
};

/// Local refinement: the size bound is `size` at `point` and grows linearly
/// with the distance (size + growth * distance).
struct PointRefinement {
  Point2 point;
  double size = 0.0;    ///< m (> 0)
  double growth = 0.3;  ///< dimensionless (>= 0)
};

/// Refinement criteria. The local size bound at a triangle's centroid is the
/// smallest of max_size, size_field(centroid) and every PointRefinement.
struct MeshSizeCriteria {
  /// Lower bound on every triangle angle, degrees, in (0, 20.7]; Delaunay
  /// refinement terminates for bounds up to about 20.7 degrees.
  double min_angle_degrees = 20.0;
  /// Global bound on the longest edge of a triangle, m; 0 = none.
  double max_size = 0.0;
  /// Local bound on the longest edge, m, at a point; empty or a value <= 0 = none there.
  std::function<double(Point2)> size_field;
  std::vector<PointRefinement> refine_near;

  /// Throws InputError ("mesh.min_angle_degrees", "mesh.max_size", "mesh.refine_near").
  void validate() const;
};

/// A mesh edge that lies on an input segment (boundary or interface).
struct TaggedEdge {
  int a = 0;              ///< vertex index; on the boundary, the domain lies to the left of a -> b
  int b = 0;              ///< vertex index
  int tag = 0;            ///< tag of the input segment it lies on
  bool boundary = false;  ///< true if only one triangle of the domain touches it
};

/// Linear (3-node) triangle mesh.
struct TriangleMesh {
  std::vector<Point2> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< vertex indices, counter-clockwise
  std::vector<int> triangle_region;           ///< region tag of each triangle
  std::vector<TaggedEdge> edges;              ///< mesh edges on input segments

  int vertex_count() const { return static_cast<int>(vertices.size()); }
  int triangle_count() const { return static_cast<int>(triangles.size()); }
};

/// Meshes a planar domain by constrained Delaunay triangulation and Delaunay
/// refinement (CGAL). Deterministic for the same input.
/// @throws InputError for an invalid domain or criteria, or a seed outside the domain
TriangleMesh triangulate(const PlanarDomain& domain, const MeshSizeCriteria& criteria);

struct MeshQuality {
  int vertices = 0;
  int triangles = 0;
  double min_angle_degrees = 0.0;  ///< smallest angle of any triangle
  double max_angle_degrees = 0.0;  ///< largest angle of any triangle
  double min_edge = 0.0;           ///< m
  double max_edge = 0.0;           ///< m
  double area = 0.0;               ///< m^2, sum of the triangle areas
};

/// Element count, angle and edge-length extremes, total area.
MeshQuality mesh_quality(const TriangleMesh& mesh);

/// Quadratic (6-node) triangles with straight edges. Node order in a triangle
/// (the VTK_QUADRATIC_TRIANGLE order): corners v0 v1 v2, then the midpoints of
/// v0-v1, v1-v2, v2-v0. The first vertex_count nodes are the linear mesh's
/// vertices, so P1 fields (Taylor-Hood pressure) index nodes [0, vertex_count).
struct QuadraticTriangleMesh {
  std::vector<Point2> nodes;
  int vertex_count = 0;
  std::vector<std::array<int, 6>> triangles;
  std::vector<int> triangle_region;
  struct Edge {
    int a = 0, b = 0, mid = 0;  ///< end vertices and midside node; domain to the left of a -> b
    int tag = 0;
    bool boundary = false;
  };
  std::vector<Edge> edges;  ///< the tagged edges of the linear mesh, with their midside node

  int node_count() const { return static_cast<int>(nodes.size()); }
  int triangle_count() const { return static_cast<int>(triangles.size()); }
};

/// Adds one midside node per edge (shared between the two triangles of an edge).
QuadraticTriangleMesh make_quadratic(const TriangleMesh& mesh);

/// A uniformly refined mesh and where each of its triangles came from.
struct RefinedTriangleMesh {
  TriangleMesh mesh;
  /// Triangle 4 t + c (c = 0..3) is child c of the coarse triangle t: the three
  /// corner triangles (at v0, v1, v2) and the middle one, all counter-clockwise.
  std::vector<int> parent;
};

/// Uniform ("red") refinement: every triangle is split into four similar ones by
/// its edge midpoints, so the element size halves and the angles are kept. The
/// refined space contains the coarse one (nested meshes), which is what makes a
/// two-mesh (Richardson) error estimate meaningful. Vertex k of the refined mesh
/// is node k of make_quadratic(mesh): the coarse vertices, then the midpoints.
/// Tagged edges are split in two with their tag, orientation and boundary flag;
/// every child keeps its parent's region tag.
RefinedTriangleMesh refine_uniformly(const TriangleMesh& mesh);

/// Orders every triangle's vertices (a rotation, so still counter-clockwise) so
/// that its longest edge is v0-v1: the refinement edge of newest-vertex bisection
/// (refine_locally). Bisecting the longest edge first keeps the angles bounded.
void label_longest_edges(TriangleMesh& mesh);

/// Local refinement by newest-vertex bisection: every marked triangle is bisected
/// on its refinement edge v0-v1 (midpoint m; children (v2, v0, m) and (v1, v2, m),
/// whose refinement edges are the parent's other two edges), and so is every
/// triangle sharing a split edge, until the mesh is conforming (each triangle
/// ends as 1, 2, 3 or 4 pieces). Nested: every new triangle lies in one coarse
/// triangle (`parent`, here in no fixed order of children). Tagged edges are split
/// with their tag. The mesh must be labelled (label_longest_edges) once; the
/// children carry the labels on, so repeated refinement keeps the angles of the
/// first mesh's similarity classes.
RefinedTriangleMesh refine_locally(const TriangleMesh& mesh, std::span<const char> marked);

}  // namespace microcomp::meshes
