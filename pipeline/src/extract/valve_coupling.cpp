#include "microcomp/pipeline/valve_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "microcomp/core/errors.hpp"
#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/pipeline/loss_factors.hpp"
#include "microcomp/pipeline/planform_meshes.hpp"

namespace microcomp::pipeline {
namespace {

const std::vector<int> kPlateDisc = {meshes::valve_regions::seat_hole,
                                     meshes::valve_regions::seat_land};

}  // namespace

ValveStructure::ValveStructure(const Device& device, const Valve& valve) {
  plate_ = std::make_shared<fem::PlanformPlate>(fem::valve_plate_model(
      valve_planform_mesh(device, valve), valve_material(valve), valve.plate_thickness));
  const meshes::TriangleMesh& mesh = plate_->mesh();
  land_ = meshes::extract_submesh(mesh, {meshes::valve_regions::seat_land});
  film_.mesh = land_.mesh;
  film_.inlet_tag = meshes::valve_edges::hole_rim;
  film_.outlet_tag = meshes::valve_edges::plate_rim;
  film_.hole_area = std::numbers::pi * valve.seat_hole_radius * valve.seat_hole_radius;
  film_.initial_gap = valve.initial_gap;
  film_.validate();

  // Film load: the parent's P1 pressure-load matrix, columns of the land's vertices.
  const Eigen::SparseMatrix<double> full =
      plate_->pressure_load_matrix({meshes::valve_regions::seat_land});
  std::vector<Eigen::Triplet<double>> entries;
  const Eigen::SparseMatrix<double, Eigen::ColMajor> columns = full;
  for (std::size_t i = 0; i < land_.parent_vertex.size(); ++i)
    for (Eigen::SparseMatrix<double>::InnerIterator it(columns, land_.parent_vertex[i]); it; ++it)
      entries.emplace_back(static_cast<int>(it.row()), static_cast<int>(i), it.value());
  film_load_.resize(plate_->dof_count(), static_cast<int>(land_.parent_vertex.size()));
  film_load_.setFromTriplets(entries.begin(), entries.end());
  fem::PlanformLoad hole;
  hole.region_pressure = {{meshes::valve_regions::seat_hole, 1.0}};
  hole_load_ = plate_->load_vector(hole);

  // k_v once: a uniform pressure on the plate disc over its mean deflection.
  fem::PlanformLoad disc;
  for (int region : kPlateDisc) disc.region_pressure.emplace_back(region, 1.0);
  stiffness_ = plate_->area(kPlateDisc) / plate_mean_deflection(plate_->solve(disc).dofs);
}

cfd::StaticDeflection ValveStructure::static_deflection() const {
  return [plate = plate_, load = film_load_, hole = hole_load_, parent = land_.parent_vertex](
             const std::vector<double>& film_pressure, double inlet_pressure) {
    const Eigen::Map<const Eigen::VectorXd> p(film_pressure.data(),
                                              static_cast<Eigen::Index>(film_pressure.size()));
    const Eigen::VectorXd f = load * p + inlet_pressure * hole;
    const fem::PlanformStaticSolution x = plate->solve(f);
    std::vector<double> w(parent.size());
    for (std::size_t i = 0; i < parent.size(); ++i) w[i] = x.w[parent[i]];
    return w;
  };
}

cfd::ModalBasis ValveStructure::modal_basis(int count) const {
  const fem::PlanformModes modes = plate_->solve_modes(count);
  const std::size_t n = modes.frequency.size(), v = land_.parent_vertex.size();
  cfd::ModalBasis basis;
  basis.omega_squared = modes.omega_squared;
  basis.shapes.resize(n * v);
  basis.film_load.resize(n * v);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::VectorXd phi = modes.shapes.col(static_cast<Eigen::Index>(k));
    const Eigen::VectorXd film = film_load_.transpose() * phi;  // phi^T L
    for (std::size_t i = 0; i < v; ++i) {
      basis.shapes[k * v + i] = modes.w[k][land_.parent_vertex[i]];
      basis.film_load[k * v + i] = film[static_cast<Eigen::Index>(i)];
    }
    basis.inlet_load.push_back(hole_load_.dot(phi));
    basis.lift_per_mode.push_back(plate_mean_deflection(phi));
  }
  return basis;
}

fem::ValvePlateMaterial valve_material(const Valve& valve) {
  return {valve.material.youngs_modulus, valve.material.poisson_ratio, valve.material.density};
}

ValveRingDown valve_ring_down(const Device& device, const ValveStructure& structure, int mode_count,
                              double time_step) {
  ValveRingDown r;
  r.options.time_step = time_step;
  r.options.end_time = kRingDownEndTime;
  r.options.step_pressure = kRingDownStepPressure;
  r.options.output_every = kRingDownOutputEvery;
  r.mode_count = mode_count;
  r.transient = cfd::simulate_valve_transient(structure.film(), gas_properties(device),
                                              structure.modal_basis(mode_count), r.options);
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

double ValveStructure::plate_mean_deflection(const Eigen::VectorXd& dofs) const {
  return plate_->mean_deflection(dofs, kPlateDisc);
}

}  // namespace microcomp::pipeline
