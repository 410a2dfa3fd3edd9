// From a Device (what the user wrote, with locations) to the plain structs the
// solvers take. Only pipeline/ knows both sides. A value a solver needs but the
// device lacks is an InputError located in the device file.
#pragma once

#include "microcomp/fem/laminate.hpp"
#include "microcomp/lumped/compressor.hpp"
#include "microcomp/pipeline/device.hpp"

namespace microcomp::pipeline {

/// The diaphragm's layer stack: layers bottom to top, each a disc 0..radius,
/// plate edge at the largest layer radius.
fem::Laminate laminate_of(const Device& device);

/// The face the pressure opposing the voltage bulge acts on (positive voltage
/// bulges the stack towards +z, so that face is the top one). Table 3-4 and the
/// blocking pressure use it: a chamber overpressure resisting the compression stroke.
fem::Face opposing_face();

/// The compressor the lumped model integrates: stages, interconnects, gas, and
/// the valves in flow order (stage 1 inlet, stage 1 outlet, [plenum outlet], ...).
/// Stroke model: constant, with each stage's stroke_volume.
lumped::Compressor compressor_of(const Device& device);

}  // namespace microcomp::pipeline
