// A synthetic modal basis for the valve fluid-structure tests and benchmarks:
// analytic disc shapes at given frequencies in place of the plate FE, so the
// film coupling can be checked on its own.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "microcomp/cfd/valve_fsi.hpp"
#include "microcomp/core/errors.hpp"

namespace microcomp::cfd::test {

using std::numbers::pi;

/// Synthetic stand-in for the plate FE of the tethered valve (docs/valve-structure.md) on a
/// circular plate of radius R: mode_count (1..6) of
///  1 piston, f = piston_frequency, mass k / omega^2 (k = piston_stiffness), shape 1/sqrt(m);
///  2, 3 tilt about y and x, f = tilt_frequency, shape x / sqrt(I), y / sqrt(I),
///       I = rho t pi R^4 / 4;
///  4, 5 saddles (r^2 cos 2theta, r^2 sin 2theta), f = saddle_frequency;
///  6 umbrella r^2 - R^2/2 (zero mean), f = umbrella_frequency;
/// shapes 4-6 normalised with the plate-disc mass rho t over the disc. The shapes are
/// mass-orthogonal by symmetry; their stiffness is taken diagonal (an assumption of the
/// stand-in, not a plate solution). The default frequencies are for the SU-8 disc
/// (E ~ 4 GPa, 1200 kg/m^3, 100 um, free-disc bending factors 5.25 and 9.07) and an
/// assumed tilt frequency; piston values are the FEA numbers of Section 3.2.6.
struct SyntheticValvePlate {
  double radius = 0.8e-3;             ///< R = r2, m
  double thickness = 100e-6;          ///< t, m
  double density = 1200.0;            ///< SU-8, kg/m^3
  double piston_frequency = 5760.0;   ///< Hz (FEA, unloaded)
  double piston_stiffness = 473.0;    ///< k_v, N/m (FEA)
  double tilt_frequency = 7500.0;     ///< Hz (assumed)
  double saddle_frequency = 71e3;     ///< Hz
  double umbrella_frequency = 124e3;  ///< Hz
  double damping_ratio = 0.0;         ///< structural zeta of every mode
};
ModalBasis synthetic_valve_basis(const ValveFilm& film, const SyntheticValvePlate& plate,
                                 int mode_count);

inline ModalBasis synthetic_valve_basis(const ValveFilm& film, const SyntheticValvePlate& plate,
                                        int mode_count) {
  MICROCOMP_REQUIRE(mode_count >= 1 && mode_count <= 6, "synthetic_plate.mode_count",
                    "must be in 1..6, got " + std::to_string(mode_count));
  for (double v : {plate.radius, plate.thickness, plate.density, plate.piston_frequency,
                   plate.piston_stiffness, plate.tilt_frequency, plate.saddle_frequency,
                   plate.umbrella_frequency})
    MICROCOMP_REQUIRE(v > 0.0 && std::isfinite(v), "synthetic_plate",
                      "values must be > 0, got " + std::to_string(v));
  const double R = plate.radius, R2 = R * R, rt = plate.density * plate.thickness;
  const double r1sq = film.hole_area / pi;  // hole radius^2 (0 without a hole)
  const double wp = 2 * pi * plate.piston_frequency;
  const double m = plate.piston_stiffness / (wp * wp);  // m_eff = k / omega^2 (Eq. 3-36)
  // Generalised masses rho t int psi^2 dA over the disc:
  //  x, y: pi R^4 / 4;  r^2 cos 2t, r^2 sin 2t: pi R^6 / 6;  r^2 - R^2/2: pi R^6 / 12.
  const double s_tilt = 1.0 / std::sqrt(rt * pi * R2 * R2 / 4);
  const double s_sad = 1.0 / std::sqrt(rt * pi * R2 * R2 * R2 / 6);
  const double s_umb = 1.0 / std::sqrt(rt * pi * R2 * R2 * R2 / 12);
  const double zeta = plate.damping_ratio;
  std::vector<AnalyticMode> modes = {
      {plate.piston_frequency, [s = 1 / std::sqrt(m)](double, double) { return s; },
       film.hole_area / std::sqrt(m), 1 / std::sqrt(m), zeta},
      {plate.tilt_frequency, [s_tilt](double x, double) { return s_tilt * x; }, 0.0, 0.0, zeta},
      {plate.tilt_frequency, [s_tilt](double, double y) { return s_tilt * y; }, 0.0, 0.0, zeta},
      {plate.saddle_frequency, [s_sad](double x, double y) { return s_sad * (x * x - y * y); }, 0.0,
       0.0, zeta},
      {plate.saddle_frequency, [s_sad](double x, double y) { return s_sad * 2 * x * y; }, 0.0, 0.0,
       zeta},
      // hole integral of r^2 - R^2/2: pi r1^4 / 2 - pi R^2 r1^2 / 2; plate mean 0
      {plate.umbrella_frequency,
       [s_umb, R2](double x, double y) { return s_umb * (x * x + y * y - 0.5 * R2); },
       s_umb * pi * 0.5 * (r1sq * r1sq - R2 * r1sq), 0.0, zeta}};
  modes.resize(mode_count);
  return modal_basis_from_shapes(film, modes);
}

}  // namespace microcomp::cfd::test
