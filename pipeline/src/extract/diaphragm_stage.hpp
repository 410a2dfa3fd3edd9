// The piezo diaphragm: C_E, C_P (Eq. 3-2), modes, harmonic response, blocking pressure.
#pragma once

#include "microcomp/pipeline/derived_model.hpp"
#include "microcomp/pipeline/extract.hpp"

namespace microcomp::pipeline {

/// Reports the diaphragm and returns the stroke the lumped model takes.
DiaphragmStroke extract_diaphragm(const Device& device, ExtractOutput& out);

}  // namespace microcomp::pipeline
