// The tethered valve as the fluid-structure coupling sees it: the structural
// model (fem/: plate FE or 3-D solid) of the valve, its gas film under the seat
// land (cfd/), and the
// two views of the plate the coupling takes as plain data (cfd/valve_fsi.hpp):
// a static deflection callback and a mass-normalised modal basis at the film
// vertices. Only pipeline/ knows both sides.
#pragma once

#include <Eigen/SparseCore>
#include <memory>
#include <optional>
#include <vector>

#include "microcomp/cfd/valve_fsi.hpp"
#include "microcomp/fem/extruded_solid.hpp"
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
  /// Meshes the valve's planform, builds its structural model (valves[].model: the
  /// plate FE, or the 3-D solid; clamped at the anchors, one SU-8 layer of the plate
  /// thickness) and the film on the seat land (inlet = hole rim, outlet = plate rim,
  /// gap = the valve's initial_gap). The solid meshes the plate disc no finer than
  /// the plate thickness.
  /// @throws InputError if the valve has no tether or no initial gap
  ValveStructure(const Device& device, const Valve& valve);

  /// The plate FE, or nullptr for a solid structure.
  const fem::PlanformPlate* plate() const { return plate_.get(); }
  /// The solid FE, or nullptr for a plate structure.
  const fem::ExtrudedSolid* solid() const { return solid_.get(); }
  int dof_count() const;
  const cfd::ValveFilm& film() const { return film_; }

  /// w at the film vertices (the plate's, or the solid's bottom face, which the gas
  /// film wets) under the film pressure (film vertices) and p_in on the hole.
  cfd::StaticDeflection static_deflection() const;

  /// The first `count` modes at the film vertices (cfd::ModalBasis).
  cfd::ModalBasis modal_basis(int count) const;

  /// k_v: a uniform pressure on the plate disc times its area over the mean
  /// plate deflection, N/m (the same definition as fem::characterize_valve_plate).
  double stiffness() const { return stiffness_; }

 private:
  // Free-DOF vector -> w at every planform vertex, and the plate disc's mean w.
  std::vector<double> vertex_w(const Eigen::VectorXd& dofs) const;
  double disc_mean_deflection(const Eigen::VectorXd& dofs) const;
  Eigen::VectorXd solve(const Eigen::VectorXd& load) const;

  std::shared_ptr<const fem::PlanformPlate> plate_;
  std::shared_ptr<const fem::ExtrudedSolid> solid_;
  meshes::SubMesh land_;
  cfd::ValveFilm film_;
  Eigen::SparseMatrix<double> film_load_;  // free DOFs x film vertices
  Eigen::VectorXd hole_load_;              // free DOFs, unit pressure on the seat hole
  double stiffness_ = 0.0;                 // k_v, N/m
};

/// k_v, m_eff and the modes of a valve on its structural model (valves[].model), with
/// the beam formula for a tether: on the coupling's plate when one is given and the
/// model is a plate (one factorisation for both), else on a mesh of its own (the solid
/// meshes the plate disc no finer than the plate thickness).
/// @throws InputError (geometry, material); SolverError
fem::ValvePlateCharacterization characterize_valve(const Device& device, const Valve& valve,
                                                   const ValveStructure* structure);

/// The valve transient of Section 3.2.6 and its fitted ring-down.
/// Time step and mode count: converged values of the study in
/// tests/pipeline/test_valve_dynamics.cpp (planform FE modes of the default valve);
/// the converged 1 us is 140 steps of the built-in valve's ~7 kHz lift period, and a
/// faster valve gets the same 140 steps per period.
/// The window is a number of periods of the lift mode (the mode that moves the plate
/// disc most), so a fast valve's ring-down fills its plot as a slow one's does.
inline constexpr double kRingDownTimeStep = 1e-6;  // s
inline constexpr double kRingDownPeriods = 20.0;   // window, lift-mode periods
inline constexpr double kRingDownStepsPerPeriod = 140.0;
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
/// time_step: given, used as is (a convergence study); absent, kRingDownTimeStep
/// or kRingDownStepsPerPeriod per lift period, whichever is shorter.
ValveRingDown valve_ring_down(const Device& device, const ValveStructure& structure,
                              int mode_count = kRingDownModes,
                              std::optional<double> time_step = std::nullopt);

/// f of the mode with the largest plate-disc lift per unit modal coordinate, Hz.
double lift_mode_frequency(const cfd::ModalBasis& basis);

}  // namespace microcomp::pipeline
