// Closed forms of the flow through the radial valve gap (Section 3.2, Eq. 3-14
// to 3-27) and of the lumped valve flow laws (Eq. 4-12 to 4-17).
//
// Gas enters through the seat hole (radius r1), turns, and leaves radially
// under the valve plate to its rim (r2) through a gap of height h. In the
// lubrication (radial Poiseuille) limit the pressure falls logarithmically with
// r; the loss factors xi1 (viscous) and xi2 (inertial) scale the two terms of
// the pressure-flow law p_L = xi1 a1 Q + xi2 a2 Q^2 (Eq. 3-22 to 3-24). Sign
// convention: xi2 > 0 adds to the loss, as in Table 3-7 (Eq. 3-14 prints the
// inertial term with a minus sign on p(r2) - p(r1)).
//
// Every function is a template on the scalar of the quantity a fit varies (the
// gap height, a loss factor, the flow), so the Ceres fits evaluate with
// ceres::Jet the same expressions the solvers evaluate with double. SI units;
// pressures are differences unless named absolute. No argument checks here:
// the callers validate their inputs once, where they know the field names.
#pragma once

#include <cmath>
#include <numbers>

#include "microcomp/physics/gas.hpp"

namespace microcomp::physics {

/// The seat and plate radii of a radial gap; the gap height is separate
/// because it is what the plate's lift changes (and what fits vary).
struct RadialGapGeometry {
  double inner_radius = 0.0;  // r1, m: seat hole radius
  double outer_radius = 0.0;  // r2, m: plate radius (> r1)

  /// ln(r2/r1), the radial-Poiseuille resistance factor of Eq. 3-21.
  double log_radius_ratio() const { return std::log(outer_radius / inner_radius); }
};

/// Viscous (lubrication) coefficient a1 = 6 mu ln(r2/r1) / (pi h^3), Pa s/m^3:
/// the pressure drop per volume flow of the pure Reynolds gap (Eq. 3-21), the
/// unit of xi1 (Eq. 3-23).
template <typename T>
T viscous_coefficient(const RadialGapGeometry& g, double viscosity, const T& gap_height) {
  return 6.0 * viscosity * g.log_radius_ratio() /
         (std::numbers::pi * gap_height * gap_height * gap_height);
}

/// Inertial coefficient a2 = rho / (4 pi^2 h^2 (r2 + r1)^2), kg/m^7, the unit
/// of xi2 (Eq. 3-24).
template <typename T, typename Density = double>
T inertial_coefficient(const RadialGapGeometry& g, const Density& density, const T& gap_height) {
  const double s = g.outer_radius + g.inner_radius;
  return density / (4.0 * std::numbers::pi * std::numbers::pi * gap_height * gap_height * s * s);
}

/// Pressure loss p_L = xi1 a1 Q + xi2 a2 Q^2 (Eq. 3-22 to 3-24), Pa, with a2
/// at the gas's reference density.
template <typename T>
T loss_factor_pressure_drop(const RadialGapGeometry& g, const Gas& gas, const T& gap_height,
                            const T& xi1, const T& xi2, const T& volume_flow) {
  return xi1 * viscous_coefficient(g, gas.viscosity, gap_height) * volume_flow +
         xi2 * inertial_coefficient(g, gas.density, gap_height) * volume_flow * volume_flow;
}

/// The volume flow that loses p_L >= 0 on p_L = a Q + b Q^2 (a > 0, b >= 0 or
/// small enough that the root is real): the positive root written
/// Q = 2 p_L / (a + sqrt(a^2 + 4 b p_L)), which stays accurate as b -> 0.
template <typename T>
T quadratic_loss_flow(const T& a, const T& b, const T& pressure_loss) {
  using std::max;
  using std::sqrt;
  const T disc = a * a + 4.0 * b * pressure_loss;
  return 2.0 * pressure_loss / (a + sqrt(max(disc, T(0.0))));
}

/// Lubrication volume flow of a fixed gap, Q = pi h^3 dp / (6 xi1 mu ln(r2/r1)),
/// m^3/s (Eq. 3-21; Eq. 3-27 with xi1 = 1).
template <typename T>
T lubrication_flow(const RadialGapGeometry& g, double viscosity, const T& gap_height,
                   const T& pressure_drop, const T& xi1 = T(1.0)) {
  return pressure_drop / (xi1 * viscous_coefficient(g, viscosity, gap_height));
}

/// Film load area S = pi (r2^2 - r1^2) / (2 ln(r2/r1)), m^2: the load on the
/// plate with the inlet pressure dp over the hole and the logarithmic profile
/// under the plate is W = S dp (Eq. 3-19).
inline double film_load_area(const RadialGapGeometry& g) {
  const double r1 = g.inner_radius, r2 = g.outer_radius;
  return std::numbers::pi * (r2 * r2 - r1 * r1) / (2.0 * g.log_radius_ratio());
}

/// Squeeze-film damping c (N s/m) of a rigid plate moving normal to the seat at
/// dh/dt = v, film force F = -c v, with the pressure fixed at both rims of the
/// annulus r1..r2 (the hole's pressure does not move; derivation in
/// cfd/valve_fsi.hpp): c = (3 pi mu / (2 h^3)) [r2^4 - r1^4 - (r2^2 - r1^2)^2 / ln(r2/r1)].
inline double annulus_squeeze_film_damping(const RadialGapGeometry& g, double viscosity,
                                           double gap_height) {
  const double r1 = g.inner_radius, r2 = g.outer_radius, d2 = r2 * r2 - r1 * r1;
  const double r1_4 = r1 * r1 * r1 * r1, r2_4 = r2 * r2 * r2 * r2;
  return 3.0 * std::numbers::pi * viscosity / (2.0 * gap_height * gap_height * gap_height) *
         (r2_4 - r1_4 - d2 * d2 / g.log_radius_ratio());
}

/// The same for a disc of radius R without a hole, p = 0 at its rim:
/// c = 3 pi mu R^4 / (2 h^3), the limit of the annulus form as r1 -> 0.
inline double disc_squeeze_film_damping(double radius, double viscosity, double gap_height) {
  const double r2 = radius * radius;
  return 3.0 * std::numbers::pi * viscosity * r2 * r2 /
         (2.0 * gap_height * gap_height * gap_height);
}

/// Curtain flow of a lifted plate, m = C_f pi D z sqrt(2 rho |dp|) sign(dp),
/// kg/s (Eq. 4-12 to 4-17): the orifice law through the cylindrical curtain of
/// diameter D and height z. `root_of_drop` is sqrt(|dp|) sign(dp), or a
/// regularised form of it near dp = 0.
template <typename T>
T curtain_mass_flow(const T& flow_coefficient, double diameter, double lift, double density,
                    double root_of_drop) {
  return flow_coefficient * std::numbers::pi * diameter * lift * std::sqrt(2.0 * density) *
         root_of_drop;
}

}  // namespace microcomp::physics
