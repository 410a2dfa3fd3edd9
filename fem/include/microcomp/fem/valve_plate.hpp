// The tethered valve plate (MODELS.md section 2): an SU-8 disc held by arms of
// straight beam segments, clamped at the arm anchors. From the planform FE
// (planform_plate.hpp, DKT + LST) it extracts the valve spring constant k_v, the
// effective mass m_eff = k_v / omega_1^2 (Eq. 3-36) and the lowest modes, and
// compares k_v with the fixed-guided beam formula of Eq. 3-29..3-32.
//
// Why the beam formula overestimates k_v (FE/beam < 1 for turned arms): each
// segment is modelled as a fixed-guided beam, but the joints between segments are
// neither fixed nor guided: a turned segment's end moment twists the next one
// (torsion, GJ ~ (1/3) G w t^3 (1 - 0.63 t/w) is comparable to EI for w ~ t), the
// root on the plate rim and the anchor are elastic (root flexibility), and the plate
// itself bends a little. All of these add compliance the series formula omits.
//
// The built-in device's valve (validation/devices/le-single-stage.yaml,
// docs/device-schema.md): r2 = 0.8 mm, r1 = 0.5 mm, t = 100 um SU-8 (E = 4.02 GPa,
// nu = 0.22, rho = 1145 kg/m^3), three arms at 120 deg, each 127 um wide: radial
// 0.25 mm, turn +90 deg, tangential 1.2 mm, turn -90 deg, radial 0.25 mm to the
// anchor. FE: k_v = 473.3 N/m on the automatic mesh (51 um), 471.3 N/m at 25 um
// (Table 3-10: 473), k_point = 450.1 N/m, beam formula 870.6 N/m (FE/beam 0.54),
// f1 = 6.86 kHz (piston), tilt pair 14.62 kHz, m_eff = 2.55e-7 kg
// (tests/pipeline/test_valve_dynamics.cpp).
#pragma once

#include <vector>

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

struct ValvePlateOptions {
  meshes::PlanformMeshOptions mesh;  ///< element_size 0 = automatic (2.5 per arm width)
  int mode_count = 6;                ///< modes computed and classified (>= 1)
};

enum class ValveModeKind {
  piston,         ///< the plate disc translates: its mean w dominates
  tilt,           ///< the plate disc rotates: first moments of w dominate, mean ~ 0
  plate_bending,  ///< the plate disc deforms (neither rigid motion dominates)
  arm,            ///< the arms move, the plate disc hardly
  other,
};

/// One mode with its classification from the vertex w over the plate disc.
/// Participations are cosines of w (P1 over the plate disc, L2 inner product) with the
/// rigid-plate shapes: piston = <w, 1> / (|w| |1|); tilt = |(<w, x>/|x|, <w, y>/|y|)| / |w|
/// (1, x, y are orthogonal on the disc, so piston^2 + tilt^2 <= 1).
struct ValveMode {
  double frequency = 0.0;  ///< Hz
  ValveModeKind kind = ValveModeKind::other;
  double piston_participation = 0.0;  ///< in [0, 1]
  double tilt_participation = 0.0;    ///< in [0, 1]
};

struct ValvePlateCharacterization {
  double stiffness =
      0;  ///< k_v = p A_plate / mean plate deflection under uniform p on the plate disc (N/m)
  double stiffness_point_load = 0;    ///< F / w(centre) under a central point force (N/m)
  double effective_mass = 0;          ///< k_v / omega_1^2 (Eq. 3-36), kg
  double f1 = 0;                      ///< lowest frequency, Hz
  double tilt_mode_frequency = 0;     ///< lowest tilt mode, Hz (0 if none among the modes)
  std::vector<ValveMode> modes;       ///< the first mode_count
  double beam_formula_stiffness = 0;  ///< Eq. 3-29..3-32, N/m
  double plate_mass = 0;              ///< rho t A_plate, kg
  double total_mass = 0;              ///< rho t (plate + arms), kg
  meshes::MeshQuality mesh_quality;
  int dof_count = 0;                         ///< free DOFs
  PlanformStaticSolution pressure_solution;  ///< under 1 Pa on the plate disc (for VTU output)
  PlanformModes modal;
  meshes::TriangleMesh mesh;
};

/// Eq. 3-29..3-32 for any arm list: k_v = sum over arms of 1 / sum_i L_i^3 / (E w_i t^3)
/// (fixed-guided beams in series, arms in parallel), N/m.
/// @throws InputError ("valve.tether...", "youngs_modulus", "thickness")
double beam_formula_stiffness(const meshes::TetheredValvePlanform& valve, double youngs_modulus,
                              double thickness);

/// Meshes the planform (meshes::mesh_tethered_valve), clamps every anchor edge
/// (valve_edges::anchor_base + k), and solves (characterize_valve_plate_mesh): uniform pressure on
/// the plate disc (regions seat_hole + seat_land) for k_v, a central point force, and the lowest
/// options.mode_count modes.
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
/// point force). beam_formula_stiffness is 0 (no beam chain known); options.mesh is
/// not used (the mesh is given).
/// @param mesh       m, e.g. meshes::mesh_tethered_valve or meshes::mesh_polygon_valve
/// @param thickness  plate and arm thickness t, m (> 0)
/// @throws InputError ("mesh.triangle_region": no plate-disc triangles, "mesh.edges":
///         no anchor edge, material, thickness, options; PlanformPlateModel::validate);
///         SolverError
ValvePlateCharacterization characterize_valve_plate_mesh(meshes::TriangleMesh mesh,
                                                         const ValvePlateMaterial& material,
                                                         double thickness,
                                                         const ValvePlateOptions& options = {});

/// The plate model of a mesh carrying the valve tags: one isotropic layer of the
/// given thickness on every region, clamped on every edge tag >= anchor_base.
/// @throws InputError ("mesh.triangle_region": no plate-disc triangles, "mesh.edges":
///         no anchor edge)
PlanformPlateModel valve_plate_model(meshes::TriangleMesh mesh, const ValvePlateMaterial& material,
                                     double thickness);

/// characterize_valve_plate_mesh on an assembled plate of valve_plate_model (its
/// factorisation is reused; the fluid-structure coupling shares the same plate).
ValvePlateCharacterization characterize_valve_plate(const PlanformPlate& plate,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options = {});

/// A valve given as an outline (meshes::PolygonValvePlanform): meshes it
/// (meshes::mesh_polygon_valve with options.mesh) and runs
/// characterize_valve_plate_mesh; beam_formula_stiffness is 0.
/// @throws InputError ("valve.planform..." geometry, material, thickness, options); SolverError
ValvePlateCharacterization characterize_valve_plate(const meshes::PolygonValvePlanform& valve,
                                                    const ValvePlateMaterial& material,
                                                    double thickness,
                                                    const ValvePlateOptions& options = {});

/// "piston", "tilt", "plate_bending", "arm", "other".
const char* to_string(ValveModeKind kind);

}  // namespace microcomp::fem
