// Navier-Stokes loss factors at each valve's working gap (Eq. 3-22..3-24).
#pragma once

#include <vector>

#include "microcomp/pipeline/derived_model.hpp"
#include "microcomp/pipeline/extract.hpp"

namespace microcomp::pipeline {

/// xi1, xi2 and the Bernoulli C_f fitted to the same points; fills them into `valves`.
void extract_loss_factors(const Device& device, std::vector<ValveDerivation>& valves,
                          ExtractOutput& out, Progress& progress);

}  // namespace microcomp::pipeline
