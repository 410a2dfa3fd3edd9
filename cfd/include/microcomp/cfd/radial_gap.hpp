// The radial valve gap at one height, with checked inputs: the closed forms of
// Section 3.2 (Eq. 3-5 to 3-27). The expressions themselves live once in
// microcomp/physics/radial_gap.hpp; these wrappers validate the gap and the gas
// and name the field that is wrong.
//
// Gas enters through the seat hole (radius r1), turns, and leaves radially under
// the valve plate to its rim (r2) through a gap of height h. In the lubrication
// (radial Poiseuille) limit the pressure falls logarithmically with r. The loss
// factors xi1 (viscous) and xi2 (inertial) of Eq. 3-14 correct that limit for
// entrance, turning and inertia effects; pure Reynolds theory has xi1 = 1, xi2 = 0.
// All SI; pressures are differences (gauge) unless named absolute.
#pragma once

#include "microcomp/physics/gas.hpp"
#include "microcomp/physics/radial_gap.hpp"

namespace microcomp::cfd {

/// The valve gap at one height: the seat annulus r1..r2 (physics::RadialGapGeometry,
/// the closed forms take it as such) and the gap height h.
struct RadialGap : physics::RadialGapGeometry {
  double gap_height = 0.0;  // h, m (> 0)
};

/// Throws InputError unless r1 > 0, r2 > r1, h > 0 (fields "gap.inner_radius", ...).
void validate(const RadialGap& gap);

/// Lubrication volume flow of a fixed plate (Eq. 3-21, xi1 = 1 for pure Reynolds):
/// Q = pi h^3 dp / (6 xi1 mu ln(r2/r1)), m^3/s.
double lubrication_flow(const RadialGap& gap, const physics::Gas& gas, double pressure_drop,
                        double xi1 = 1.0);

/// Load on the plate (N) with the inlet pressure dp over the hole and the
/// logarithmic profile under the plate (Eq. 3-19): W = pi dp (r2^2 - r1^2) / (2 ln(r2/r1)).
double lubrication_load(const RadialGap& gap, double pressure_drop);

/// Equilibrium gap of a flexible plate on a spring k_v (N/m) where k_v h = W (corrected
/// Eq. 3-26, the printed "L" is 1): h = dp pi (r2^2 - r1^2) / (2 xi k_v ln(r2/r1)).
double equilibrium_gap(const RadialGap& gap, double pressure_drop, double stiffness,
                       double xi = 1.0);

/// Mean radial velocity at radius r (m/s): U = Q / (2 pi r h)   (Eq. 3-7).
double mean_velocity(const RadialGap& gap, double volume_flow, double radius);

/// Reynolds number at radius r: Re = rho U Dh / mu with Dh = 2 h   (Eq. 3-6, 3-8).
double reynolds_number(const RadialGap& gap, const physics::Gas& gas, double volume_flow,
                       double radius);

/// Mach number at radius r: Ma = U / c   (Eq. 3-10).
double mach_number(const RadialGap& gap, const physics::Gas& gas, double volume_flow,
                   double radius);

/// Knudsen number lambda / h at the ambient pressure.
double knudsen_number(const RadialGap& gap, const physics::Gas& gas);

}  // namespace microcomp::cfd

namespace microcomp::cfd {

/// Isothermal compressible lubrication mass flow (kg/s) through a uniform gap,
/// rho = rho_amb p / p_amb: m = pi h^3 rho_amb (p1^2 - p2^2) / (12 mu p_amb ln(r2/r1)).
/// With slip (first-order Maxwell, full accommodation, both walls: the local flow
/// factor 1 + 6 lambda/h with lambda = lambda_amb p_amb / p) it adds
/// pi h^3 rho_amb 6 lambda_amb (p1 - p2) / (6 mu h ln(r2/r1)).
/// @param inlet_pressure, outlet_pressure  absolute, Pa
double compressible_lubrication_mass_flow(const RadialGap& gap, const physics::Gas& gas,
                                          double inlet_pressure, double outlet_pressure, bool slip);

}  // namespace microcomp::cfd
