// The two reports of the valve stage on its one plate FE: the plate, and its
// fluid-structure coupling with the film.
#pragma once

#include "derived_model.hpp"
#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/valve_coupling.hpp"

namespace microcomp::pipeline {

/// Valve plate by planform FE: k_v, m_eff, f1, tilt mode, beam formula
/// (Eq. 3-29..3-32, 3-36), mode table and VTU.
void report_valve_plate(const Device& device, const Valve& valve,
                        const fem::ValvePlateCharacterization& plate, ExtractOutput& out);

/// Valve fluid-structure: the quasi-steady flexible-valve curve (1..11 kPa) and
/// the 7 kPa ring-down with squeeze film, fitted for zeta and the loaded frequency.
/// Fills the ring-down and the film load per pascal of `derived`.
void report_valve_fsi(const Device& device, const Valve& valve, const ValveStructure& structure,
                      ValveDerivation& derived, ExtractOutput& out);

}  // namespace microcomp::pipeline
