#include "microcomp/fem/valve_plate.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <utility>

#include "microcomp/core/errors.hpp"
#include "microcomp/fem/bar_section.hpp"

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

// What the classification needs of one mode, whatever the structural model.
struct ModeMotion {
  double frequency = 0.0, omega_squared = 0.0;
  std::vector<double> w;  // vertex w over the planform (the solid's mid-plane), m
  double out_of_plane = 0.0;
  double disc_amplitude = 0.0;
};

ValveMode classify(const meshes::TriangleMesh& mesh, const ModeMotion& motion, double stiffness) {
  ValveMode mode;
  mode.frequency = motion.frequency;
  mode.out_of_plane_fraction = motion.out_of_plane;
  mode.disc_amplitude = motion.disc_amplitude;
  mode.compliance_share =
      stiffness * motion.disc_amplitude * motion.disc_amplitude / motion.omega_squared;
  const std::vector<double>& w = motion.w;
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
  // Thresholds: half the kinetic energy in the plane makes an in-plane mode (its w
  // cosines then describe a by-product); 0.9 = 81 % of the plate's w in that rigid
  // shape; an "arm" mode moves the plate less than a fifth of the largest arm motion.
  if (motion.out_of_plane < 0.5) {
    mode.kind = ValveModeKind::in_plane;
  } else if (plate_max < 0.2 * all_max) {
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

// Modes, f1, the piston mode and m_eff = 1 / a_p^2, the tilt mode, the in-plane flag.
void summarize_modes(ValvePlateCharacterization& c, const std::vector<ModeMotion>& motions) {
  int piston = -1;
  for (std::size_t k = 0; k < motions.size(); ++k) {
    c.modes.push_back(classify(c.mesh, motions[k], c.stiffness));
    const ValveMode& m = c.modes.back();
    if (c.tilt_mode_frequency == 0.0 && m.kind == ValveModeKind::tilt)
      c.tilt_mode_frequency = m.frequency;
    if (m.kind != ValveModeKind::in_plane &&
        (piston < 0 || m.compliance_share > c.modes[piston].compliance_share))
      piston = static_cast<int>(k);
  }
  c.f1 = c.modes.front().frequency;
  if (piston < 0) {
    throw SolverError("valve mode classification",
                      "none of the " + std::to_string(motions.size()) +
                          " lowest modes moves out of the plane: ask for more modes");
  }
  const ValveMode& p = c.modes[piston];
  c.piston_mode_frequency = p.frequency;
  c.piston_compliance_share = p.compliance_share;
  c.effective_mass = 1.0 / (p.disc_amplitude * p.disc_amplitude);
  for (int k = 0; k < piston; ++k)
    if (c.modes[k].kind == ValveModeKind::in_plane) c.in_plane_mode_below_piston = true;
}

const std::vector<int>& plate_disc_regions() {
  static const std::vector<int> disc = {meshes::valve_regions::seat_hole,
                                        meshes::valve_regions::seat_land};
  return disc;
}

std::vector<int> disc_regions_of(const meshes::TriangleMesh& mesh) {
  const std::set<int> tags(mesh.triangle_region.begin(), mesh.triangle_region.end());
  std::vector<int> disc;
  for (int r : plate_disc_regions())
    if (tags.count(r)) disc.push_back(r);
  MICROCOMP_REQUIRE(!disc.empty(), "mesh.triangle_region", "no plate-disc triangles");
  return disc;
}

double point_segment_distance(meshes::Point2 p, meshes::Point2 a, meshes::Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  const double s =
      l2 > 0.0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - a.x - s * dx, p.y - a.y - s * dy);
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
    case ValveModeKind::in_plane:
      return "in_plane";
    case ValveModeKind::other:
      break;
  }
  return "other";
}

const char* to_string(ValveStructureModel model) {
  switch (model) {
    case ValveStructureModel::kirchhoff_plate:
      return "kirchhoff_plate";
    case ValveStructureModel::solid:
      return "solid";
    case ValveStructureModel::coarse_solid:
      return "coarse_solid";
    case ValveStructureModel::plate:
      break;
  }
  return "plate";
}

bool is_solid(ValveStructureModel model) {
  return model == ValveStructureModel::solid || model == ValveStructureModel::coarse_solid;
}

meshes::PlanformMeshOptions structure_mesh_options(ValveStructureModel model,
                                                   meshes::PlanformMeshOptions mesh,
                                                   double plate_radius, double thickness) {
  if (model == ValveStructureModel::coarse_solid) {
    mesh.elements_across_arm = 1.0;
    mesh.elements_across_radius = 4.0;
    if (mesh.plate_element_size == 0.0)
      mesh.plate_element_size =
          std::max(mesh.element_size, std::min(4.0 * thickness, plate_radius / 4.0));
  } else if (model == ValveStructureModel::solid && mesh.plate_element_size == 0.0) {
    mesh.plate_element_size = std::max(mesh.element_size, thickness);
  }
  return mesh;
}

std::vector<ArmStrip> arm_strips(const meshes::TetheredValvePlanform& valve) {
  valve.validate();
  std::vector<ArmStrip> strips;
  for (std::size_t k = 0; k < valve.arms.size(); ++k) {
    const std::vector<meshes::Point2> line = meshes::arm_centerline(valve, static_cast<int>(k));
    for (std::size_t i = 0; i < valve.arms[k].segments.size(); ++i)
      strips.push_back(
          {static_cast<int>(k), line[i], line[i + 1], valve.arms[k].segments[i].width});
  }
  return strips;
}

std::vector<ArmStrip> mesh_arm_strips(const meshes::TriangleMesh& mesh) {
  // Free sides of each arm: arm_side boundary edges, assigned to the arm of the
  // triangle that has them.
  std::map<std::pair<int, int>, int> edge_region;
  for (int e = 0; e < mesh.triangle_count(); ++e)
    for (int i = 0; i < 3; ++i) {
      const int a = mesh.triangles[e][i], b = mesh.triangles[e][(i + 1) % 3];
      edge_region[{std::min(a, b), std::max(a, b)}] = mesh.triangle_region[e];
    }
  struct Side {
    meshes::Point2 a, b;
  };
  std::map<int, std::vector<Side>> sides;  // by arm region
  for (const meshes::TaggedEdge& e : mesh.edges) {
    if (e.tag != meshes::valve_edges::arm_side || !e.boundary) continue;
    const auto it = edge_region.find({std::min(e.a, e.b), std::max(e.a, e.b)});
    if (it != edge_region.end())
      sides[it->second].push_back({mesh.vertices[e.a], mesh.vertices[e.b]});
  }
  std::vector<ArmStrip> strips;
  for (int e = 0; e < mesh.triangle_count(); ++e) {
    const int region = mesh.triangle_region[e];
    if (region < meshes::valve_regions::arm_base || !sides.count(region)) continue;
    const auto& t = mesh.triangles[e];
    const meshes::Point2 c = {
        (mesh.vertices[t[0]].x + mesh.vertices[t[1]].x + mesh.vertices[t[2]].x) / 3.0,
        (mesh.vertices[t[0]].y + mesh.vertices[t[1]].y + mesh.vertices[t[2]].y) / 3.0};
    const std::vector<Side>& list = sides.at(region);
    const Side* nearest = nullptr;
    double d1 = 0.0;
    for (const Side& sd : list) {
      const double d = point_segment_distance(c, sd.a, sd.b);
      if (!nearest || d < d1) nearest = &sd, d1 = d;
    }
    const double lx = nearest->b.x - nearest->a.x, ly = nearest->b.y - nearest->a.y;
    const double len = std::hypot(lx, ly);
    const double ux = lx / len, uy = ly / len;
    // Offsets along the nearest side's normal n: of the centroid, s_c, and of another
    // side's start, s_o. The facing side is parallel within 25 deg, lies beyond the
    // centroid (same sign, |s_o| > |s_c|) with the centroid's foot on it; the width is
    // the distance between the two lines.
    const double nx = -uy, ny = ux;
    const double s_c = (c.x - nearest->a.x) * nx + (c.y - nearest->a.y) * ny;
    double width = -1.0;
    for (const Side& sd : list) {
      const double sx = sd.b.x - sd.a.x, sy = sd.b.y - sd.a.y, sl = std::hypot(sx, sy);
      if (std::abs(sx * ux + sy * uy) < std::cos(25.0 * std::numbers::pi / 180.0) * sl) continue;
      const double s_o = 0.5 * ((sd.a.x + sd.b.x) - 2.0 * nearest->a.x) * nx +
                         0.5 * ((sd.a.y + sd.b.y) - 2.0 * nearest->a.y) * ny;
      if (s_o * s_c <= 0.0 || std::abs(s_o) <= std::abs(s_c)) continue;
      const double gap = std::abs(s_o - s_c);
      if (point_segment_distance(c, sd.a, sd.b) > 1.25 * gap) continue;
      if (width < 0.0 || std::abs(s_o) < width) width = std::abs(s_o);
    }
    if (width < 0.0) continue;
    strips.push_back({region - meshes::valve_regions::arm_base,
                      {c.x - 0.5 * len * ux, c.y - 0.5 * len * uy},
                      {c.x + 0.5 * len * ux, c.y + 0.5 * len * uy},
                      width});
  }
  return strips;
}

std::vector<StripTorsion> arm_strip_torsion(const meshes::TriangleMesh& mesh,
                                            const std::vector<ArmStrip>& strips, double thickness) {
  std::vector<StripTorsion> out;
  if (strips.empty()) return out;
  for (int e = 0; e < mesh.triangle_count(); ++e) {
    const int arm = mesh.triangle_region[e] - meshes::valve_regions::arm_base;
    if (arm < 0) continue;
    const auto& t = mesh.triangles[e];
    const meshes::Point2 c = {
        (mesh.vertices[t[0]].x + mesh.vertices[t[1]].x + mesh.vertices[t[2]].x) / 3.0,
        (mesh.vertices[t[0]].y + mesh.vertices[t[1]].y + mesh.vertices[t[2]].y) / 3.0};
    const ArmStrip* best = nullptr;
    double best_distance = 0.0;
    for (const ArmStrip& s : strips) {
      if (s.arm != arm) continue;
      const double d = point_segment_distance(c, s.start, s.end);
      if (!best || d < best_distance) best = &s, best_distance = d;
    }
    if (!best) continue;
    out.push_back({e, std::atan2(best->end.y - best->start.y, best->end.x - best->start.x),
                   std::min(1.0, strip_torsion_ratio(best->width, thickness))});
  }
  return out;
}

double beam_formula_stiffness(const meshes::TetheredValvePlanform& valve, double youngs_modulus,
                              double thickness) {
  valve.validate();
  return beam_formula_stiffness(valve.arms, youngs_modulus, thickness);
}

double beam_formula_stiffness(const std::vector<meshes::TetherArm>& arms, double youngs_modulus,
                              double thickness) {
  MICROCOMP_REQUIRE(std::isfinite(youngs_modulus) && youngs_modulus > 0.0, "youngs_modulus",
                    "must be > 0 Pa");
  MICROCOMP_REQUIRE(std::isfinite(thickness) && thickness > 0.0, "thickness", "must be > 0 m");
  const double t3 = thickness * thickness * thickness;
  double k = 0.0;
  for (const meshes::TetherArm& arm : arms) {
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
  MICROCOMP_REQUIRE(std::isfinite(thickness) && thickness > 0.0, "thickness", "must be > 0 m");
  MICROCOMP_REQUIRE(material.density > 0.0, "material.density", "must be > 0 kg/m^3 (modes)");
  MICROCOMP_REQUIRE(options.mode_count >= 1, "options.mode_count", "must be >= 1");
}

}  // namespace

namespace {

// The anchor edge tags of a valve mesh, ascending.
std::vector<int> anchor_tags(const meshes::TriangleMesh& mesh) {
  MICROCOMP_REQUIRE(std::any_of(mesh.triangle_region.begin(), mesh.triangle_region.end(), is_plate),
                    "mesh.triangle_region",
                    "no plate-disc triangles (regions seat_hole = " +
                        std::to_string(meshes::valve_regions::seat_hole) +
                        ", seat_land = " + std::to_string(meshes::valve_regions::seat_land) + ")");
  std::set<int> anchors;
  for (const meshes::TaggedEdge& e : mesh.edges) {
    if (e.tag >= meshes::valve_edges::anchor_base) anchors.insert(e.tag);
  }
  MICROCOMP_REQUIRE(
      !anchors.empty(), "mesh.edges",
      "no anchor edge (tag >= anchor_base = " + std::to_string(meshes::valve_edges::anchor_base) +
          "): the plate would be free");
  return {anchors.begin(), anchors.end()};
}

// What every structural model reports first: the model, the mesh and its size.
ValvePlateCharacterization start_characterization(ValveStructureModel model,
                                                  const meshes::TriangleMesh& mesh, int dof_count) {
  ValvePlateCharacterization c;
  c.model = model;
  c.mesh = mesh;
  c.mesh_quality = meshes::mesh_quality(c.mesh);
  c.dof_count = dof_count;
  return c;
}

void finish_masses(ValvePlateCharacterization& c, const ValvePlateMaterial& material,
                   double thickness, double disc_area) {
  c.plate_mass = material.density * thickness * disc_area;
  c.total_mass = material.density * thickness * c.mesh_quality.area;
}

}  // namespace

PlanformPlateModel valve_plate_model(meshes::TriangleMesh mesh, const ValvePlateMaterial& material,
                                     double thickness, const std::vector<ArmStrip>& strips) {
  const std::vector<int> anchors = anchor_tags(mesh);
  PlanformPlateModel model;
  PlanformSection section;
  const std::set<int> tags(mesh.triangle_region.begin(), mesh.triangle_region.end());
  section.regions.assign(tags.begin(), tags.end());
  Layer layer;
  layer.name = "plate";
  layer.youngs_modulus = material.youngs_modulus;
  layer.poisson_ratio = material.poisson_ratio;
  layer.density = material.density;
  layer.thickness = thickness;
  section.layers = {layer};
  model.sections = {section};
  for (int tag : anchors) model.supports.push_back({tag, EdgeCondition::clamped});
  model.strip_torsion = arm_strip_torsion(mesh, strips, thickness);
  model.mesh = std::move(mesh);
  return model;
}

ExtrudedSolidModel valve_solid_model(meshes::TriangleMesh mesh, const ValvePlateMaterial& material,
                                     double thickness, int layers) {
  const std::vector<int> anchors = anchor_tags(mesh);
  ExtrudedSolidModel model;
  model.thickness = thickness;
  model.layers = layers;
  model.material = {material.youngs_modulus, material.poisson_ratio, material.density};
  for (int tag : anchors) model.supports.push_back(SolidFaceSupport::clamped(tag));
  model.planform = std::move(mesh);
  return model;
}

ValvePlateCharacterization characterize_valve_plate(const PlanformPlate& plate,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options) {
  check_plate_inputs(material, thickness, options);
  MICROCOMP_REQUIRE(!is_solid(options.model), "options.model",
                    "an assembled plate cannot be characterised as a solid");
  ValvePlateCharacterization c = start_characterization(plate.model().strip_torsion.empty()
                                                            ? ValveStructureModel::kirchhoff_plate
                                                            : ValveStructureModel::plate,
                                                        plate.mesh(), plate.dof_count());
  c.torsion_corrected_triangles = static_cast<int>(plate.model().strip_torsion.size());
  const std::vector<int> disc = disc_regions_of(c.mesh);

  // k_v: uniform p = 1 Pa on the plate disc; k_v = p A / mean w (work-conjugate mean).
  PlanformLoad pressure;
  for (int r : disc) pressure.region_pressure.push_back({r, 1.0});
  c.pressure_solution = plate.solve_static(pressure);
  const double A = plate.area(disc);
  c.stiffness = A / plate.mean_deflection(c.pressure_solution.dofs, disc);
  // Central point force (the planform puts a vertex at the centre).
  PlanformLoad point;
  point.point_forces = {{{0.0, 0.0}, 1.0}};
  const PlanformStaticSolution ps = plate.solve_static(point);
  int centre = 0;
  for (int v = 1; v < c.mesh.vertex_count(); ++v) {
    if (std::hypot(c.mesh.vertices[v].x, c.mesh.vertices[v].y) <
        std::hypot(c.mesh.vertices[centre].x, c.mesh.vertices[centre].y)) {
      centre = v;
    }
  }
  c.stiffness_point_load = 1.0 / ps.w[centre];

  c.modal = plate.solve_modes(options.mode_count);
  std::vector<ModeMotion> motions;
  for (int k = 0; k < options.mode_count; ++k) {
    const Eigen::VectorXd phi = c.modal.shapes.col(k);
    motions.push_back({c.modal.frequency[k], c.modal.omega_squared[k], c.modal.w[k],
                       plate.out_of_plane_fraction(phi), plate.mean_deflection(phi, disc)});
  }
  summarize_modes(c, motions);
  finish_masses(c, material, thickness, A);
  return c;
}

ValvePlateCharacterization characterize_valve_plate(const ExtrudedSolid& solid,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options) {
  check_plate_inputs(material, thickness, options);
  ValvePlateCharacterization c =
      start_characterization(is_solid(options.model) ? options.model : ValveStructureModel::solid,
                             solid.model().planform, solid.dof_count());
  c.solid_layers = solid.model().layers;
  const std::vector<int> disc = disc_regions_of(c.mesh);
  const int mid = solid.levels() / 2;

  // k_v: 1 Pa on the bottom face of the plate disc (the seat side), along +z.
  const SolidStaticSolution x = solid.solve_static(solid.face_load(
      disc, Face::bottom, [](const Eigen::Vector3d&) { return Eigen::Vector3d(0, 0, 1.0); }));
  const double A = solid.area(disc);
  c.stiffness = A / solid.mean_face_deflection(x, disc, Face::bottom);
  c.pressure_solution.w = solid.vertex_w(x, mid);

  const SolidModes modes = solid.solve_modes(options.mode_count);
  c.modal.frequency = modes.frequency;
  c.modal.omega_squared = modes.omega_squared;
  std::vector<ModeMotion> motions;
  for (int k = 0; k < options.mode_count; ++k) {
    const Eigen::VectorXd phi = modes.shapes.col(k);
    const SolidStaticSolution shape = solid.expand(phi);
    c.modal.w.push_back(solid.vertex_w(shape, mid));
    motions.push_back({modes.frequency[k], modes.omega_squared[k], c.modal.w.back(),
                       solid.out_of_plane_fraction(phi),
                       solid.mean_face_deflection(shape, disc, Face::bottom)});
  }
  summarize_modes(c, motions);
  finish_masses(c, material, thickness, A);
  return c;
}

ValvePlateCharacterization characterize_valve_plate_mesh(meshes::TriangleMesh mesh,
                                                         const ValvePlateMaterial& material,
                                                         double thickness,
                                                         const ValvePlateOptions& options,
                                                         const std::vector<ArmStrip>& strips) {
  check_plate_inputs(material, thickness, options);
  if (is_solid(options.model)) {
    MICROCOMP_REQUIRE(options.solid_layers >= 1, "options.solid_layers", "must be >= 1");
    const ExtrudedSolid solid(
        valve_solid_model(std::move(mesh), material, thickness, options.solid_layers));
    return characterize_valve_plate(solid, material, thickness, options);
  }
  // The production plate needs the arms' axes: the given strips, else read off the mesh.
  std::vector<ArmStrip> axes;
  if (options.model == ValveStructureModel::plate)
    axes = strips.empty() ? mesh_arm_strips(mesh) : strips;
  const PlanformPlate plate(valve_plate_model(std::move(mesh), material, thickness, axes));
  return characterize_valve_plate(plate, material, thickness, options);
}

ValvePlateCharacterization characterize_valve_plate(const meshes::TetheredValvePlanform& valve,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options) {
  check_plate_inputs(material, thickness, options);
  ValvePlateCharacterization c = characterize_valve_plate_mesh(
      meshes::mesh_tethered_valve(valve, structure_mesh_options(options.model, options.mesh,
                                                                valve.plate_radius, thickness)),
      material, thickness, options, arm_strips(valve));
  c.beam_formula_stiffness = beam_formula_stiffness(valve, material.youngs_modulus, thickness);
  return c;
}

ValvePlateCharacterization characterize_valve_plate(const meshes::PolygonValvePlanform& valve,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options) {
  check_plate_inputs(material, thickness, options);
  ValvePlateCharacterization c = characterize_valve_plate_mesh(
      meshes::mesh_polygon_valve(valve, structure_mesh_options(options.model, options.mesh,
                                                               valve.plate_radius, thickness)),
      material, thickness, options);
  if (const auto chains = meshes::outline_arm_chains(valve))
    c.beam_formula_stiffness = beam_formula_stiffness(*chains, material.youngs_modulus, thickness);
  return c;
}

}  // namespace microcomp::fem
