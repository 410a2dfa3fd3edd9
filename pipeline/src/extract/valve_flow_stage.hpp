// Lubrication-limit pressure-flow curves of each valve (Eq. 3-19 to 3-27).
#pragma once

#include "microcomp/pipeline/extract.hpp"

namespace microcomp::pipeline {

void extract_valve_flow(const Device& device, ExtractOutput& out);

}  // namespace microcomp::pipeline
