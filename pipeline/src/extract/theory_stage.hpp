// The zero-flow, zero-leak pressure ratios (Eq. 4-1, 4-5, corrected 4-24).
#pragma once

#include "microcomp/pipeline/extract.hpp"

namespace microcomp::pipeline {

/// Per stage and in total, with the device's stroke volumes.
void extract_theoretical_ratios(const Device& device, ExtractOutput& out);

}  // namespace microcomp::pipeline
