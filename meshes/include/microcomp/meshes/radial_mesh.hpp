// One-dimensional graded radial meshes for axisymmetric solvers (plate FE in
// fem/, radial Reynolds in cfd/).
//
// A radial mesh covers [breakpoints.front(), breakpoints.back()] with nodes at
// every breakpoint, so every region boundary (a layer edge, an electrode edge,
// the piezo radius Ri) is an element boundary. Inside each region the element
// sizes follow a symmetric geometric progression that refines towards both
// region ends, where moments and strains jump.
#pragma once

#include <span>
#include <vector>

namespace microcomp::meshes {

/// How to split each region [breakpoints[k], breakpoints[k+1]].
struct RadialMeshOptions {
  /// Minimum number of elements in every region (>= 1).
  int elements_per_region = 12;
  /// Upper bound on the element size in m; 0 disables it. When set, a region gets
  /// max(elements_per_region, ceil(length / max_element_size)) elements.
  double max_element_size = 0.0;
  /// Ratio (>= 1) of the largest element (mid-region) to the smallest (region
  /// ends). 1 gives a uniform mesh.
  double grading = 1.0;
};

/// Nodes and the region each element belongs to.
struct RadialMesh {
  std::vector<double> nodes;           ///< m, strictly increasing, nodes.size() = elements + 1
  std::vector<int> element_region;     ///< region index of element e (0 = first region)
  std::vector<int> region_first_node;  ///< node index of breakpoint k (size = regions + 1)

  int element_count() const { return static_cast<int>(element_region.size()); }
  int node_count() const { return static_cast<int>(nodes.size()); }
  double element_size(int e) const { return nodes[e + 1] - nodes[e]; }
};

/// Builds a graded radial mesh.
/// @param[in] breakpoints  region boundaries in m, strictly increasing, at least 2
/// @param[in] options      element counts and grading (validated)
/// @return the mesh; nodes include every breakpoint exactly (no round-off drift)
/// @throws microcomp::InputError ("mesh.breakpoints", "mesh.elements_per_region",
///         "mesh.max_element_size", "mesh.grading") on bad input
RadialMesh make_radial_mesh(std::span<const double> breakpoints,
                            const RadialMeshOptions& options = {});

}  // namespace microcomp::meshes
