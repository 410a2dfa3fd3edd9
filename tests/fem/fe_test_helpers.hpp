// Small helpers shared by the plate FE tests.
#pragma once

#include <algorithm>
#include <cmath>

#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/laminate.hpp"
#include "microcomp/fem/stroke.hpp"

namespace microcomp::fem::testing {

inline PlateFeOptions uniform_mesh(int per_region,
                                   MembraneInterpolation u = MembraneInterpolation::quadratic) {
  PlateFeOptions o;
  o.mesh.elements_per_region = per_region;
  o.mesh.grading = 1.0;
  o.membrane = u;
  return o;
}

inline double rel(double a, double b) { return std::abs(a / b - 1.0); }

// Largest relative deviation of the four stroke coefficients from CLPT.
inline double max_coefficient_error(const StrokeCoefficients& fe, const StrokeCoefficients& c) {
  return std::max({rel(fe.center_deflection_per_volt, c.center_deflection_per_volt),
                   rel(fe.stroke_volume_per_volt, c.stroke_volume_per_volt),
                   rel(fe.center_deflection_per_pascal, c.center_deflection_per_pascal),
                   rel(fe.stroke_volume_per_pascal, c.stroke_volume_per_pascal)});
}

// A stepped electrode: one PZT sheet cut into a centre disc (0..4 mm) and a ring
// (4..7.5 mm) at the same level, driven in antiphase; plus a partial top electrode ring.
inline Laminate stepped_electrode_disc() {
  Laminate lam = seed_piezo_disc();
  AnnularLayer ring = lam.layers[1];
  ring.name = "PZT ring";
  ring.r_inner = 4e-3;
  ring.z_bottom = lam.layers[0].thickness;
  lam.layers[1].r_outer = 4e-3;
  AnnularLayer electrode;  // a stiff thin ring on top of the ring segment only
  electrode.name = "silver";
  electrode.youngs_modulus = 40e9;
  electrode.poisson_ratio = 0.35;
  electrode.density = 10490;
  electrode.thickness = 10e-6;
  electrode.r_inner = 5e-3;
  electrode.r_outer = 7e-3;
  electrode.z_bottom = 0.42e-3;
  lam.layers.push_back(ring);
  lam.layers.push_back(electrode);
  return lam;
}

}  // namespace microcomp::fem::testing
