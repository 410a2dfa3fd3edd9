// From a Device (what the user wrote, with locations) to the plain structs the
// solvers take. Only pipeline/ knows both sides. A value a solver needs but the
// device lacks is an InputError located in the device file.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "microcomp/fem/laminate.hpp"
#include "microcomp/lumped/compressor.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/results.hpp"

namespace microcomp::pipeline {

/// The diaphragm's layer stack: layers bottom to top, each a disc 0..radius,
/// plate edge at the largest layer radius.
fem::Laminate laminate_of(const Device& device);

/// The face the pressure opposing the voltage bulge acts on (positive voltage
/// bulges the stack towards +z, so that face is the top one). Table 3-4 and the
/// blocking pressure use it: a chamber overpressure resisting the compression stroke.
fem::Face opposing_face();

/// What the lumped model takes from the other models when the device asks for it.
struct DerivedModelInputs {
  /// Per stage with stroke_model "diaphragm": C_E (m^3/V, magnitude of the
  /// response at the stage's drive frequency) and C_P (m^3/Pa, >= 0: chamber
  /// overpressure bulges the diaphragm out, static).
  std::vector<std::pair<double, double>> diaphragm_compliance;
  /// Per valve (device order) with flow_model "navier_stokes": xi1, xi2.
  std::vector<std::pair<double, double>> navier_stokes_loss_factors;
  /// Per valve (device order): the damping ratio of the fluid-structure ring-down
  /// (valve.damping_ratio of extract), used in place of the device's lumped value.
  std::vector<std::optional<double>> valve_damping_ratio;
};

/// The compressor the lumped model integrates: stages, interconnects, gas, and
/// the valves in flow order (stage 1 inlet, stage 1 outlet, [plenum outlet], ...),
/// each with the stroke and flow model the device names. Throws InputError if a
/// model needs a derived input that `derived` lacks.
lumped::Compressor compressor_of(const Device& device, const DerivedModelInputs& derived = {});

/// The derived inputs from already extracted parameters (diaphragm.*, stageN.*,
/// valve.loss_factor_*); entries the device does not need stay unset.
DerivedModelInputs derived_inputs_from(const Device& device, const ParameterSet& parameters);

/// The same computed afresh (plate FE; Navier-Stokes at the working gap), for
/// commands that run the lumped model without `extract` (simulate).
DerivedModelInputs compute_derived_inputs(const Device& device);

}  // namespace microcomp::pipeline
