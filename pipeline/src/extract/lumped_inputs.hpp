// The one place that decides where each input of the lumped compressor model
// comes from: (Device, DerivedModel) -> lumped::Compressor, with a record per
// input of its value, unit, source and the reason for that source.
//
// The rule, for every valve and stage input:
//  1. a device value listed in `use` (valves[].lumped.use, stages[].use) is pinned;
//  2. else the value a solver derives: k_v and m_eff from the planform plate FE
//     (the modal mass k_v / omega_1^2, the mass the ring-down's zeta belongs to),
//     zeta from the fluid-structure ring-down, the force area C_d A_v from the
//     film load per pascal, C_f (Bernoulli) or xi1, xi2 (navier_stokes) from the
//     Navier-Stokes reference at the working gap, the stroke and its phase from
//     the diaphragm's harmonic response at the drive (C_P from its statics);
//  3. else the device's value;
//  4. else a documented default: restitution 0.2 (Section 4.1.2), sealed-reverse
//     leak beta 0, curtain diameter D = 2 r1, loss factors xi1 = 1, xi2 = 0
//     (lubrication model: Reynolds theory);
//  5. else the input is missing: check_lumped_inputs() names every missing one,
//     with its location, before any solver runs.
#pragma once

#include <string>
#include <vector>

#include "microcomp/lumped/compressor.hpp"
#include "microcomp/pipeline/derived_model.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/progress.hpp"
#include "microcomp/pipeline/stages.hpp"

namespace microcomp::pipeline {

/// What the extraction stages will derive for a device, known before they run.
struct DerivationScope {
  bool navier_stokes = true;    // the Navier-Stokes loss-factor stage runs
  bool fluid_structure = true;  // the valve fluid-structure stage runs
};

/// Throws one InputError naming every lumped input that will be neither derived
/// (in `scope`) nor given nor defaulted, each with its device location.
void check_lumped_inputs(const Device& device, const DerivationScope& scope);

/// The compressor the lumped model integrates, every input chosen by the rule
/// above from `derived` and the device. Throws InputError for a missing input.
LumpedModel lumped_model_of(const Device& device, const DerivedModel& derived);

/// parameters.json's "lumped_inputs": one entry per input.
nlohmann::ordered_json lumped_inputs_json(const std::vector<LumpedInput>& inputs);

}  // namespace microcomp::pipeline
