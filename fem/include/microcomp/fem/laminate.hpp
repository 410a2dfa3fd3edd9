// Circular laminate plates: the layer stack of a piezo unimorph (or any
// axisymmetric stack of isotropic layers), its edge support and its loads.
//
// Geometry and conventions (used by every solver in fem/):
//  - Layers are listed bottom to top. By default layer k lies directly on layer
//    k-1 (z_bottom(k) = z_bottom(k-1) + t(k-1)), whatever radii they cover (a
//    layer absent at some radius leaves a void there, nothing slides down).
//    Layer::z_bottom overrides that, so side-by-side segments (a centre electrode
//    and a ring electrode in one PZT sheet) share one level; layers may not
//    overlap. z = 0 is the bottom face of layer 0 and is the reference plane of
//    the in-plane displacement u(r).
//  - Each layer covers the annulus r_inner <= r <= r_outer (r_inner = 0: a disc).
//    The plate edge is at Laminate::outer_radius (Ro); no layer may extend past it.
//    The radii where any layer starts or ends split the plate into radial regions;
//    inside a region the stack is constant.
//  - w(r) is positive along +z (from the bottom face towards the top face).
//  - A piezo layer with voltage V (top electrode minus bottom electrode) has the
//    isotropic in-plane free strain Lambda = d31 * V / thickness. With d31 > 0 and
//    V > 0 the layer expands; a layer above the neutral plane then bulges the plate
//    towards +z. (Appendix A of the dissertation uses d31 = +175e-12 m/V this way;
//    the physical PZT-5A d31 is negative, which only flips the sign of V.)
//  - A pressure acts on one face, pushing into the plate: on the top face it
//    pushes along -z, on the bottom face along +z.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace microcomp::fem {

/// One isotropic layer of a plate's stack, its material, thickness and level
/// (SI). The circular laminate places it on an annulus (AnnularLayer); a
/// planform section (planform_plate.hpp) on mesh regions.
struct Layer {
  std::string name;             ///< names the layer for voltages and messages
  double youngs_modulus = 0.0;  ///< E, Pa (> 0)
  double poisson_ratio = 0.0;   ///< nu, -1 < nu < 0.5
  double density = 0.0;         ///< rho, kg/m^3 (>= 0; only dynamics uses it)
  double thickness = 0.0;       ///< t, m (> 0)
  /// m; bottom face of this layer. Default: the top face of the previous layer (0 for layer 0).
  std::optional<double> z_bottom;
  bool piezoelectric = false;          ///< a piezo layer must give d31
  std::optional<double> d31;           ///< m/V (= C/N); required when piezoelectric
  std::optional<double> permittivity;  ///< eps33^T, F/m; only for the capacitance
};

/// A layer of the circular laminate: over the annulus r_inner <= r <= r_outer.
struct AnnularLayer : Layer {
  double r_inner = 0.0;  ///< m, >= 0
  double r_outer = 0.0;  ///< m, r_inner < r_outer <= Laminate::outer_radius
};

enum class EdgeCondition {
  clamped,           ///< w = 0, w' = 0, u = 0 at Ro
  simply_supported,  ///< w = 0, M_r = 0, N_r = 0 at Ro (pinned, radially free)
  /// w = 0, u = 0 and a rotational spring at Ro: M_r = k_theta w' with k_theta =
  /// Laminate::edge_rotational_stiffness (a mount that yields in rotation: an
  /// O-ring, a glue bead). k_theta -> infinity is clamped.
  elastic,
};

/// A face of a plate or solid: the one a pressure or traction acts on.
enum class Face { top, bottom };

/// Interpolation of the in-plane (membrane) displacements of a plate element.
enum class MembraneInterpolation {
  linear,     ///< u (and v) at the element's corners: CST on triangles
  quadratic,  ///< plus mid-sides: LST on triangles; consistent with the linear curvature
};

struct Laminate {
  std::vector<AnnularLayer> layers;  ///< bottom to top
  double outer_radius = 0.0;         ///< Ro, m: the edge support
  EdgeCondition edge = EdgeCondition::clamped;
  /// k_theta, N m/rad per metre of edge (EdgeCondition::elastic), > 0.
  double edge_rotational_stiffness = 0.0;
};

/// Static load case. The solvers are linear, so any load is a sum of these.
struct PlateLoad {
  /// V, one entry per layer (0 for passive layers), or empty for no voltage.
  std::vector<double> layer_voltage;
  double pressure = 0.0;  ///< Pa, uniform over 0 <= r <= Ro, acting on pressure_face
  Face pressure_face = Face::top;
};

/// Stiffness of one radial region, about the reference plane z = 0
/// (A_ij = sum Q_ij t, B_ij = sum Q_ij (z1^2 - z0^2)/2, D_ij = sum Q_ij (z1^3 - z0^3)/3,
/// Q11 = E/(1-nu^2), Q12 = nu E/(1-nu^2); Appendix A, Aint/Bint/Dint), and mass
/// moments I_n = sum rho (z1^(n+1) - z0^(n+1))/(n+1).
struct LaminateRegion {
  double r_inner = 0.0, r_outer = 0.0;  ///< m
  double A11 = 0.0, A12 = 0.0;          ///< N/m
  double B11 = 0.0, B12 = 0.0;          ///< N
  double D11 = 0.0, D12 = 0.0;          ///< N m
  double I0 = 0.0;                      ///< kg/m^2 (rho*t summed)
  double I1 = 0.0;                      ///< kg/m
  double I2 = 0.0;                      ///< kg (rotary inertia)
  std::vector<int> layers;              ///< indices of the layers present

  /// Bending stiffness with the membrane-bending coupling condensed out,
  /// D* = D11 - B11^2/A11 (N m); equals E t^3/(12(1-nu^2)) for one layer.
  double reduced_bending_stiffness() const { return D11 - B11 * B11 / A11; }
};

/// Piezo "free" resultants of a region under a load (Appendix A, Npr and Mpr):
/// N_p = sum_k E_k/(1-nu_k) * Lambda_k * t_k (N/m),
/// M_p = sum_k E_k/(1-nu_k) * Lambda_k * (z1^2 - z0^2)/2 (N), Lambda_k = d31_k V_k / t_k.
struct PiezoResultants {
  double N = 0.0;
  double M = 0.0;
};

/// Checks the laminate; throws microcomp::InputError naming the field
/// ("laminate.layers[1].thickness", "laminate.outer_radius", ...).
void validate(const Laminate& laminate);

/// Checks a load against a (valid) laminate: layer_voltage size, voltage only on
/// piezo layers, finite values. Throws InputError ("load.layer_voltage[2]", ...).
void validate(const Laminate& laminate, const PlateLoad& load);

/// Bottom face z of each layer (m), resolving the z_bottom defaults.
std::vector<double> layer_bottoms(const Laminate& laminate);

/// Region boundaries 0 = b_0 < b_1 < ... < b_n = Ro: every layer edge.
std::vector<double> region_breakpoints(const Laminate& laminate);

/// The radial regions with their ABD stiffness and mass moments (validates first).
/// Throws InputError if some radius is covered by no layer.
std::vector<LaminateRegion> laminate_regions(const Laminate& laminate);

/// Piezo resultants of one region under `load` (Appendix A, Npr/Mpr), in N/m and N.
PiezoResultants piezo_resultants(const Laminate& laminate, const LaminateRegion& region,
                                 const PlateLoad& load);

/// Net transverse load q in Pa along +z: -pressure on the top face, +pressure on the bottom.
double transverse_load(const PlateLoad& load);

/// A load with `volts` on every piezo layer and nothing else.
PlateLoad voltage_load(const Laminate& laminate, double volts);

/// A load with only a pressure (Pa) on `face`.
PlateLoad pressure_load(double pressure, Face face = Face::top);

/// Free capacitance of piezo layer k, eps33^T * area / t (F): the layer free to
/// strain in its plane (stress-free).
/// Throws InputError if the layer is not piezoelectric or has no permittivity.
double piezo_free_capacitance(const Laminate& laminate, int layer);

/// Clamped capacitance of piezo layer k with its in-plane strain held at zero
/// (plane stress through the thickness):
///   C0 = (eps33^T - 2 d31^2 E / (1 - nu)) * area / t = (1 - k_p^2) eps33^T area / t,
/// k_p^2 = 2 d31^2 / (eps33^T (s11 + s12)) the planar coupling factor. This is the
/// capacitance the plate FE's mechanical coordinates see: the charge is
/// Q = C0 U + f^T x (f the FE's load vector per volt, x the displacements).
/// Throws InputError as piezo_free_capacitance.
double piezo_clamped_capacitance(const Laminate& laminate, int layer);

/// Sum of piezo_free_capacitance over the piezo layers, F.
double free_capacitance(const Laminate& laminate);

/// Sum of piezo_clamped_capacitance over the piezo layers (every electrode at the
/// drive voltage, as voltage_load drives them), F.
double clamped_capacitance(const Laminate& laminate);

/// The dissertation's piezo disc (Table 3-2, Appendix A): brass E = 110 GPa,
/// nu = 0.27, rho = 8500 kg/m^3, t = 0.21 mm, 0..10 mm; PZT-5A E = 63 GPa,
/// nu = 0.3, rho = 7750 kg/m^3, t = 0.21 mm, 0..7.5 mm, d31 = +175e-12 m/V,
/// eps33 = 1700 eps0; bond and electrodes of thickness 0 omitted. Clamped at Ro.
Laminate seed_piezo_disc();

}  // namespace microcomp::fem
