// VTK unstructured-grid (.vtu, ASCII XML) output of triangle meshes and their
// fields, for ParaView. Linear meshes are written as VTK_TRIANGLE (5),
// quadratic ones as VTK_QUADRATIC_TRIANGLE (22).
#pragma once

#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "microcomp/meshes/triangle_mesh.hpp"

namespace microcomp::meshes {

/// One field: `components` values per node (point data) or per triangle (cell
/// data), stored entity-major: values[entity * components + c]. Units are the
/// caller's (say them in the name, e.g. "pressure_Pa").
struct VtuField {
  std::string name;
  int components = 1;  ///< 1 (scalar) or 2/3 (vector; 2 is padded with z = 0)
  std::vector<double> values;
};

/// What a region tag of a mesh is ("seat_hole" for tag 1 of a valve planform).
struct RegionName {
  int tag = 0;
  std::string name;  ///< letters, digits and '_' (it names a VTK array)
};

/// Writes the mesh (z = 0 plane) as one VTU document to `out`, with its region
/// tags as cell data "region", the given fields, and each region's name as field
/// data: an Int32 array "region_<name>" holding its tag (ParaView lists them under
/// the field data; threshold "region" on the tag). The caller owns the file (and
/// checks that it was written to the end). Throws InputError ("vtu.point_data[k]",
/// "vtu.cell_data[k]", "vtu.region_names[k]") if a field has the wrong size or a
/// name is not a plain identifier, before anything is written.
void write_vtu(std::ostream& out, const TriangleMesh& mesh, std::span<const VtuField> point_data,
               std::span<const VtuField> cell_data = {},
               std::span<const RegionName> region_names = {});

/// Same for a quadratic mesh: point data has one entry per node (vertices and midside nodes).
void write_vtu(std::ostream& out, const QuadraticTriangleMesh& mesh,
               std::span<const VtuField> point_data, std::span<const VtuField> cell_data = {},
               std::span<const RegionName> region_names = {});

}  // namespace microcomp::meshes
