#include "microcomp/fem/stroke.hpp"

#include "microcomp/core/errors.hpp"

namespace microcomp::fem {

double center_deflection(const StrokeCoefficients& c, double voltage, double pressure) {
  return c.center_deflection_per_volt * voltage + c.center_deflection_per_pascal * pressure;
}

double stroke_volume(const StrokeCoefficients& c, double voltage, double pressure) {
  return c.stroke_volume_per_pascal * pressure + c.stroke_volume_per_volt * voltage;
}

double blocking_pressure(const StrokeCoefficients& c, double voltage) {
  if (c.center_deflection_per_pascal == 0.0) {
    throw SolverError("blocking pressure", "center deflection does not respond to pressure");
  }
  return -c.center_deflection_per_volt * voltage / c.center_deflection_per_pascal;
}

double stroke_cancelling_pressure(const StrokeCoefficients& c, double voltage) {
  if (c.stroke_volume_per_pascal == 0.0) {
    throw SolverError("stroke-cancelling pressure", "stroke volume does not respond to pressure");
  }
  return -c.stroke_volume_per_volt * voltage / c.stroke_volume_per_pascal;
}

}  // namespace microcomp::fem
