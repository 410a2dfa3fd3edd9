#include "microcomp/fem/valve_plate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <utility>

#include "microcomp/core/errors.hpp"

namespace microcomp::fem {
namespace {

bool is_plate(int region) {
  return region == meshes::valve_regions::seat_hole || region == meshes::valve_regions::seat_land;
}

// L2 moments of a P1 field w over the plate-disc triangles (3-point rule, exact for
// the quadratic products w*1, w*x, w*y and the quadratic w*w up to P1).
struct PlateMoments {
  double area = 0, w0 = 0, wx = 0, wy = 0, ww = 0, xx = 0, yy = 0;
};
PlateMoments plate_moments(const meshes::TriangleMesh& mesh, const std::vector<double>& w) {
  PlateMoments m;
  for (int e = 0; e < mesh.triangle_count(); ++e) {
    if (!is_plate(mesh.triangle_region[e])) continue;
    const auto& t = mesh.triangles[e];
    const auto& p = mesh.vertices;
    const double A = 0.5 * ((p[t[1]].x - p[t[0]].x) * (p[t[2]].y - p[t[0]].y) -
                            (p[t[2]].x - p[t[0]].x) * (p[t[1]].y - p[t[0]].y));
    for (int q = 0; q < 3; ++q) {
      // Point (2/3 at vertex q, 1/6 at the others), weight A/3.
      double x = 0, y = 0, wq = 0;
      for (int i = 0; i < 3; ++i) {
        const double L = i == q ? 2.0 / 3.0 : 1.0 / 6.0;
        x += L * p[t[i]].x;
        y += L * p[t[i]].y;
        wq += L * w[t[i]];
      }
      const double wt = A / 3.0;
      m.area += wt;
      m.w0 += wt * wq;
      m.wx += wt * wq * x;
      m.wy += wt * wq * y;
      m.ww += wt * wq * wq;
      m.xx += wt * x * x;
      m.yy += wt * y * y;
    }
  }
  return m;
}

ValveMode classify(const meshes::TriangleMesh& mesh, const std::vector<double>& w,
                   double frequency) {
  ValveMode mode;
  mode.frequency = frequency;
  const PlateMoments m = plate_moments(mesh, w);
  const double norm = std::sqrt(m.ww);
  double plate_max = 0.0, all_max = 0.0;
  for (int v = 0; v < mesh.vertex_count(); ++v) all_max = std::max(all_max, std::abs(w[v]));
  for (int e = 0; e < mesh.triangle_count(); ++e) {
    if (!is_plate(mesh.triangle_region[e])) continue;
    for (int v : mesh.triangles[e]) plate_max = std::max(plate_max, std::abs(w[v]));
  }
  if (norm > 0.0) {
    mode.piston_participation = std::abs(m.w0) / (norm * std::sqrt(m.area));
    mode.tilt_participation = std::hypot(m.wx / std::sqrt(m.xx), m.wy / std::sqrt(m.yy)) / norm;
  }
  const double rest = 1.0 - mode.piston_participation * mode.piston_participation -
                      mode.tilt_participation * mode.tilt_participation;
  // Thresholds: 0.9 = 81 % of the plate's w in that rigid shape; an "arm" mode moves the
  // plate less than a fifth of the largest arm motion.
  if (plate_max < 0.2 * all_max) {
    mode.kind = ValveModeKind::arm;
  } else if (mode.piston_participation > 0.9) {
    mode.kind = ValveModeKind::piston;
  } else if (mode.tilt_participation > 0.9) {
    mode.kind = ValveModeKind::tilt;
  } else if (rest > 0.5) {
    mode.kind = ValveModeKind::plate_bending;
  } else {
    mode.kind = ValveModeKind::other;
  }
  return mode;
}

}  // namespace

const char* to_string(ValveModeKind kind) {
  switch (kind) {
    case ValveModeKind::piston:
      return "piston";
    case ValveModeKind::tilt:
      return "tilt";
    case ValveModeKind::plate_bending:
      return "plate_bending";
    case ValveModeKind::arm:
      return "arm";
    case ValveModeKind::other:
      break;
  }
  return "other";
}

double beam_formula_stiffness(const meshes::TetheredValvePlanform& valve, double youngs_modulus,
                              double thickness) {
  valve.validate();
  require(std::isfinite(youngs_modulus) && youngs_modulus > 0.0, "youngs_modulus",
          "must be > 0 Pa");
  require(std::isfinite(thickness) && thickness > 0.0, "thickness", "must be > 0 m");
  const double t3 = thickness * thickness * thickness;
  double k = 0.0;
  for (const meshes::TetherArm& arm : valve.arms) {
    double compliance = 0.0;  // Eq. 3-30: 1/k_a = sum 1/k_i
    for (const meshes::BeamSegment& s : arm.segments) {
      // Eq. 3-31, 3-32: k_i = 12 E I / L^3, I = w t^3 / 12
      compliance += s.length * s.length * s.length / (youngs_modulus * s.width * t3);
    }
    k += 1.0 / compliance;  // Eq. 3-29: arms in parallel
  }
  return k;
}

namespace {

// Checked before meshing, so a bad thickness is reported before the geometry.
void check_plate_inputs(const ValvePlateMaterial& material, double thickness,
                        const ValvePlateOptions& options) {
  require(std::isfinite(thickness) && thickness > 0.0, "thickness", "must be > 0 m");
  require(material.density > 0.0, "material.density", "must be > 0 kg/m^3 (modes)");
  require(options.mode_count >= 1, "options.mode_count", "must be >= 1");
}

}  // namespace

PlanformPlateModel valve_plate_model(meshes::TriangleMesh mesh, const ValvePlateMaterial& material,
                                     double thickness) {
  require(std::any_of(mesh.triangle_region.begin(), mesh.triangle_region.end(), is_plate),
          "mesh.triangle_region",
          "no plate-disc triangles (regions seat_hole = " +
              std::to_string(meshes::valve_regions::seat_hole) +
              ", seat_land = " + std::to_string(meshes::valve_regions::seat_land) + ")");
  // Anchors: every edge tag anchor_base + k present, ascending.
  std::set<int> anchors;
  for (const meshes::TaggedEdge& e : mesh.edges) {
    if (e.tag >= meshes::valve_edges::anchor_base) anchors.insert(e.tag);
  }
  require(!anchors.empty(), "mesh.edges",
          "no anchor edge (tag >= anchor_base = " +
              std::to_string(meshes::valve_edges::anchor_base) + "): the plate would be free");
  PlanformPlateModel model;
  PlanformSection section;
  const std::set<int> tags(mesh.triangle_region.begin(), mesh.triangle_region.end());
  section.regions.assign(tags.begin(), tags.end());
  PlanformLayer layer;
  layer.name = "plate";
  layer.youngs_modulus = material.youngs_modulus;
  layer.poisson_ratio = material.poisson_ratio;
  layer.density = material.density;
  layer.thickness = thickness;
  section.layers = {layer};
  model.sections = {section};
  for (int tag : anchors) model.supports.push_back({tag, EdgeCondition::clamped});
  model.mesh = std::move(mesh);
  return model;
}

ValvePlateCharacterization characterize_valve_plate(const PlanformPlate& plate,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options) {
  check_plate_inputs(material, thickness, options);
  ValvePlateCharacterization c;
  c.mesh = plate.mesh();
  c.mesh_quality = meshes::mesh_quality(c.mesh);
  c.dof_count = plate.dof_count();

  const std::set<int> tags(c.mesh.triangle_region.begin(), c.mesh.triangle_region.end());
  std::vector<int> disc;
  for (int r : tags) {
    if (is_plate(r)) disc.push_back(r);
  }
  require(!disc.empty(), "mesh.triangle_region", "no plate-disc triangles");
  // k_v: uniform p = 1 Pa on the plate disc; k_v = p A / mean w (work-conjugate mean).
  PlanformLoad pressure;
  for (int r : disc) pressure.region_pressure.push_back({r, 1.0});
  c.pressure_solution = plate.solve(pressure);
  const double A = plate.area(disc);
  c.stiffness = A / plate.mean_deflection(c.pressure_solution.dofs, disc);
  // Central point force (the planform puts a vertex at the centre).
  PlanformLoad point;
  point.point_forces = {{{0.0, 0.0}, 1.0}};
  const PlanformStaticSolution ps = plate.solve(point);
  int centre = 0;
  for (int v = 1; v < c.mesh.vertex_count(); ++v) {
    if (std::hypot(c.mesh.vertices[v].x, c.mesh.vertices[v].y) <
        std::hypot(c.mesh.vertices[centre].x, c.mesh.vertices[centre].y)) {
      centre = v;
    }
  }
  c.stiffness_point_load = 1.0 / ps.w[centre];

  c.modal = plate.solve_modes(options.mode_count);
  c.f1 = c.modal.frequency.front();
  c.effective_mass = c.stiffness / c.modal.omega_squared.front();  // Eq. 3-36
  for (int k = 0; k < options.mode_count; ++k) {
    c.modes.push_back(classify(c.mesh, c.modal.w[k], c.modal.frequency[k]));
    if (c.tilt_mode_frequency == 0.0 && c.modes.back().kind == ValveModeKind::tilt) {
      c.tilt_mode_frequency = c.modes.back().frequency;
    }
  }
  const double total_area = c.mesh_quality.area;
  c.plate_mass = material.density * thickness * A;
  c.total_mass = material.density * thickness * total_area;
  return c;
}

ValvePlateCharacterization characterize_valve_plate_mesh(meshes::TriangleMesh mesh,
                                                         const ValvePlateMaterial& material,
                                                         double thickness,
                                                         const ValvePlateOptions& options) {
  check_plate_inputs(material, thickness, options);
  const PlanformPlate plate(valve_plate_model(std::move(mesh), material, thickness));
  return characterize_valve_plate(plate, material, thickness, options);
}

ValvePlateCharacterization characterize_valve_plate(const meshes::TetheredValvePlanform& valve,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options) {
  check_plate_inputs(material, thickness, options);
  ValvePlateCharacterization c = characterize_valve_plate_mesh(
      meshes::mesh_tethered_valve(valve, options.mesh), material, thickness, options);
  c.beam_formula_stiffness = beam_formula_stiffness(valve, material.youngs_modulus, thickness);
  return c;
}

ValvePlateCharacterization characterize_valve_plate(const meshes::PolygonValvePlanform& valve,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options) {
  check_plate_inputs(material, thickness, options);
  return characterize_valve_plate_mesh(meshes::mesh_polygon_valve(valve, options.mesh), material,
                                       thickness, options);
}

}  // namespace microcomp::fem
