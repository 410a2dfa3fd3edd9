// The lumped compressor: max pressure rise, max flow, performance curve.
#pragma once

#include "microcomp/pipeline/derived_model.hpp"
#include "microcomp/pipeline/extract.hpp"

namespace microcomp::pipeline {

/// On the model the adapter builds from the device and `derived` (lumped_inputs.hpp).
void extract_performance(const Device& device, const DerivedModel& derived, ExtractOutput& out,
                         Progress& progress);

}  // namespace microcomp::pipeline
