// How a valve's results are named: "valve." for a device with one valve type,
// else "valve.<name>." (parameters), and the matching file stem.
#pragma once

#include <string>

#include "microcomp/pipeline/device.hpp"

namespace microcomp::pipeline {

/// "valve." for a device with one valve type, else "valve.<name>.".
std::string valve_prefix(const Device& device, const Valve& valve);

}  // namespace microcomp::pipeline
