// Valve models fitted to a measured forward pressure-flow curve (Section
// 3.2.3 to 3.2.4, Figure 3-32 to 3-34, Table 3-9), and the Bernoulli flow
// coefficient of the lumped valve (Eq. 4-12 to 4-17).
//
// With L = ln(r2/r1), S = pi (r2^2 - r1^2) / (2 L) (so the lubrication load on
// the plate is W = S p, Eq. 3-19/3-20):
//  - fixed plate (Eq. 3-21):        Q = pi h^3 p / (6 xi1 mu L)
//  - flexible plate (corrected Eq. 3-26/3-27, "L" printed in 3-26 is 1), with
//    an optional initial gap h0 (the UV-adhesive gap; Table 3-9 uses h0 = 0):
//        h(p) = h0 + S p / (xi k_v),     Q = pi h(p)^3 p / (6 mu L)
//  - two-regime curve of Figure 3-32: the plate sits at its initial gap h0
//    until the load reaches its preload F0 = S p_lift, then deflects:
//        h(p) = h0 + S max(0, p - p_lift) / (xi k_v),   Q = pi h(p)^3 p / (6 xi1 mu L)
//
// Identifiability (stated, not hidden): the fixed-plate curve depends on h and
// xi1 only through h^3/xi1, and the flexible curve on xi and k_v only through
// their product. Each fit therefore frees one of the pair and takes the other
// as given (FitUnknown); asking for both would return a singular covariance.
#pragma once

#include <vector>

#include "microcomp/fit/fit_result.hpp"
#include "microcomp/fit/loss_factors.hpp"

namespace microcomp::fit {

struct ValveCurvePoint {
  double pressure = 0.0;     // p_in, Pa (gauge, forward)
  double volume_flow = 0.0;  // Q, m^3/s
  double sigma = 0.0;        // 1-sigma of Q, m^3/s; 0 = unknown
};

/// Q (m^3/s) of the fixed-plate model, Eq. 3-21.
double fixed_plate_flow(const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                        double gap_height, double xi1, double pressure);
/// Q (m^3/s) of the flexible-plate model (corrected Eq. 3-26, 3-27) with initial gap h0.
double flexible_plate_flow(const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                           double stiffness, double xi, double initial_gap, double pressure);
/// Q (m^3/s) of the two-regime curve (Figure 3-32).
double two_regime_flow(const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                       double initial_gap, double xi1, double lift_pressure, double stiffness,
                       double xi, double pressure);

/// Fixed plate: fit the gap h (xi1 given) or xi1 (h given).
struct FixedPlateOptions {
  FitOptions fit;
  bool fit_gap = true;       // true: unknown h, xi1 = loss_factor; false: unknown xi1
  double loss_factor = 1.0;  // xi1 when fit_gap
  double gap_height = 0.0;   // h, m, when !fit_gap
  double gap_guess = 10e-6;  // m, first guess of h
};

/// Flexible plate: fit xi (k_v given) or k_v (xi given); h0 fixed or free (>= 0).
struct FlexiblePlateOptions {
  FitOptions fit;
  bool fit_xi = true;            // true: unknown xi, k_v = stiffness; false: unknown k_v
  double stiffness = 475.0;      // k_v, N/m, when fit_xi (Table 3-9)
  double xi = 1.0;               // when !fit_xi
  bool fit_initial_gap = false;  // free h0 >= 0
  double initial_gap = 0.0;      // h0, m: fixed value or first guess
};

/// Two-regime curve: unknowns h0 (> 0), p_lift (>= 0) and xi (k_v given);
/// xi1 of the constant-gap regime is given.
struct TwoRegimeOptions {
  FitOptions fit;
  double stiffness = 475.0;        // k_v, N/m
  double loss_factor = 1.0;        // xi1 of the flow through the gap
  double initial_gap_guess = 0;    // m; 0 = from the low-pressure slope
  double lift_pressure_guess = 0;  // Pa; 0 = from the curvature of the curve
};

struct ValveCurveFit {
  FitResult fit;  // parameters as named in each function; derived listed there
};

/// Parameters "h" [m] or "xi1" [-]; derived "conductance" pi h^3/(6 xi1 mu L) [m^3/(s Pa)].
ValveCurveFit fit_fixed_plate(const std::vector<ValveCurvePoint>& points,
                              const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                              const FixedPlateOptions& options = {});
/// Parameters "xi" [-] or "k_v" [N/m], and "h0" [m] if free; derived "xi_k_v" [N/m].
ValveCurveFit fit_flexible_plate(const std::vector<ValveCurvePoint>& points,
                                 const physics::RadialGapGeometry& geometry,
                                 const physics::Gas& gas, const FlexiblePlateOptions& options = {});
/// Parameters "h0" [m], "p_lift" [Pa], "xi" [-]; derived "preload" F0 = S p_lift [N].
ValveCurveFit fit_two_regime(const std::vector<ValveCurvePoint>& points,
                             const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                             const TwoRegimeOptions& options = {});

/// A resolved mass-flow point of the Bernoulli valve of the lumped model:
///   m = C_f pi D z sqrt(2 rho |dp|) sign(dp)        (Eq. 4-12 to 4-17, A = pi D z)
struct OrificeFlowPoint {
  double pressure_drop = 0.0;  // dp, Pa
  double opening = 0.0;        // z, m (> 0): the plate lift of this point
  double mass_flow = 0.0;      // m, kg/s
  double sigma = 0.0;          // 1-sigma of m, kg/s; 0 = unknown
};

/// m (kg/s) of the Bernoulli valve.
double orifice_mass_flow(double flow_coefficient, double orifice_diameter, double density,
                         double opening, double pressure_drop);

/// Fits C_f (> 0); parameter "C_f" [-].
/// @param orifice_diameter  D, m (> 0)
/// @param density           rho of the upstream gas, kg/m^3 (> 0)
ValveCurveFit fit_flow_coefficient(const std::vector<OrificeFlowPoint>& points,
                                   double orifice_diameter, double density,
                                   const FitOptions& options = {});

}  // namespace microcomp::fit
