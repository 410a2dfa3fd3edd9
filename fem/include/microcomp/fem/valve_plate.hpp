// The tethered valve plate: an SU-8 disc held by arms of straight beam
// segments, clamped at the arm anchors. It extracts the valve spring constant
// k_v, the effective mass m_eff, the lowest modes (classified by their whole
// motion) and the fixed-guided beam formula of Eq. 3-29..3-32, on one of four
// structural models:
//
//  - solid: 3-D elasticity (extruded_solid.hpp), quadratic wedges through the
//    thickness, the anchor side faces clamped, the pressure on the bottom face of
//    the plate disc. It assumes nothing about the arms' width-to-thickness ratio
//    and is the reference the others are judged against: 2.5 elements across the
//    narrowest arm, the plate disc at the plate thickness, 2 layers (3 layers or
//    half the arm elements move the built-in valve's k_v by -0.2 % and -0.3 %).
//  - coarse_solid (production, the default): the same 3-D elasticity on the
//    coarsest mesh that keeps it within about 1 % of the reference: one element
//    across the narrowest arm (and 4 across r2), the disc at min(4 t, r2 / 4),
//    2 layers. One layer
//    is not enough (+6.5 % on k_v at every w / t <= 0.6: a single quadratic
//    element through the thickness cannot follow the warping of a bar that is
//    narrower than it is thick), while the in-plane size hardly matters (2 or 3
//    elements across the arm change k_v by 0.2 %). Measured against the reference
//    on folded Z and U arms, three and four of them, w / t = 0.3..3: k_v within
//    1.1 %, piston and tilt frequencies within 0.6 %, m_eff within 0.2 %, at a
//    fifth to a third of its unknowns (the built-in valve: 25,000, 1.4 s).
//    Nothing of the plate models' assumptions is left, so it holds for the
//    narrow arms where they fail.
//  - plate: the planform plate FE (DKT + LST, planform_plate.hpp)
//    with Saint-Venant torsion on the arms (StripTorsion): each arm triangle's
//    twisting stiffness along its segment is scaled by J(w, t) / (w t^3 / 3)
//    (bar_section.hpp). A Kirchhoff strip twists with G w t^3 / 3 whatever its
//    width; a bar with w / t = 1.27 (the built-in arm) has half that, with
//    w / t = 0.4 an eighth. Folded arms carry the plate's load largely in
//    torsion, so this is the correction that matters; the transverse shear a
//    Kirchhoff element omits is 2.93 (t / L)^2 of a segment's bending compliance
//    (2 % for L / t = 12, 33 % for the short L / t = 3 legs, which carry little
//    of the compliance). Outline valves have no segment list: their strips'
//    axes and widths are read off the mesh (mesh_arm_strips). Against the solid
//    it is within 3 % at w / t = 0.3 but 8..18 % stiff at w / t = 0.6..3: what
//    no Kirchhoff element has, the short legs' transverse shear and the
//    through-thickness flexibility of roots, corners and anchors, is missing.
//  - kirchhoff_plate: the same plate FE without the torsion correction.
//
// Modes are told apart by their whole motion: the share of the modal kinetic
// energy out of the plane, the disc's mean deflection a_k of the mass-normalised
// mode (its participation in the lumped coordinate, the plate disc's mean
// lift), and the cosines of the disc's w with the rigid piston and tilt shapes.
// The static disc compliance is 1/k_v = sum_k a_k^2 / omega_k^2; the piston mode
// is the out-of-plane mode with the largest share k_v a_k^2 / omega_k^2 of it,
// and m_eff = 1 / a_p^2 is its modal mass seen from the lumped coordinate (the
// single-degree-of-freedom oscillator that has the piston mode's force
// response). An in-plane mode below the piston mode is flagged.
#pragma once

#include <vector>

#include "microcomp/fem/extruded_solid.hpp"
#include "microcomp/fem/planform_plate.hpp"
#include "microcomp/meshes/planform.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace microcomp::fem {

/// One isotropic plate material (SU-8: E = 2..5 GPa depending on bake).
struct ValvePlateMaterial {
  double youngs_modulus = 0.0;  ///< Pa (> 0)
  double poisson_ratio = 0.0;   ///< -1 < nu < 0.5
  double density = 0.0;         ///< kg/m^3 (> 0)
};

enum class ValveStructureModel {
  coarse_solid,     ///< 3-D elasticity on the production mesh (the default)
  plate,            ///< planform plate FE with Saint-Venant torsion on the arms
  kirchhoff_plate,  ///< planform plate FE, Kirchhoff torsion everywhere
  solid,            ///< 3-D elasticity, quadratic wedges, on the reference mesh
};

/// solid or coarse_solid: the model is ExtrudedSolid.
bool is_solid(ValveStructureModel model);

struct ValvePlateOptions {
  /// element_size and plate_element_size 0 = the model's automatic mesh
  /// (structure_mesh_options)
  meshes::PlanformMeshOptions mesh;
  int mode_count = 6;  ///< modes computed and classified (>= 1)
  ValveStructureModel model = ValveStructureModel::coarse_solid;
  int solid_layers = 2;  ///< solid models: quadratic element layers through the thickness
};

/// The planform mesh a structural model is meant to run on (the header's
/// discretisations), filled in where `mesh` leaves the automatic 0: plate models
/// 2.5 elements across the narrowest arm and 8 across r2; solid the same with the
/// plate disc no finer than the thickness t; coarse_solid one element across the
/// narrowest arm and 4 across r2, the disc at min(4 t, r2 / 4) (never finer than
/// the arms).
/// @param plate_radius  r2, m; @param thickness  t, m
meshes::PlanformMeshOptions structure_mesh_options(ValveStructureModel model,
                                                   meshes::PlanformMeshOptions mesh,
                                                   double plate_radius, double thickness);

enum class ValveModeKind {
  piston,         ///< the plate disc translates: its mean w dominates
  tilt,           ///< the plate disc rotates: first moments of w dominate, mean ~ 0
  plate_bending,  ///< the plate disc deforms (neither rigid motion dominates)
  arm,            ///< the arms move, the plate disc hardly
  in_plane,       ///< most of the kinetic energy is in the plane (the arms swing sideways)
  other,
};

/// One mode and what its motion is. Piston and tilt participations are cosines
/// of the disc's w (P1 over the plate disc, L2 inner product) with the rigid-plate
/// shapes: piston = <w, 1> / (|w| |1|); tilt = |(<w, x>/|x|, <w, y>/|y|)| / |w|
/// (1, x, y are orthogonal on the disc, so piston^2 + tilt^2 <= 1). For the solid,
/// w is the mid-plane's.
struct ValveMode {
  double frequency = 0.0;  ///< Hz
  ValveModeKind kind = ValveModeKind::other;
  double piston_participation = 0.0;   ///< in [0, 1]
  double tilt_participation = 0.0;     ///< in [0, 1]
  double out_of_plane_fraction = 0.0;  ///< share of phi^T M phi out of the plane, in [0, 1]
  /// a_k: mean plate-disc deflection of the mass-normalised mode, m / sqrt(kg)
  double disc_amplitude = 0.0;
  /// k_v a_k^2 / omega_k^2: share of the static plate-disc compliance, in [0, 1]
  double compliance_share = 0.0;
};

struct ValvePlateCharacterization {
  ValveStructureModel model = ValveStructureModel::coarse_solid;
  /// k_v = p A_plate / mean plate deflection under uniform p on the plate disc (N/m)
  double stiffness = 0;
  /// F / w(centre) under a central point force (N/m); 0 for the solid (a point
  /// force has no finite deflection in 3-D elasticity)
  double stiffness_point_load = 0;
  double effective_mass = 0;           ///< 1 / a_p^2 of the piston mode, kg
  double f1 = 0;                       ///< lowest frequency (any kind), Hz
  double piston_mode_frequency = 0;    ///< the piston mode, Hz
  double piston_compliance_share = 0;  ///< its share of the static compliance
  double tilt_mode_frequency = 0;      ///< lowest tilt mode, Hz (0 if none among the modes)
  /// An in-plane mode lies below the piston mode (it would be a lumped model's blind spot).
  bool in_plane_mode_below_piston = false;
  std::vector<ValveMode> modes;         ///< the first mode_count
  double beam_formula_stiffness = 0;    ///< Eq. 3-29..3-32, N/m
  double plate_mass = 0;                ///< rho t A_plate, kg
  double total_mass = 0;                ///< rho t (plate + arms), kg
  int torsion_corrected_triangles = 0;  ///< plate: arm triangles with Saint-Venant torsion
  int solid_layers = 0;                 ///< solid: element layers through the thickness
  meshes::MeshQuality mesh_quality;
  int dof_count = 0;                         ///< free DOFs
  PlanformStaticSolution pressure_solution;  ///< w under 1 Pa on the plate disc (VTU output)
  /// Frequencies and vertex w of the modes (the solid's mid-plane w; shapes empty for it)
  PlanformModes modal;
  meshes::TriangleMesh mesh;
};

/// The segments of a tethered valve's arms as strips: centreline ends and width.
struct ArmStrip {
  int arm = 0;
  meshes::Point2 start, end;  ///< m
  double width = 0.0;         ///< m
};
std::vector<ArmStrip> arm_strips(const meshes::TetheredValvePlanform& valve);

/// The same read off a mesh (an outline valve has no segment list): for every arm
/// triangle, a strip through its centroid along the nearest free side of its arm
/// (edge tag arm_side), as wide as the distance between that side and the nearest
/// side facing it. Triangles with no facing side (an arm end) get none.
std::vector<ArmStrip> mesh_arm_strips(const meshes::TriangleMesh& mesh);

/// Saint-Venant torsion on every arm triangle (region arm_base + k): the strip of
/// arm k nearest to the triangle's centroid gives the axis and J(w, t) / (w t^3 / 3).
std::vector<StripTorsion> arm_strip_torsion(const meshes::TriangleMesh& mesh,
                                            const std::vector<ArmStrip>& strips, double thickness);

/// Eq. 3-29..3-32 for any arm list: k_v = sum over arms of 1 / sum_i L_i^3 / (E w_i t^3)
/// (fixed-guided beams in series, arms in parallel), N/m.
/// @throws InputError ("valve.tether...", "youngs_modulus", "thickness")
double beam_formula_stiffness(const meshes::TetheredValvePlanform& valve, double youngs_modulus,
                              double thickness);
/// The same for arm chains alone (e.g. meshes::outline_arm_chains of an outline valve).
/// @throws InputError ("youngs_modulus", "thickness")
double beam_formula_stiffness(const std::vector<meshes::TetherArm>& arms, double youngs_modulus,
                              double thickness);

/// Meshes the planform (meshes::mesh_tethered_valve), clamps every anchor edge
/// (valve_edges::anchor_base + k), and solves on options.model
/// (characterize_valve_plate_mesh with the arms' strips): uniform pressure on the
/// plate disc (regions seat_hole + seat_land) for k_v, a central point force (plate
/// models), and the lowest options.mode_count modes; sets beam_formula_stiffness.
/// @param thickness  plate and arm thickness t, m (> 0)
/// @throws InputError (geometry, material, thickness, options); SolverError
ValvePlateCharacterization characterize_valve_plate(const meshes::TetheredValvePlanform& valve,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options = {});

/// The FE part of characterize_valve_plate on any mesh carrying the valve tags:
/// regions seat_hole (optional) and seat_land form the plate disc (uniform pressure,
/// k_v, plate mass, mode classification), every other region is arm; every edge tag
/// >= valve_edges::anchor_base is clamped; the centre (0, 0) must be a mesh vertex (the
/// point force). The plate model puts Saint-Venant torsion on the arms of `strips`
/// (none given: mesh_arm_strips of the mesh). beam_formula_stiffness is 0
/// (no beam chain known); options.mesh is not used (the mesh is given).
/// @param mesh       m, e.g. meshes::mesh_tethered_valve or meshes::mesh_polygon_valve
/// @param thickness  plate and arm thickness t, m (> 0)
/// @throws InputError ("mesh.triangle_region": no plate-disc triangles, "mesh.edges":
///         no anchor edge, material, thickness, options; PlanformPlateModel::validate);
///         SolverError
ValvePlateCharacterization characterize_valve_plate_mesh(meshes::TriangleMesh mesh,
                                                         const ValvePlateMaterial& material,
                                                         double thickness,
                                                         const ValvePlateOptions& options = {},
                                                         const std::vector<ArmStrip>& strips = {});

/// The plate model of a mesh carrying the valve tags: one isotropic layer of the
/// given thickness on every region, clamped on every edge tag >= anchor_base, with
/// Saint-Venant torsion on the arms of the given strips (none: Kirchhoff plate).
/// @throws InputError ("mesh.triangle_region": no plate-disc triangles, "mesh.edges":
///         no anchor edge)
PlanformPlateModel valve_plate_model(meshes::TriangleMesh mesh, const ValvePlateMaterial& material,
                                     double thickness, const std::vector<ArmStrip>& strips = {});

/// The solid model of a mesh carrying the valve tags: the planform extruded through
/// the thickness in `layers` quadratic layers, every anchor side face clamped.
ExtrudedSolidModel valve_solid_model(meshes::TriangleMesh mesh, const ValvePlateMaterial& material,
                                     double thickness, int layers);

/// characterize_valve_plate_mesh on an assembled plate of valve_plate_model (its
/// factorisation is reused; the fluid-structure coupling shares the same plate).
/// options.model must be a plate model (the plate decides its torsion).
ValvePlateCharacterization characterize_valve_plate(const PlanformPlate& plate,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options = {});

/// characterize_valve_plate_mesh on an assembled solid of valve_solid_model (its
/// factorisation is reused; the fluid-structure coupling may share the same solid).
/// No point-force stiffness (0): a point force has no finite deflection in 3-D.
ValvePlateCharacterization characterize_valve_plate(const ExtrudedSolid& solid,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options = {});

/// A valve given as an outline (meshes::PolygonValvePlanform): meshes it
/// (meshes::mesh_polygon_valve with options.mesh) and runs
/// characterize_valve_plate_mesh; beam_formula_stiffness from the arm chains of
/// meshes::outline_arm_chains, 0 when the arms are not chains of straight beams.
/// @throws InputError ("valve.planform..." geometry, material, thickness, options); SolverError
ValvePlateCharacterization characterize_valve_plate(const meshes::PolygonValvePlanform& valve,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options = {});

/// "piston", "tilt", "plate_bending", "arm", "in_plane", "other".
const char* to_string(ValveModeKind kind);
/// "coarse_solid", "plate", "kirchhoff_plate", "solid".
const char* to_string(ValveStructureModel model);

}  // namespace microcomp::fem
