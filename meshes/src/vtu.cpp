// ASCII XML VTU writer (VTK file format, UnstructuredGrid, version 0.1).
#include "microcomp/meshes/vtu.hpp"

#include <cmath>
#include <iomanip>
#include <string>

#include "microcomp/core/errors.hpp"

namespace microcomp::meshes {
namespace {

void check_fields(std::span<const VtuField> fields, std::size_t entities, const char* kind) {
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const VtuField& f = fields[k];
    const std::string field = std::string("vtu.") + kind + "[" + std::to_string(k) + "]";
    MICROCOMP_REQUIRE(f.components >= 1 && f.components <= 3, field,
                      "components must be 1, 2 or 3");
    MICROCOMP_REQUIRE(f.values.size() == entities * static_cast<std::size_t>(f.components), field,
                      "'" + f.name + "' needs " + std::to_string(entities * f.components) +
                          " values, got " + std::to_string(f.values.size()));
  }
}

void write_field(std::ostream& out, const VtuField& f, std::size_t entities) {
  const int nc = f.components == 2 ? 3 : f.components;
  out << "<DataArray type=\"Float64\" Name=\"" << f.name << "\" NumberOfComponents=\"" << nc
      << "\" format=\"ascii\">\n";
  for (std::size_t e = 0; e < entities; ++e) {
    for (int c = 0; c < f.components; ++c) {
      const double v = f.values[e * f.components + c];
      out << (std::isfinite(v) ? v : 0.0) << ' ';
    }
    if (f.components == 2) out << "0 ";
    out << '\n';
  }
  out << "</DataArray>\n";
}

void check_region_names(std::span<const RegionName> names) {
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string& n = names[k].name;
    const bool plain = !n.empty() && std::all_of(n.begin(), n.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    MICROCOMP_REQUIRE(plain, "vtu.region_names[" + std::to_string(k) + "]",
                      "'" + n + "' is not a plain identifier (letters, digits, '_')");
  }
}

/// The region names as VTK field data: one single-tuple Int32 array per region.
void write_region_names(std::ostream& out, std::span<const RegionName> names) {
  if (names.empty()) return;
  out << "<FieldData>\n";
  for (const RegionName& r : names)
    out << "<DataArray type=\"Int32\" Name=\"region_" << r.name
        << "\" NumberOfTuples=\"1\" format=\"ascii\">" << r.tag << "</DataArray>\n";
  out << "</FieldData>\n";
}

template <std::size_t NodesPerCell>
void write(std::ostream& out, const std::vector<Point2>& nodes,
           const std::vector<std::array<int, NodesPerCell>>& cells, const std::vector<int>& region,
           int vtk_type, std::span<const VtuField> point_data, std::span<const VtuField> cell_data,
           std::span<const RegionName> region_names) {
  check_fields(point_data, nodes.size(), "point_data");
  check_fields(cell_data, cells.size(), "cell_data");
  check_region_names(region_names);
  const auto precision = out.precision(12);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n";
  write_region_names(out, region_names);
  out << "<Piece NumberOfPoints=\"" << nodes.size() << "\" NumberOfCells=\"" << cells.size()
      << "\">\n";
  out << "<PointData>\n";
  for (const VtuField& f : point_data) write_field(out, f, nodes.size());
  out << "</PointData>\n<CellData>\n";
  out << "<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n";
  for (int r : region) out << r << '\n';
  out << "</DataArray>\n";
  for (const VtuField& f : cell_data) write_field(out, f, cells.size());
  out << "</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
         "format=\"ascii\">\n";
  for (const Point2& p : nodes) out << p.x << ' ' << p.y << " 0\n";
  out << "</DataArray>\n</Points>\n<Cells>\n";
  out << "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& c : cells) {
    for (int v : c) out << v << ' ';
    out << '\n';
  }
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < cells.size(); ++k) out << (k + 1) * NodesPerCell << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < cells.size(); ++k) out << vtk_type << '\n';
  out << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  out.precision(precision);
}

}  // namespace

void write_vtu(std::ostream& out, const TriangleMesh& mesh, std::span<const VtuField> point_data,
               std::span<const VtuField> cell_data, std::span<const RegionName> region_names) {
  write(out, mesh.vertices, mesh.triangles, mesh.triangle_region, 5, point_data, cell_data,
        region_names);
}

void write_vtu(std::ostream& out, const QuadraticTriangleMesh& mesh,
               std::span<const VtuField> point_data, std::span<const VtuField> cell_data,
               std::span<const RegionName> region_names) {
  write(out, mesh.nodes, mesh.triangles, mesh.triangle_region, 22, point_data, cell_data,
        region_names);
}

}  // namespace microcomp::meshes
