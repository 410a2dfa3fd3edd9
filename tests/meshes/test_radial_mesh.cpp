// Radial mesh generator: breakpoints kept exactly, counts, grading, bad input.
#include <gtest/gtest.h>

#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/radial_mesh.hpp"

namespace mm = microcomp::meshes;

TEST(MeshesRadialMesh, BreakpointsAreNodesExactly) {
  const std::vector<double> bp{0.0, 7.5e-3, 10e-3};
  const mm::RadialMesh m = mm::make_radial_mesh(bp, {5, 0.0, 1.0});
  ASSERT_EQ(m.element_count(), 10);
  ASSERT_EQ(m.region_first_node.size(), 3u);
  // Exact equality is the contract here: the node is the breakpoint, not a sum.
  EXPECT_EQ(m.nodes[m.region_first_node[1]], 7.5e-3);
  EXPECT_EQ(m.nodes.back(), 10e-3);
  EXPECT_EQ(m.element_region[4], 0);
  EXPECT_EQ(m.element_region[5], 1);
  // Uniform: every element of region 0 is 1.5 mm (round-off of a sum of 5 terms).
  for (int e = 0; e < 5; ++e) EXPECT_NEAR(m.element_size(e), 1.5e-3, 1e-15);
}

TEST(MeshesRadialMesh, GradingRatioAndMaxSize) {
  const std::vector<double> bp{0.0, 1.0};
  const mm::RadialMesh g = mm::make_radial_mesh(bp, {9, 0.0, 4.0});
  // Largest (middle) over smallest (end) element = grading, to round-off.
  EXPECT_NEAR(g.element_size(4) / g.element_size(0), 4.0, 1e-12);
  EXPECT_NEAR(g.element_size(8), g.element_size(0), 1e-15);  // symmetric
  const mm::RadialMesh s = mm::make_radial_mesh(bp, {2, 0.1, 1.0});
  EXPECT_EQ(s.element_count(), 10);  // ceil(1 / 0.1) beats the minimum of 2
}

TEST(MeshesRadialMesh, BadInputNamesTheField) {
  const std::vector<double> bad{0.0, 2.0, 1.0};
  try {
    mm::make_radial_mesh(bad);
    FAIL() << "decreasing breakpoints accepted";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "mesh.breakpoints[2]");
  }
  const std::vector<double> bp{0.0, 1.0};
  EXPECT_THROW(mm::make_radial_mesh(bp, {0, 0.0, 1.0}), microcomp::InputError);
  EXPECT_THROW(mm::make_radial_mesh(bp, {4, 0.0, 0.5}), microcomp::InputError);
}
