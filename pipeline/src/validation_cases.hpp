// Registration of validation groups, one function per topic (one .cpp each
// under pipeline/src/validation/). Add a topic: write register_<topic>_cases
// and call it from validation_groups() in validation.cpp.
#pragma once

#include <vector>

#include "microcomp/pipeline/validation.hpp"

namespace microcomp::pipeline {

/// Theoretical pressure ratios (Eq. 4-1, 4-5, 4-24) vs Tables 4-1/4-2, 4-3, 5-2.
void register_theory_cases(std::vector<ValidationGroup>& groups);

/// Piezo diaphragm: CLPT vs Tables 3-3/3-4, FE vs CLPT, Table 3-5, Section 4.1.1.
void register_diaphragm_cases(std::vector<ValidationGroup>& groups);

/// Lumped compressor: quasi-static limits vs Eq. 4-1/4-5, valve step (Eq. 4-18),
/// mass conservation; the fabricated device beside its measurement (reported).
void register_lumped_cases(std::vector<ValidationGroup>& groups);

/// Dynamic compressor: the diaphragm modes in the chamber gas against the sealed
/// chamber, quasi-static and work-balance closed forms; the device vs Section 6.2.
void register_dynamic_cases(std::vector<ValidationGroup>& groups);

/// Radial Reynolds solver vs the lubrication closed forms (Eq. 3-19, 3-21).
void register_gap_flow_cases(std::vector<ValidationGroup>& groups);

/// Tethered valve by planform FE and fluid-structure coupling vs Table 3-10,
/// closed forms (Eq. 3-26/3-27, squeeze film) and the axisymmetric diaphragm.
void register_valve_cases(std::vector<ValidationGroup>& groups);

}  // namespace microcomp::pipeline
