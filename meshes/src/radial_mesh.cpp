#include "microcomp/meshes/radial_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "microcomp/core/errors.hpp"

namespace microcomp::meshes {
namespace {

// Relative sizes of n elements growing geometrically from both ends to the
// middle, largest/smallest = grading.
std::vector<double> graded_sizes(int n, double grading) {
  std::vector<double> s(static_cast<std::size_t>(n), 1.0);
  const int half = (n - 1) / 2;  // steps from an end to the middle element
  if (half > 0 && grading > 1.0) {
    const double q = std::pow(grading, 1.0 / half);
    for (int i = 0; i < n; ++i) s[i] = std::pow(q, std::min(i, n - 1 - i));
  }
  return s;
}

}  // namespace

RadialMesh make_radial_mesh(std::span<const double> breakpoints, const RadialMeshOptions& options) {
  MICROCOMP_REQUIRE(breakpoints.size() >= 2, "mesh.breakpoints", "need at least two breakpoints");
  for (std::size_t k = 0; k + 1 < breakpoints.size(); ++k) {
    if (!(breakpoints[k + 1] > breakpoints[k]) || !std::isfinite(breakpoints[k + 1])) {
      std::ostringstream msg;
      msg << "breakpoints must be finite and strictly increasing; got " << breakpoints[k]
          << " then " << breakpoints[k + 1] << " m";
      throw InputError("mesh.breakpoints[" + std::to_string(k + 1) + "]", msg.str());
    }
  }
  MICROCOMP_REQUIRE(options.elements_per_region >= 1, "mesh.elements_per_region",
                    "must be >= 1, got " + std::to_string(options.elements_per_region));
  MICROCOMP_REQUIRE(options.max_element_size >= 0.0 && std::isfinite(options.max_element_size),
                    "mesh.max_element_size", "must be >= 0 (0 = unused)");
  MICROCOMP_REQUIRE(options.grading >= 1.0 && std::isfinite(options.grading), "mesh.grading",
                    "must be >= 1, got " + std::to_string(options.grading));

  RadialMesh mesh;
  mesh.nodes.push_back(breakpoints[0]);
  mesh.region_first_node.push_back(0);
  for (std::size_t k = 0; k + 1 < breakpoints.size(); ++k) {
    const double a = breakpoints[k], b = breakpoints[k + 1], len = b - a;
    int n = options.elements_per_region;
    if (options.max_element_size > 0.0) {
      const double need = std::ceil(len / options.max_element_size - 1e-12);
      n = std::max(n, static_cast<int>(need));
    }
    const std::vector<double> s = graded_sizes(n, options.grading);
    double total = 0.0;
    for (double v : s) total += v;
    double acc = 0.0;
    for (int i = 0; i < n; ++i) {
      acc += s[i];
      // The last node of a region is the breakpoint itself, exactly.
      mesh.nodes.push_back(i + 1 == n ? b : a + len * acc / total);
      mesh.element_region.push_back(static_cast<int>(k));
    }
    mesh.region_first_node.push_back(static_cast<int>(mesh.nodes.size()) - 1);
  }
  return mesh;
}

}  // namespace microcomp::meshes
