// The extraction stages, one function (and one .cpp) each. A stage reads the
// device, adds its parameters, tables and plots to the output.
#pragma once

#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/valve_coupling.hpp"

namespace microcomp::pipeline {

/// Zero-flow, zero-leak pressure ratios (Eq. 4-1, 4-5, corrected 4-24).
void extract_theoretical_ratios(const Device& device, ExtractOutput& out);

/// Piezo diaphragm: C_E, C_P (Eq. 3-2), modes, harmonic response, blocking pressure.
void extract_diaphragm(const Device& device, ExtractOutput& out);

/// Each valve with a planform (tether or outline), on one plate FE: the plate
/// (report_valve_plate) and, with an initial gap, its fluid-structure coupling
/// (report_valve_fsi).
void extract_valves(const Device& device, ExtractOutput& out);

/// Valve plate by planform FE: k_v, m_eff, f1, tilt mode, beam formula
/// (Eq. 3-29..3-32, 3-36), mode table and VTU.
void report_valve_plate(const Device& device, const Valve& valve,
                        const fem::ValvePlateCharacterization& plate, ExtractOutput& out);

/// Valve fluid-structure: the quasi-steady flexible-valve curve (1..11 kPa) and
/// the 7 kPa ring-down with squeeze film, fitted for zeta and the loaded frequency.
void report_valve_fsi(const Device& device, const Valve& valve, const ValveStructure& structure,
                      ExtractOutput& out);

/// Lubrication-limit pressure-flow curves of each valve (Eq. 3-19 to 3-27).
void extract_valve_flow(const Device& device, ExtractOutput& out);

/// Navier-Stokes loss factors xi1, xi2 at each valve's working gap (Eq. 3-22..3-24).
void extract_loss_factors(const Device& device, ExtractOutput& out);

/// Lumped compressor: max pressure rise, max flow, performance curve.
void extract_performance(const Device& device, ExtractOutput& out);

/// "valve." for a device with one valve type, else "valve.<name>.".
std::string valve_prefix(const Device& device, const Valve& valve);

}  // namespace microcomp::pipeline
