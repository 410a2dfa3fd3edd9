// The tethered valve: its plate by planform FE and, with an initial gap, its
// fluid-structure coupling with the gas film, on one plate FE (the two reports
// are valve_reports.hpp).
#pragma once

#include <vector>

#include "derived_model.hpp"
#include "microcomp/pipeline/extract.hpp"

namespace microcomp::pipeline {

/// Each valve with a planform (tether or outline), on one plate FE: the plate
/// (report_valve_plate) and, with an initial gap, its fluid-structure coupling
/// (report_valve_fsi). Returns per valve (device order) what they derived.
std::vector<ValveDerivation> extract_valves(const Device& device, ExtractOutput& out);

}  // namespace microcomp::pipeline
