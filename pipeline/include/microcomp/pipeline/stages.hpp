// extract's stages one at a time, each returning its typed result (the records
// of derived_model.hpp), for callers that want one stage's numbers without the
// reports: the Python module, studies of one part. The same stage functions,
// options and device checks as extract; library InputErrors come back located
// in the device file. The lumped model built from them is the one extract,
// simulate, fit performance and phase-map integrate.
#pragma once

#include <string>
#include <vector>

#include "microcomp/lumped/compressor.hpp"
#include "microcomp/pipeline/derived_model.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/progress.hpp"
#include "microcomp/pipeline/results.hpp"

namespace microcomp::pipeline {

/// The diaphragm stage: C_P (Eq. 3-2), the volume per volt S(f) as a modal sum,
/// the modes the dynamic model takes and the clamped capacitance.
DiaphragmStroke derive_diaphragm(const Device& device);

/// The valve plate stage (planform FE: k_v, m_eff, modes) and, with
/// fluid_structure, the fluid-structure stage (ring-down zeta, film load per
/// pascal) of every valve with a planform; device order, parts absent where the
/// stage does not apply.
std::vector<ValveDerivation> derive_valves(const Device& device, bool fluid_structure);

/// The Navier-Stokes loss-factor stage: xi1, xi2 and the Bernoulli C_f at each
/// valve's working gap, filled into `valves` (from derive_valves).
void derive_loss_factors(const Device& device, std::vector<ValveDerivation>& valves,
                         Progress& progress);

/// The valve gap-flow stage: the lubrication pressure-flow curves of each valve
/// (Eq. 3-19 to 3-27), as the tables extract writes (SI columns).
std::vector<Table> derive_valve_gap_flow(const Device& device);

/// One input of the lumped model and where it came from.
struct LumpedInput {
  std::string component;  // "valve 1 (stage 1 inlet, su8-tether)", "stage 1"
  std::string quantity;   // "stiffness", "stroke_volume", ...
  double value = 0.0;
  std::string unit;    // SI
  std::string source;  // "derived: valve.stiffness", "device: dev.yaml:33:18", "default"
  std::string reason;  // why this source (and, for a pinned value, the derived one beside it)
};

struct LumpedModel {
  lumped::Compressor compressor;
  std::vector<LumpedInput> inputs;  // flow-order valves, then stages
};

/// The lumped model as extract builds it: the check, the stages whose results it
/// takes (the same stages, options and adapter as extract), without their reports.
/// simulate, fit performance and phase-map run on it.
LumpedModel derive_lumped_model(const Device& device, const ExtractOptions& options,
                                Progress& progress);

}  // namespace microcomp::pipeline
