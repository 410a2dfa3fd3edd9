// From a Device (what the user wrote, with locations) to the plain structs the
// diaphragm solvers take. Only pipeline/ knows both sides. (The lumped model's
// inputs are chosen in lumped_inputs.hpp.)
#pragma once

#include "microcomp/fem/laminate.hpp"
#include "microcomp/pipeline/device.hpp"

namespace microcomp::pipeline {

/// The diaphragm's layer stack: layers bottom to top, each a disc 0..radius,
/// plate edge at the largest layer radius.
fem::Laminate laminate_of(const Device& device);

/// The face the pressure opposing the voltage bulge acts on (positive voltage
/// bulges the stack towards +z, so that face is the top one). Table 3-4 and the
/// blocking pressure use it: a chamber overpressure resisting the compression stroke.
fem::Face opposing_face();

/// Modal damping of the diaphragm when the device gives none. An assumption,
/// stated in the settings of every number that depends on it: Table 3-5's
/// resonant 55 um p-p at 20 Vpp over the static 0.87 um per 10 V implies
/// zeta ~ 0.016.
constexpr double kDefaultDiaphragmDamping = 0.02;

}  // namespace microcomp::pipeline
