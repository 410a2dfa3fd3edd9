// The two reports of the valve stage on its one plate FE: the plate, and its
// fluid-structure coupling with the film.
#pragma once

#include <optional>

#include "microcomp/cfd/valve_fsi.hpp"
#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/fit/valve_curve.hpp"
#include "microcomp/pipeline/derived_model.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/valve_coupling.hpp"

namespace microcomp::pipeline {

/// Valve plate by planform FE: k_v, m_eff, f1, tilt mode, beam formula
/// (Eq. 3-29..3-32, 3-36), mode table and VTU.
void report_valve_plate(const Device& device, const Valve& valve,
                        const fem::ValvePlateCharacterization& plate, ExtractOutput& out);

/// What the fluid-structure coupling of one valve computed.
struct ValveFsi {
  cfd::ValveCurve curve;                           // quasi-steady, inlet pressure 1..11 kPa
  std::optional<double> film_load_per_pascal;      // m^2, at the curve's lowest pressure
  std::optional<fit::ValveCurveFit> flexible_fit;  // k_v, h0 of the flexible-plate model
  ValveRingDown ring_down;                         // the 7 kPa step, fitted
};

/// Valve fluid-structure: the quasi-steady flexible-valve curve (1..11 kPa), the
/// flexible-plate model fitted to it, and the 7 kPa ring-down with squeeze film,
/// fitted for zeta and the loaded frequency.
ValveFsi compute_valve_fsi(const Device& device, const Valve& valve,
                           const ValveStructure& structure);

/// Its parameters, tables, plots and notes.
void report_valve_fsi(const Device& device, const Valve& valve, const ValveStructure& structure,
                      const ValveFsi& fsi, ExtractOutput& out);

}  // namespace microcomp::pipeline
