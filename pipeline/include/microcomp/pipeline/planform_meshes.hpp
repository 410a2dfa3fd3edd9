// The planform (triangle) meshes of a device: each tethered valve's plate and
// arms, and the diaphragm disc with its piezo region. `microcomp mesh` writes
// them as VTU with a quality report; `extract` meshes the same way.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "microcomp/meshes/planform.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/results.hpp"

namespace microcomp::pipeline {

/// Meshing options of a valve's planform (its tether.mesh_size, else automatic).
meshes::PlanformMeshOptions valve_mesh_options(const Valve& valve);

/// The valve's tethered planform mesh. Throws InputError (located in the device
/// file) if the valve has no tether.
meshes::TriangleMesh valve_planform_mesh(const Device& device, const Valve& valve);
/// The same with other meshing options (the solid model meshes the disc coarser).
meshes::TriangleMesh valve_planform_mesh(const Device& device, const Valve& valve,
                                         const meshes::PlanformMeshOptions& options);

/// The diaphragm as concentric discs at every layer radius (regions: disc 0 the
/// centre, then annuli; the last circle is the clamped edge).
meshes::TriangleMesh diaphragm_planform_mesh(const Device& device);

/// One written mesh: what it is, its file and its quality.
struct WrittenMesh {
  std::string name;       ///< "valve su8-tether", "diaphragm"
  std::string file_name;  ///< relative to the results folder
  meshes::MeshQuality quality;
  double seconds = 0.0;  ///< meshing time
};

/// Meshes every planform of the device into `folder` (VTU with region tags).
/// Returns what it wrote.
std::vector<WrittenMesh> write_device_meshes(const Device& device,
                                             const std::filesystem::path& folder);

/// mesh_quality.json: per mesh its file, element counts, angle and edge extremes,
/// area and meshing time.
nlohmann::ordered_json mesh_quality_json(const std::vector<WrittenMesh>& meshes);

}  // namespace microcomp::pipeline
