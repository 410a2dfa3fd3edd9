// Loss factors of the radial valve gap from pressure-flow points (Section
// 3.2.3.1.2, Table 3-7).
//
// At one gap height h the pressure loss is fitted with the polynomial
//   p_L = a1 Q + a2 Q^2                                      (Eq. 3-22)
// and the loss factors are the coefficients relative to the lubrication terms
// of Eq. 3-14:
//   xi1 = a1 / (6 mu ln(r2/r1) / (pi h^3))                     (Eq. 3-23)
//   xi2 = a2 / (rho / (4 pi^2 h^2 (r2 + r1)^2))                (Eq. 3-24)
// Sign convention: a2 > 0 (and xi2 > 0) is an extra loss, as in Table 3-7
// (Eq. 3-14 prints the inertial term with a minus sign on p(r2) - p(r1)).
// The unknowns are xi1 (> 0) and xi2 (free); a1, a2 are reported as derived
// estimates with their sigma.
#pragma once

#include <vector>

#include "microcomp/fit/fit_result.hpp"
#include "microcomp/physics/gas.hpp"
#include "microcomp/physics/radial_gap.hpp"

namespace microcomp::fit {

struct PressureFlowPoint {
  double volume_flow = 0.0;    // Q, m^3/s (>= 0)
  double pressure_drop = 0.0;  // p_L, Pa
  double sigma = 0.0;          // 1-sigma of p_L, Pa; 0 = unknown (all points alike)
};

struct LossFactorFit {
  double gap_height = 0.0;  // h, m
  FitResult fit;            // parameters xi1 [-], xi2 [-]; derived a1 [Pa s/m^3], a2 [kg/m^7]
  Estimate xi1, xi2, a1, a2;
};

/// Fits xi1, xi2 (Eq. 3-22 to 3-24) to the points at one gap height.
/// Points with sigma > 0 (all of them, or none) are weighted by 1/sigma^2.
/// Throws InputError ("points[i].pressure_drop", ...) for fewer than 2 points,
/// non-finite values, negative flow, mixed sigmas, or bad geometry/gas.
LossFactorFit fit_loss_factors(const std::vector<PressureFlowPoint>& points,
                               const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                               double gap_height, const FitOptions& options = {});

struct GapPressureFlow {
  double gap_height = 0.0;  // h, m
  std::vector<PressureFlowPoint> points;
};

/// The loss-factor table over gap heights (Table 3-7): one fit per height, in
/// the order given. Errors name "curves[k].points[i]...".
std::vector<LossFactorFit> fit_loss_factor_table(const std::vector<GapPressureFlow>& curves,
                                                 const physics::RadialGapGeometry& geometry,
                                                 const physics::Gas& gas,
                                                 const FitOptions& options = {});

}  // namespace microcomp::fit
