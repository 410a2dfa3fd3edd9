// The tethered valve as the fluid-structure coupling sees it: the planform
// plate FE (fem/) of the valve, its gas film under the seat land (cfd/), and the
// two views of the plate the coupling takes as plain data (cfd/valve_fsi.hpp):
// a static deflection callback and a mass-normalised modal basis at the film
// vertices. Only pipeline/ knows both sides.
#pragma once

#include <Eigen/SparseCore>
#include <memory>
#include <vector>

#include "microcomp/cfd/valve_fsi.hpp"
#include "microcomp/fem/planform_plate.hpp"
#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/fit/ring_down.hpp"
#include "microcomp/meshes/planform.hpp"
#include "microcomp/pipeline/device.hpp"

namespace microcomp::pipeline {

/// The valve's plate material (one isotropic layer: E, nu, rho).
fem::ValvePlateMaterial valve_material(const Valve& valve);

class ValveStructure {
 public:
  /// Meshes the valve's planform, builds the plate FE (clamped at the anchors,
  /// one SU-8 layer of the plate thickness) and the film on the seat land
  /// (inlet = hole rim, outlet = plate rim, gap = the valve's initial_gap).
  /// @throws InputError if the valve has no tether or no initial gap
  ValveStructure(const Device& device, const Valve& valve);

  const fem::PlanformPlate& plate() const { return *plate_; }
  const cfd::ValveFilm& film() const { return film_; }

  /// w at the film vertices under the film pressure (film vertices) and p_in on the hole.
  cfd::StaticDeflection static_deflection() const;

  /// The first `count` plate modes at the film vertices (cfd::ModalBasis).
  cfd::ModalBasis modal_basis(int count) const;

  /// Plate-disc mean deflection of a free-DOF vector (seat hole + seat land), m.
  double plate_mean_deflection(const Eigen::VectorXd& dofs) const;

  /// k_v: a uniform pressure on the plate disc times its area over the mean
  /// plate deflection, N/m (the same definition as fem::characterize_valve_plate).
  double stiffness() const { return stiffness_; }

 private:
  std::shared_ptr<fem::PlanformPlate> plate_;
  meshes::SubMesh land_;
  cfd::ValveFilm film_;
  Eigen::SparseMatrix<double> film_load_;  // free DOFs x film vertices
  Eigen::VectorXd hole_load_;              // free DOFs, unit pressure on the seat hole
  double stiffness_ = 0.0;                 // k_v, N/m
};

/// The valve transient of Section 3.2.6 and its fitted ring-down.
/// Time step and mode count: converged values of the study in
/// tests/pipeline/test_valve_dynamics.cpp (planform FE modes of the default valve).
inline constexpr double kRingDownTimeStep = 1e-6;     // s
inline constexpr double kRingDownEndTime = 3e-3;      // s, > 10 periods at 4-7 kHz
inline constexpr double kRingDownStepPressure = 7e3;  // Pa, Section 3.2.6
inline constexpr int kRingDownModes = 6;
inline constexpr int kRingDownOutputEvery = 2;  // trace sample every 2 steps

struct ValveRingDown {
  cfd::ValveTransientOptions options;
  int mode_count = 0;
  cfd::ValveTransient transient;
  fit::RingDownFit fit;  ///< of the plate-disc mean lift, with k_v for m_eff
};

/// Steps the inlet pressure to 7 kPa, integrates the modal plate with the
/// squeeze film and fits the lift's ring-down.
/// @throws SolverError from the transient, InputError if the fit cannot start
ValveRingDown valve_ring_down(const Device& device, const ValveStructure& structure,
                              int mode_count = kRingDownModes,
                              double time_step = kRingDownTimeStep);

}  // namespace microcomp::pipeline
