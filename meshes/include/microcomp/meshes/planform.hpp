// Planforms of the plates microcomp meshes, as planar domains with region and
// edge tags that survive meshing:
//  (a) the tethered valve: a plate disc of radius r2 (split at the seat-hole
//      radius r1) held by N arms, each arm a chain of straight beam segments
//      ending at an anchor;
//  (b) concentric discs: the piezo diaphragm (piezo disc inside the plate disc);
//  (c) any polygon with holes, given as vertex lists.
// Every builder validates its geometry and throws InputError naming the
// feature ("valve.tether.arms[1].segments[2].width: must be > 0", "polygon.outer:
// self-intersects at edges 3 and 7", "valve.tether.arms[2]: overlaps arm 0").
// Coordinates in m; the plate centre is the origin.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "microcomp/meshes/triangle_mesh.hpp"
#include "microcomp/meshes/vtu.hpp"

namespace microcomp::meshes {

/// Region tags of the tethered-valve planform.
namespace valve_regions {
inline constexpr int seat_hole =
    1;  ///< plate over the seat hole, r < r1 (inlet pressure acts here)
inline constexpr int seat_land = 2;  ///< plate over the seat land, r1 < r < r2 (the gas film)
inline constexpr int arm_base = 10;  ///< arm k is region arm_base + k
}  // namespace valve_regions

/// Edge tags of the tethered-valve planform.
namespace valve_edges {
inline constexpr int hole_rim = 1;  ///< circle r = r1 (interior interface)
inline constexpr int plate_rim =
    2;  ///< circle r = r2: free edge between arms, interface under arm roots
inline constexpr int arm_side = 3;      ///< free edges of the arms
inline constexpr int anchor_base = 10;  ///< the anchored (clamped) end of arm k is anchor_base + k
}  // namespace valve_edges

/// One straight beam of an arm. The arm's centreline heading turns by
/// turn_degrees (counter-clockwise positive) at the start of the segment; the
/// first segment's turn is measured from the radially outward direction at the
/// arm root.
///
/// Outline: each segment's two side lines lie width/2 left and right of the
/// centreline. Consecutive side lines meet at their intersection (a miter
/// join; with unequal widths, the intersection of the two offset lines, which
/// keeps the outline straight-sided and needs no extra vertex). Parallel
/// headings (turn 0) with unequal widths get a step perpendicular to the
/// centreline at the joint. For equal widths a miter keeps the strip area at
/// exactly width * centreline length. A segment too short for its width and
/// the turns at its ends (a side that would fold back) is an InputError.
struct BeamSegment {
  double length = 0.0;        ///< m, along the centreline (> 0)
  double width = 0.0;         ///< m (> 0)
  double turn_degrees = 0.0;  ///< in (-180, 180)
};

/// One arm. At the root, the first segment's side lines run (extended back
/// inward if the root is on the rim) to where they leave the rim circle r2, so
/// arm and disc meet without slivers; the rim arc between those two crossing
/// points is an interior interface (edge tag plate_rim). A side line that misses
/// the rim (a first segment leaving a rim root tangentially) starts with the
/// segment's start cap from the root point, a free edge. The end cap of the last
/// segment is the anchor (edge tag anchor_base + k).
struct TetherArm {
  double root_angle_degrees = 0.0;  ///< polar angle of the root point (centreline start)
  /// Radius of the root point; 0 = the plate rim r2. A root outside the plate
  /// (root_radius > r2) is an arm that does not reach the plate (InputError).
  double root_radius = 0.0;
  std::vector<BeamSegment> segments;  ///< at least one; the last one ends at the anchor
};

struct TetheredValvePlanform {
  double plate_radius = 0.0;  ///< r2, m (> 0)
  /// r1, m (0 <= r1 < r2; 0 = no hole circle: the whole plate is region seat_land)
  double seat_hole_radius = 0.0;
  std::vector<TetherArm> arms;  ///< at least one

  /// `count` copies of one arm at equal angles, the first at first_root_angle_degrees.
  static TetheredValvePlanform symmetric(double plate_radius, double seat_hole_radius, int count,
                                         std::vector<BeamSegment> segments,
                                         double first_root_angle_degrees = 90.0);

  /// Throws InputError naming the feature, under the field prefix (e.g.
  /// "valves[0].tether"):
  ///  - `.plate_radius` <= 0, `.seat_hole_radius` < 0 or >= plate_radius, no `.arms`;
  ///  - `.arms[k].segments[i].length|width` <= 0, `.turn_degrees` outside (-180, 180);
  ///  - `.arms[k]`: "does not reach the plate: root radius 0.9 mm > plate radius 0.8 mm";
  ///  - `.arms[k].segments[0]`: a side line that misses the rim (heading too oblique)
  ///    for an arm rooted inside the plate (a root on the rim closes such a side with
  ///    the segment's start cap, so tangential first segments are allowed there);
  ///  - `.arms[k].segments[i]`: a side that folds back, or "re-enters the plate disc";
  ///  - `.arms[k]`: "self-intersects (edges a and b of its outline)";
  ///  - `.arms[j]`: "overlaps arm i" (i < j; touching counts as overlap).
  /// Intersections use exact predicates (CGAL), not tolerances.
  void validate(const std::string& field = "valve.tether") const;
};

/// Centreline of arm k: root point, then the end of every segment (the last is
/// the anchor point), m.
std::vector<Point2> arm_centerline(const TetheredValvePlanform& valve, int arm);

/// Meshing options shared by the planform builders. InputError fields:
/// "mesh.element_size", "mesh.refine_fraction", "mesh.refine_growth",
/// "mesh.min_angle_degrees".
struct PlanformMeshOptions {
  double element_size = 0.0;        ///< m, global bound on the edge length; 0 = automatic
  double min_angle_degrees = 20.0;  ///< <= 20.7 (Delaunay refinement)
  /// Local size near anchors and arm roots (stress concentrations), as a
  /// fraction of element_size, in (0, 1]; growth rate (>= 0) away from them.
  double refine_fraction = 0.35;
  double refine_growth = 0.3;
  /// Valve meshers only: the automatic element_size puts this many elements
  /// across the narrowest arm and at least elements_across_radius across the plate
  /// radius r2 (both > 0; the plate models want 2.5 and 8, the coarse solid 1 and 4).
  double elements_across_arm = 2.5;
  double elements_across_radius = 8.0;
  /// Valve meshers only: bound on the edge length over the plate disc (r < r2), m;
  /// 0 = element_size. The disc is stiff and thick next to narrow arms, so a solid
  /// model can mesh it coarser than the arms.
  double plate_element_size = 0.0;
};

/// The valve planform as a planar domain: outer boundary (plate rim arcs and
/// arm outlines), the hole circle and the rim arcs under the arm roots as
/// interior interfaces, the plate centre as a mesh vertex (point loads), and
/// one region seed per region. Validates the geometry first.
/// Circles are inscribed polygons with edges of about boundary_size (m, > 0;
/// at least 48 edges per full circle), with vertices exactly on the arm side
/// crossing points; a polygonised circle of n edges misses about
/// pi r^2 (2 pi/n)^2 / 6 of the disc area (always from below).
PlanarDomain tethered_valve_domain(const TetheredValvePlanform& valve, double boundary_size,
                                   const std::string& field = "valve.tether");

/// Meshes the valve planform, refined near every anchor and arm root (a
/// PointRefinement of refine_fraction * element_size at the two anchor corners
/// and the two rim crossings of every arm). Automatic element_size:
/// min(narrowest arm width / elements_across_arm, r2 / elements_across_radius); the
/// circles use it as boundary_size.
TriangleMesh mesh_tethered_valve(const TetheredValvePlanform& valve,
                                 const PlanformMeshOptions& options = {},
                                 const std::string& field = "valve.tether");

/// Concentric discs of radii r_0 < r_1 < ... < r_n: region k is the annulus
/// r_(k-1) < r < r_k (region 0 the centre disc), edge tag k the circle r_k
/// (the last one is the outer boundary). The centre is a mesh vertex.
/// Used for the piezo diaphragm (piezo disc inside the plate) and the plain
/// disc or annulus checks. Circles polygonised as in tethered_valve_domain.
/// InputError: "<field>" (empty), "<field>[k]" (<= 0 or not increasing).
/// Automatic element_size: min(r_0, thinnest annulus) / 2.5, <= r_n / 8.
PlanarDomain concentric_disc_domain(const std::vector<double>& radii, double boundary_size,
                                    const std::string& field = "disc.radii");
TriangleMesh mesh_concentric_discs(const std::vector<double>& radii,
                                   const PlanformMeshOptions& options = {},
                                   const std::string& field = "disc.radii");

/// Names of the regions of a tethered-valve mesh (tethered or outline form), for
/// VTU: "seat_hole", "seat_land", "arm_<k>" (region arm_base + k), for the tags it has.
std::vector<RegionName> valve_region_names(const TriangleMesh& mesh);

/// Names of the regions of a concentric-disc mesh: "centre_disc" (region 0),
/// "annulus_<k>" (region k, r_(k-1) < r < r_k), for the tags the mesh has.
std::vector<RegionName> concentric_disc_region_names(const TriangleMesh& mesh);

/// A polygon with holes: outer boundary (edge tag `outer_tag`), holes (edge tag
/// hole_tag_base + hole index), one region with `region_tag`.
struct PolygonWithHoles {
  std::vector<Point2> outer;               ///< >= 3 vertices, any orientation
  std::vector<std::vector<Point2>> holes;  ///< each >= 3 vertices, strictly inside outer
  int region_tag = 1;
  int outer_tag = 1;
  int hole_tag_base = 100;

  /// Throws InputError ("<field>.outer", "<field>.holes[h]"): fewer than 3
  /// vertices, a repeated vertex ("vertex 5 repeats vertex 2"), a
  /// self-intersecting ring ("polygon.outer: self-intersects at edges 3 and 7";
  /// edge k joins vertex k to k+1), a hole not strictly inside the outer ring
  /// (touching counts), holes that overlap, touch or nest ("overlaps hole 0").
  void validate(const std::string& field = "polygon") const;
};

/// The region seed is the centroid of the largest triangle of a constrained
/// triangulation of the rings that lies inside outer and outside every hole.
/// Automatic element_size of mesh_polygon: a tenth of the outer ring's
/// bounding-box diagonal.

PlanarDomain polygon_domain(const PolygonWithHoles& polygon, const std::string& field = "polygon");
TriangleMesh mesh_polygon(const PolygonWithHoles& polygon, const PlanformMeshOptions& options = {},
                          const std::string& field = "polygon");

/// The triangles of some regions as a mesh of their own (the valve's gas film
/// under the seat land, for the Reynolds solver). Vertices: those of the kept
/// triangles, renumbered compactly in parent order. Edges:
///  - every boundary edge of the sub-mesh that lies on a tagged parent edge
///    keeps that tag, boundary = true (an interior interface of the parent
///    becomes a boundary), oriented with the sub-mesh to the left of a -> b;
///  - tagged parent edges interior to the sub-mesh keep their tag and the
///    parent's orientation, boundary = false;
///  - boundary edges of the sub-mesh on no tagged parent edge (a cut through
///    untagged parent edges, possible only for hand-built meshes) get tag -1.
/// Tagged edges come first in parent order, then the tag -1 edges.
/// @throws InputError "submesh.regions" (empty) or "submesh.regions[k]" (a
///         region with no triangle in the mesh)
struct SubMesh {
  TriangleMesh mesh;
  std::vector<int> parent_vertex;  ///< parent vertex index of every sub-mesh vertex
};
SubMesh extract_submesh(const TriangleMesh& mesh, const std::vector<int>& regions);

/// A valve given as an outline (e.g. from CAD): plate disc and arms in one polygon
/// with holes, meshed with the same region and edge tags as the tethered valve
/// (valve_regions, valve_edges), so the same plate FE and gas-film code apply.
///
/// What the outline must look like (validate):
///  - The plate disc r <= r2 lies inside the outline: between the arms the outer ring
///    follows the rim circle, its vertices on r = r2 (within 1e-4 r2: CAD round-off)
///    and the chords between them at most 30 deg apart (these chords are the plate's
///    free rim, edge tag plate_rim, as the tethered builder polygonises it). No other
///    outline edge or vertex comes closer to the centre than r2 - 1e-4 r2.
///  - An arm leaves the rim at a vertex on r2 (its root crossing point, where the arm
///    side meets the rim circle: CAD unions and the tethered builder put a vertex
///    there) and comes back to the rim at another; in between it stays outside r2.
///    Each such chain of outline edges outside the disc is one arm, closed by the arc
///    of r2 between its two root crossings (polygonised as in tethered_valve_domain,
///    with vertices exactly on the crossings; edge tag plate_rim, interior).
///    A chain that touches the rim between its ends is an error (arms touching each
///    other or the disc at one point). An outline edge crossing r2 between its ends
///    would bring the outline inside the disc, so every crossing of r2 with the outline
///    is an outline vertex and no outline edge is split.
///  - Arms are numbered by the polar angle of their root (the middle of the root arc)
///    in [0, 360) deg: arm k is region arm_base + k, its outline edges arm_side, its
///    anchored edges anchor_base + k. Every arm needs at least one anchored edge.
///  - Holes are supported in the arms only (outside r2 + 1e-4 r2); their edges are
///    free (arm_side). A hole in or across the plate disc is an error.
/// Orientation of the rings is free; anchored edge k always joins the given outer
/// vertices k and k+1 (mod n).
struct PolygonValvePlanform {
  PolygonWithHoles outline;   ///< m; its region and edge tags are ignored
  double plate_radius = 0.0;  ///< r2, m (> 0): the disc r <= r2 must lie inside the outline
  /// r1, m (0 <= r1 < r2, and inside the rim chords; 0 = no hole circle: the whole
  /// disc is region seat_land)
  double seat_hole_radius = 0.0;
  std::vector<int> anchored_edges;  ///< >= 1 outer-edge indices, each on an arm, no repeats

  /// Throws InputError under the field prefix (e.g. "valves[0].planform"):
  ///  - `.plate_radius` <= 0, `.seat_hole_radius` < 0, >= r2 or crossing the rim chords;
  ///  - `.outline.outer|holes[h]` as PolygonWithHoles::validate ("self-intersects at
  ///    edges 3 and 7");
  ///  - `.outline`: "cuts into the plate disc at edge 5 (...)", "touches the plate rim at
  ///    vertex 9", no edge on the rim circle, no arm, the rim not gone round once;
  ///  - `.outline.holes[h]`: in or across the plate disc;
  ///  - `.anchored_edges` (empty, or "arm 2 (outline edges 17..24) has no anchored
  ///    edge"), `.anchored_edges[i]`: out of range, a repeat, or an edge on the plate rim.
  void validate(const std::string& field = "valve.planform") const;
};

/// The outline valve as a planar domain: the outline (rim chords plate_rim, arm edges
/// arm_side or anchor_base + k, holes arm_side), the root arcs of r2 and the circle r1
/// as interior interfaces (inscribed polygons with edges of about boundary_size, m,
/// > 0, at least 48 per full circle), the centre as a mesh vertex, one region seed
/// per region (seat_hole, seat_land, arm_base + k). Validates first.
PlanarDomain polygon_valve_domain(const PolygonValvePlanform& valve, double boundary_size,
                                  const std::string& field = "valve.planform");

/// Meshes the outline valve, refined as mesh_tethered_valve: a PointRefinement of
/// refine_fraction * element_size at both root crossings of every arm and at both ends
/// of every anchored edge. Automatic element_size: min(w / elements_across_arm,
/// r2 / elements_across_radius) with w the
/// narrowest arm width estimate, min over arms of (root chord, 2 area / perimeter of
/// the arm; the first is w for a straight root, the second w L / (L + w) for a w x L
/// strip). The circles use
/// element_size as boundary_size.
TriangleMesh mesh_polygon_valve(const PolygonValvePlanform& valve,
                                const PlanformMeshOptions& options = {},
                                const std::string& field = "valve.planform");

/// The arms of an outline valve as chains of straight beams (the tethered form), when
/// every arm is one: no holes, one anchored edge (the end cap), and its two sides
/// made of the same number of edges, pair by pair parallel within 2e-3 rad (a
/// CAD export's rounding). Segment i's centreline is the midline of its two side
/// edges and its width their distance; the joints are where consecutive midlines
/// meet, the first segment starts where its midline leaves the rim circle r2 (a
/// root on the rim) and the last ends on the anchored edge. A straight run drawn
/// as two segments is one (the outline has no vertex between them). Empty when
/// some arm is not such a chain.
/// @throws InputError as PolygonValvePlanform::validate
std::optional<std::vector<TetherArm>> outline_arm_chains(
    const PolygonValvePlanform& valve, const std::string& field = "valve.planform");

}  // namespace microcomp::meshes
