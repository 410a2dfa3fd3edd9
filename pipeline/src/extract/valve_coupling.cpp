#include "microcomp/pipeline/valve_coupling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/pipeline/loss_factors.hpp"
#include "microcomp/pipeline/planform_meshes.hpp"

namespace microcomp::pipeline {
namespace {

const std::vector<int> kPlateDisc = {meshes::valve_regions::seat_hole,
                                     meshes::valve_regions::seat_land};

}  // namespace

namespace {

// The planform mesh options of a valve on its structural model (the device's
// mesh_size, else the model's own discretisation).
meshes::PlanformMeshOptions structure_mesh_options(const Valve& valve) {
  const double plate_radius =
      valve.tether ? valve.tether->plate_radius : valve.outline->plate_radius;
  return fem::structure_mesh_options(valve.structure_model, valve_mesh_options(valve), plate_radius,
                                     valve.plate_thickness);
}

// Unknowns of a valve's structural model on its planform mesh (V vertices, T
// triangles, about V + T edges): the solid's quadratic wedges carry three
// displacements at every vertex and edge midpoint on 2L + 1 node levels; the
// plate three DKT unknowns per vertex and two LST membrane displacements per
// vertex and edge midpoint.
double structure_unknowns(const Valve& valve, const meshes::TriangleMesh& mesh) {
  const double v = mesh.vertex_count(), t = mesh.triangle_count(), quadratic_nodes = v + (v + t);
  if (fem::is_solid(valve.structure_model))
    return 3.0 * quadratic_nodes * (2.0 * valve.solid_layers + 1.0);
  return 3.0 * v + 2.0 * quadratic_nodes;
}

// The cost budget of a valve's structure, from timed solves on one core (the
// factorisation and the modal solve): 790,000 plate unknowns take 62 s and
// 2.5 GB, 390,000 solid ones (quadratic wedges, denser) 45 s. Beyond the budget
// a design tool would run for minutes, so the mesh is refused before the solve
// with the numbers that set its size.
constexpr double kMaxPlateUnknowns = 6.0e5;  // about 47 s
constexpr double kMaxSolidUnknowns = 4.5e5;  // about 52 s

void check_structure_budget(const Device& device, const Valve& valve,
                            const meshes::TriangleMesh& mesh) {
  const bool solid = fem::is_solid(valve.structure_model);
  const double unknowns = structure_unknowns(valve, mesh);
  const double budget = solid ? kMaxSolidUnknowns : kMaxPlateUnknowns;
  if (unknowns <= budget) return;
  const std::size_t index = static_cast<std::size_t>(&valve - device.valves.data());
  const std::string planform =
      "valves[" + std::to_string(index) + "]." + (valve.outline ? "planform" : "tether");
  const std::string field = valve.tether_mesh_size > 0.0 ? planform + ".mesh_size" : planform;
  const std::string size = valve.tether_mesh_size > 0.0
                               ? "mesh_size " + format_number(valve.tether_mesh_size * 1e6) + " um"
                               : fmt::format("the {} model's automatic element size",
                                             fem::to_string(valve.structure_model));
  throw InputError(field,
                   fmt::format("the {} model of this mesh ({} triangles from {}{}) has about "
                               "{:.2g} unknowns, more than the budget of {:.2g} (about 50 s on "
                               "one core): give a larger mesh_size{}",
                               fem::to_string(valve.structure_model), mesh.triangle_count(), size,
                               solid ? ", " + std::to_string(valve.solid_layers) + " layers" : "",
                               unknowns, budget, solid ? " or fewer solid_layers" : ""),
                   device.location_of(field));
}

// The plate FE with Saint-Venant torsion on the arm segments (a tether gives their
// axes, an outline's are read off its mesh), unless the valve asks for the Kirchhoff
// plate.
std::vector<fem::ArmStrip> torsion_strips(const Valve& valve, const meshes::TriangleMesh& mesh) {
  if (valve.structure_model == fem::ValveStructureModel::kirchhoff_plate) return {};
  return valve.tether ? fem::arm_strips(*valve.tether) : fem::mesh_arm_strips(mesh);
}

}  // namespace

ValveStructure::ValveStructure(const Device& device, const Valve& valve) {
  meshes::TriangleMesh planform = valve_planform_mesh(device, valve, structure_mesh_options(valve));
  check_structure_budget(device, valve, planform);
  Eigen::SparseMatrix<double> land_load;
  if (fem::is_solid(valve.structure_model)) {
    solid_ = std::make_shared<const fem::ExtrudedSolid>(fem::valve_solid_model(
        std::move(planform), valve_material(valve), valve.plate_thickness, valve.solid_layers));
    // The gas film wets the bottom face (the seat side); the inlet pushes it along +z.
    land_load = solid_->pressure_load_matrix({meshes::valve_regions::seat_land}, fem::Face::bottom);
    hole_load_ = solid_->face_load({meshes::valve_regions::seat_hole}, fem::Face::bottom,
                                   [](const Eigen::Vector3d&) { return Eigen::Vector3d(0, 0, 1); });
  } else {
    std::vector<fem::ArmStrip> strips = torsion_strips(valve, planform);
    plate_ = std::make_shared<const fem::PlanformPlate>(fem::valve_plate_model(
        std::move(planform), valve_material(valve), valve.plate_thickness, strips));
    land_load = plate_->pressure_load_matrix({meshes::valve_regions::seat_land});
    fem::PlanformLoad hole;
    hole.region_pressure = {{meshes::valve_regions::seat_hole, 1.0}};
    hole_load_ = plate_->load_vector(hole);
  }
  const meshes::TriangleMesh& mesh = plate_ ? plate_->mesh() : solid_->model().planform;
  land_ = meshes::extract_submesh(mesh, {meshes::valve_regions::seat_land});
  film_.mesh = land_.mesh;
  film_.inlet_tag = meshes::valve_edges::hole_rim;
  film_.outlet_tag = meshes::valve_edges::plate_rim;
  film_.hole_area = std::numbers::pi * valve.seat_hole_radius * valve.seat_hole_radius;
  film_.initial_gap = valve.initial_gap;
  film_.validate();

  // Film load: the P1 pressure-load matrix, columns of the land's vertices.
  std::vector<Eigen::Triplet<double>> entries;
  const Eigen::SparseMatrix<double, Eigen::ColMajor> columns = land_load;
  for (std::size_t i = 0; i < land_.parent_vertex.size(); ++i)
    for (Eigen::SparseMatrix<double>::InnerIterator it(columns, land_.parent_vertex[i]); it; ++it)
      entries.emplace_back(static_cast<int>(it.row()), static_cast<int>(i), it.value());
  film_load_.resize(dof_count(), static_cast<int>(land_.parent_vertex.size()));
  film_load_.setFromTriplets(entries.begin(), entries.end());

  // k_v once: a uniform pressure on the plate disc over its mean deflection.
  const Eigen::VectorXd disc = hole_load_ + land_load * Eigen::VectorXd::Ones(land_load.cols());
  const double area = plate_ ? plate_->area(kPlateDisc) : solid_->area(kPlateDisc);
  stiffness_ = area / disc_mean_deflection(solve(disc));
}

int ValveStructure::dof_count() const { return plate_ ? plate_->dof_count() : solid_->dof_count(); }

Eigen::VectorXd ValveStructure::solve(const Eigen::VectorXd& load) const {
  return plate_ ? plate_->solve_static(load).dofs : solid_->solve_static(load).dofs;
}

std::vector<double> ValveStructure::vertex_w(const Eigen::VectorXd& dofs) const {
  if (plate_) return plate_->vertex_deflection(dofs);
  return solid_->vertex_w(solid_->expand(dofs), 0);
}

double ValveStructure::disc_mean_deflection(const Eigen::VectorXd& dofs) const {
  if (plate_) return plate_->mean_deflection(dofs, kPlateDisc);
  return solid_->mean_face_deflection(solid_->expand(dofs), kPlateDisc, fem::Face::bottom);
}

cfd::StaticDeflection ValveStructure::static_deflection() const {
  // A copy of what it needs (the models are shared), so it may outlive this object.
  return [self = *this](const std::vector<double>& film_pressure, double inlet_pressure) {
    const Eigen::Map<const Eigen::VectorXd> p(film_pressure.data(),
                                              static_cast<Eigen::Index>(film_pressure.size()));
    const std::vector<double> all =
        self.vertex_w(self.solve(self.film_load_ * p + inlet_pressure * self.hole_load_));
    std::vector<double> w(self.land_.parent_vertex.size());
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = all[self.land_.parent_vertex[i]];
    return w;
  };
}

cfd::ModalBasis ValveStructure::modal_basis(int count) const {
  cfd::ModalBasis basis;
  Eigen::MatrixXd shapes;
  if (plate_) {
    const fem::PlanformModes modes = plate_->solve_modes(count);
    basis.omega_squared = modes.omega_squared;
    shapes = modes.shapes;
  } else {
    const fem::SolidModes modes = solid_->solve_modes(count);
    basis.omega_squared = modes.omega_squared;
    shapes = modes.shapes;
  }
  const std::size_t n = basis.omega_squared.size(), v = land_.parent_vertex.size();
  basis.shapes.resize(n * v);
  basis.film_load.resize(n * v);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::VectorXd phi = shapes.col(static_cast<Eigen::Index>(k));
    const Eigen::VectorXd film = film_load_.transpose() * phi;  // phi^T L
    const std::vector<double> w = vertex_w(phi);
    for (std::size_t i = 0; i < v; ++i) {
      basis.shapes[k * v + i] = w[land_.parent_vertex[i]];
      basis.film_load[k * v + i] = film[static_cast<Eigen::Index>(i)];
    }
    basis.inlet_load.push_back(hole_load_.dot(phi));
    basis.lift_per_mode.push_back(disc_mean_deflection(phi));
  }
  return basis;
}

fem::ValvePlateCharacterization characterize_valve(const Device& device, const Valve& valve,
                                                   const ValveStructure* structure) {
  fem::ValvePlateOptions options;
  options.mesh = structure_mesh_options(valve);
  options.model = valve.structure_model;
  options.solid_layers = valve.solid_layers;
  const fem::ValvePlateMaterial material = valve_material(valve);
  fem::ValvePlateCharacterization c;
  if (structure && structure->plate()) {
    c = fem::characterize_valve_plate(*structure->plate(), material, valve.plate_thickness,
                                      options);
  } else if (structure && structure->solid()) {
    c = fem::characterize_valve_plate(*structure->solid(), material, valve.plate_thickness,
                                      options);
  } else {
    meshes::TriangleMesh mesh = valve_planform_mesh(device, valve, options.mesh);
    check_structure_budget(device, valve, mesh);
    std::vector<fem::ArmStrip> strips = torsion_strips(valve, mesh);
    c = fem::characterize_valve_plate_mesh(std::move(mesh), material, valve.plate_thickness,
                                           options, strips);
  }
  // The beam formula needs the arm chains: the tether's, or an outline's when its arms
  // are chains of straight beams.
  if (valve.tether) {
    c.beam_formula_stiffness = fem::beam_formula_stiffness(
        *valve.tether, valve.material.youngs_modulus, valve.plate_thickness);
  } else if (const auto chains = meshes::outline_arm_chains(*valve.outline)) {
    c.beam_formula_stiffness =
        fem::beam_formula_stiffness(*chains, valve.material.youngs_modulus, valve.plate_thickness);
  }
  return c;
}

fem::ValvePlateMaterial valve_material(const Valve& valve) {
  return {valve.material.youngs_modulus, valve.material.poisson_ratio, valve.material.density};
}

double lift_mode_frequency(const cfd::ModalBasis& basis) {
  MICROCOMP_ASSERT(basis.mode_count() > 0);
  int best = 0;
  for (int k = 1; k < basis.mode_count(); ++k)
    if (std::abs(basis.lift_per_mode[k]) > std::abs(basis.lift_per_mode[best])) best = k;
  return std::sqrt(basis.omega_squared[best]) / (2.0 * std::numbers::pi);
}

ValveRingDown valve_ring_down(const Device& device, const ValveStructure& structure, int mode_count,
                              std::optional<double> time_step) {
  ValveRingDown r;
  const cfd::ModalBasis basis = structure.modal_basis(mode_count);
  const double period = 1.0 / lift_mode_frequency(basis);
  r.options.time_step =
      time_step.value_or(std::min(kRingDownTimeStep, period / kRingDownStepsPerPeriod));
  r.options.end_time = kRingDownPeriods * period;
  r.options.step_pressure = kRingDownStepPressure;
  r.options.output_every = kRingDownOutputEvery;
  r.mode_count = mode_count;
  r.transient = cfd::simulate_valve_transient(structure.film(), device.gas, basis, r.options);
  fit::RingDownRecord record;
  for (const cfd::ValveTransientSample& s : r.transient.samples) {
    record.time.push_back(s.time);
    record.displacement.push_back(s.lift);
  }
  fit::RingDownOptions options;
  options.stiffness = structure.stiffness();
  r.fit = fit::fit_ring_down(record, options);
  return r;
}

}  // namespace microcomp::pipeline
