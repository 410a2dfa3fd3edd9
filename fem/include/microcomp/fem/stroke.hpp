// Stroke coefficients of a diaphragm, Eq. 3-2: V_stroke = C_P * P + C_E * V,
// and the two pressures derived from them. Model-agnostic: CLPT (clpt.hpp) and
// the plate FE (axisymmetric_plate.hpp) both fill this struct.
#pragma once

#include "microcomp/fem/laminate.hpp"

namespace microcomp::fem {

/// Linear response of the center deflection and the displaced volume
/// (V = integral of 2 pi r w dr, positive along +z) to a unit drive and a unit
/// pressure. "Per volt" means per volt of the drive pattern (by default every
/// piezo layer at the same voltage); "per pascal" means per pascal acting on
/// `pressure_face`.
struct StrokeCoefficients {
  double center_deflection_per_volt = 0.0;    ///< m/V
  double center_deflection_per_pascal = 0.0;  ///< m/Pa
  double stroke_volume_per_volt = 0.0;        ///< C_E, m^3/V (Eq. 3-2)
  double stroke_volume_per_pascal = 0.0;      ///< C_P, m^3/Pa (Eq. 3-2)
  Face pressure_face = Face::top;
};

/// Center deflection (m) at drive `voltage` (V) and `pressure` (Pa, on pressure_face).
double center_deflection(const StrokeCoefficients& c, double voltage, double pressure);

/// Stroke volume (m^3), Eq. 3-2: C_P * pressure + C_E * voltage.
double stroke_volume(const StrokeCoefficients& c, double voltage, double pressure);

/// Blocking pressure (Pa on pressure_face): the pressure at which the center
/// deflection under `voltage` (V) is zero, P = -w_V * V / w_P. Positive when the
/// pressure opposes the voltage bulge.
double blocking_pressure(const StrokeCoefficients& c, double voltage);

/// Pressure (Pa on pressure_face) at which the stroke volume vanishes,
/// P = -C_E * V / C_P (Eq. 3-2 set to zero).
double stroke_cancelling_pressure(const StrokeCoefficients& c, double voltage);

}  // namespace microcomp::fem
