// The tethered valve: its plate by planform FE and, with an initial gap, its
// fluid-structure coupling with the gas film, on one plate FE (the two reports
// are valve_reports.hpp).
#pragma once

#include <vector>

#include "microcomp/pipeline/derived_model.hpp"
#include "microcomp/pipeline/extract.hpp"

namespace microcomp::pipeline {

/// Each valve with a planform (tether or outline), on one plate FE: the plate
/// (report_valve_plate) and, unless fluid_structure is false (--skip
/// valve-fluid-structure), its fluid-structure coupling at its initial gap
/// (report_valve_fsi). Returns per valve (device order) what they derived.
std::vector<ValveDerivation> extract_valves(const Device& device, bool fluid_structure,
                                            ExtractOutput& out);

}  // namespace microcomp::pipeline
