// Classical laminated plate theory (CLPT), closed form, for an axisymmetric
// stack of isotropic layers with membrane-bending coupling (B != 0):
// Appendix A of the dissertation (after Deshpande & Saggere), generalised from
// two regions and two layers to any number of radial regions and layers.
//
// In each region (constant ABD, uniform net load q along +z) equilibrium
//   d/dr[(r N_r)] - N_theta = 0,   d/dr[(r M_r)] - M_theta = r Q,   Q = -q r / 2
// integrates to (D* = D11 - B11^2/A11)
//   w(r) = q r^4 / (64 D*) + a r^2 + b ln r + c
//   u(r) = B11 q r^3 / (16 A11 D*) + d r + e / r
// (Appendix A: outer C1..C5, inner C6, C7, C8). The innermost region contains the
// axis, so b = e = 0 there. The constants follow from the edge conditions at Ro
// (clamped: w = w' = u = 0; simply supported: w = M_r = N_r = 0) and continuity
// of w, w', u, N_r, M_r at every region boundary (the shear is continuous by
// construction). The system (5 n - 2 unknowns for n regions) spans ~17 orders of
// magnitude in SI units; it is equilibrated (row and column scaling) and solved by
// full-pivot LU.
//
// Resultants: N_r = A11 u' + A12 u/r - B11 w'' - B12 w'/r - N_p,
//             M_r = B11 u' + B12 u/r - D11 w'' - D12 w'/r - M_p  (and theta analogues).
#pragma once

#include <vector>

#include "microcomp/fem/laminate.hpp"
#include "microcomp/fem/stroke.hpp"

namespace microcomp::fem {

/// Force and moment resultants at one radius (about the reference plane z = 0).
struct PlateResultants {
  double N_r = 0.0, N_theta = 0.0;  ///< N/m
  double M_r = 0.0, M_theta = 0.0;  ///< N
};

/// Integration constants and stiffness of one region of the closed-form solution.
struct ClptRegion {
  LaminateRegion stiffness;
  PiezoResultants piezo;
  double q = 0.0;                                      ///< net transverse load, Pa along +z
  double a = 0.0, b = 0.0, c = 0.0, d = 0.0, e = 0.0;  ///< see file comment (SI)
};

/// The closed-form solution for one load case.
class ClptSolution {
 public:
  ClptSolution() = default;
  ClptSolution(std::vector<ClptRegion> regions, double relative_residual);

  /// w(r), m, for 0 <= r <= Ro.
  double deflection(double r) const;
  /// dw/dr, -.
  double slope(double r) const;
  /// u(r) at the reference plane z = 0 (bottom face of layer 0), m.
  double radial_displacement(double r) const;
  /// Resultants at r (r > 0; at r = 0 the limit is taken at r = 1e-9 Ro).
  PlateResultants resultants(double r) const;
  /// w(0), m.
  double center_deflection() const { return deflection(0.0); }
  /// V = integral_0^Ro 2 pi r w dr, m^3, in closed form: per region
  /// 2 pi [q (r2^6 - r1^6)/(384 D*) + a (r2^4 - r1^4)/4
  ///       + b (r2^2 (ln r2 - 1/2) - r1^2 (ln r1 - 1/2))/2 + c (r2^2 - r1^2)/2]
  /// (Appendix A's vdisp, with its "(log(Ro) - 5)" corrected to "- .5").
  double displaced_volume() const;
  const std::vector<ClptRegion>& regions() const { return regions_; }
  /// ||A x - b|| / ||b|| of the equilibrated constant system (diagnostic).
  double relative_residual() const { return relative_residual_; }

 private:
  const ClptRegion& region_at(double r) const;
  std::vector<ClptRegion> regions_;
  double relative_residual_ = 0.0;
};

/// Solves the closed form for one load.
/// @param[in] laminate  validated stack; any number of layers and regions
/// @param[in] load      voltages per layer (V) and a pressure (Pa) on one face
/// @throws InputError on bad input; SolverError if the constant system is singular
ClptSolution solve_clpt(const Laminate& laminate, const PlateLoad& load);

/// C_P, C_E (Eq. 3-2) and center deflections per volt / per pascal from two CLPT
/// solves. The drive is `per_volt_drive` (voltages for 1 V of drive; default:
/// every piezo layer at 1 V); the pressure acts on `pressure_face`.
StrokeCoefficients clpt_stroke_coefficients(const Laminate& laminate,
                                            Face pressure_face = Face::top);
StrokeCoefficients clpt_stroke_coefficients(const Laminate& laminate,
                                            const PlateLoad& per_volt_drive,
                                            Face pressure_face = Face::top);

}  // namespace microcomp::fem
