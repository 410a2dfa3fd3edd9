// What the extraction stages derive that another stage takes as input, as the
// libraries' typed results in one record. The stages fill it; the lumped adapter
// (lumped_inputs.hpp) reads it. parameters.json is written from the same results
// by the stages' reports and is never read back.
#pragma once

#include <complex>
#include <memory>
#include <optional>
#include <vector>

#include "microcomp/core/modal_receptance.hpp"
#include "microcomp/fit/fit_result.hpp"
#include "microcomp/fit/loss_factors.hpp"
#include "microcomp/fit/ring_down.hpp"

namespace microcomp::fem {
struct ValvePlateCharacterization;  // fem/valve_plate.hpp: only its readers pull in the FE
}

namespace microcomp::pipeline {

/// One axisymmetric mode of the diaphragm FE, mass normalised (phi^T M phi = 1).
struct DiaphragmModeShape {
  double frequency = 0.0;          // Hz
  double force_per_volt = 0.0;     // theta = phi^T f(1 V): modal force of the drive per volt
  double volume = 0.0;             // m^3 per unit q: integral of 2 pi r phi_w dr, along +z
  double center_deflection = 0.0;  // m per unit q, phi_w(0), along +z
};

/// The diaphragm's stroke coefficients (Eq. 3-2) and its response at each drive.
struct DiaphragmStroke {
  /// Displaced volume per pascal, m^3/Pa, static, for a pressure on the face that
  /// opposes the voltage bulge (opposing_face()): negative, the plate yields.
  double volume_per_pascal = 0.0;
  /// The displaced volume per volt S(f) as a modal sum with the diaphragm damping,
  /// m^3/V, along the voltage bulge: V(t) = Re(S U_a e^{i omega t}) for
  /// U(t) = Re(U_a e^{i omega t}). Evaluated at each stage's drive frequency, and
  /// by sweeps at theirs.
  ModalReceptance volume_per_volt;
  /// The lowest modes (the device's diaphragm.modes of them), for the dynamic model.
  std::vector<DiaphragmModeShape> modes;
  /// C0 of the drive electrodes at zero strain, F; absent without a permittivity.
  std::optional<double> clamped_capacitance;
};

/// Per valve (device order): what the plate FE, the fluid-structure coupling and
/// the Navier-Stokes reference derived; each part is absent where its stage did
/// not run for that valve (no planform, no initial gap, Navier-Stokes skipped).
struct ValveDerivation {
  std::shared_ptr<const fem::ValvePlateCharacterization> plate;  // k_v, m_eff, f1, modes
  std::optional<fit::RingDownFit> ring_down;                     // zeta, loaded f (7 kPa step)
  /// The film's load on the plate per pascal of inlet pressure at the lowest
  /// pressure of the coupled curve, m^2: the force area C_d A_v of Eq. 4-18.
  std::optional<double> film_load_per_pascal;
  std::optional<fit::LossFactorFit> loss_factors;  // xi1, xi2 at the working gap
  std::optional<fit::Estimate> flow_coefficient;   // C_f of the Bernoulli law, Navier-Stokes
};

struct DerivedModel {
  std::optional<DiaphragmStroke> diaphragm;
  std::vector<ValveDerivation> valves;  // device order; sized by the first valve stage
};

}  // namespace microcomp::pipeline
