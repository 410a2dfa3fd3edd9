#include "microcomp/pipeline/planform_meshes.hpp"

#include <algorithm>
#include <chrono>

#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/vtu.hpp"
#include "microcomp/pipeline/output.hpp"

namespace microcomp::pipeline {

meshes::PlanformMeshOptions valve_mesh_options(const Valve& valve) {
  meshes::PlanformMeshOptions options;
  options.element_size = valve.tether_mesh_size;
  return options;
}

meshes::TriangleMesh valve_planform_mesh(const Device& device, const Valve& valve) {
  return valve_planform_mesh(device, valve, valve_mesh_options(valve));
}

meshes::TriangleMesh valve_planform_mesh(const Device& device, const Valve& valve,
                                         const meshes::PlanformMeshOptions& options) {
  const std::size_t index = static_cast<std::size_t>(&valve - device.valves.data());
  const std::string field =
      "valves[" + std::to_string(index) + "]." + (valve.outline ? "planform" : "tether");
  if (!valve.has_planform())
    throw InputError(field, "valve '" + valve.name + "' has no tether or planform to mesh",
                     device.location_of("valves[" + std::to_string(index) + "].name"));
  try {
    if (valve.outline) return meshes::mesh_polygon_valve(*valve.outline, options, field);
    return meshes::mesh_tethered_valve(*valve.tether, options, field);
  } catch (const InputError& e) {
    if (!e.location().empty()) throw;
    // The mesher names a field of the planform block ("...tether.mesh_size") or
    // the block; a library field ("mesh.element_size") is located at the block.
    const bool in_block = e.field().starts_with(field);
    throw e.located(device.location_of(in_block ? e.field() : field));
  }
}

meshes::TriangleMesh diaphragm_planform_mesh(const Device& device) {
  std::vector<double> radii;
  for (const Layer& l : device.diaphragm.layers) radii.push_back(l.radius);
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  return meshes::mesh_concentric_discs(radii, {}, "diaphragm.layers");
}

std::vector<WrittenMesh> write_device_meshes(const Device& device,
                                             const std::filesystem::path& folder) {
  std::vector<WrittenMesh> written;
  auto timed = [](auto&& make) {
    const auto t0 = std::chrono::steady_clock::now();
    meshes::TriangleMesh mesh = make();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::pair{std::move(mesh), s};
  };
  for (const Valve& valve : device.valves) {
    if (!valve.has_planform()) continue;
    auto [mesh, seconds] = timed([&] { return valve_planform_mesh(device, valve); });
    const std::string file = "valve_" + valve.name + "_mesh.vtu";
    write_file(folder / file, [&](std::ostream& out) {
      meshes::write_vtu(out, mesh, {}, {}, meshes::valve_region_names(mesh));
    });
    written.push_back({"valve " + valve.name, file, meshes::mesh_quality(mesh), seconds});
  }
  auto [mesh, seconds] = timed([&] { return diaphragm_planform_mesh(device); });
  write_file(folder / "diaphragm_mesh.vtu", [&](std::ostream& out) {
    meshes::write_vtu(out, mesh, {}, {}, meshes::concentric_disc_region_names(mesh));
  });
  written.push_back({"diaphragm", "diaphragm_mesh.vtu", meshes::mesh_quality(mesh), seconds});
  return written;
}

nlohmann::ordered_json mesh_quality_json(const std::vector<WrittenMesh>& meshes) {
  nlohmann::ordered_json doc = nlohmann::ordered_json::array();
  for (const WrittenMesh& m : meshes)
    doc.push_back({{"mesh", m.name},
                   {"file", m.file_name},
                   {"vertices", m.quality.vertices},
                   {"triangles", m.quality.triangles},
                   {"min_angle_degrees", m.quality.min_angle_degrees},
                   {"max_angle_degrees", m.quality.max_angle_degrees},
                   {"min_edge_m", m.quality.min_edge},
                   {"max_edge_m", m.quality.max_edge},
                   {"area_m2", m.quality.area},
                   {"meshing_seconds", m.seconds}});
  return doc;
}

}  // namespace microcomp::pipeline
