// Laminate plates of arbitrary planform (triangle meshes): statics and modes.
//
// Kinematics (classical laminate plate theory, as in laminate.hpp and
// axisymmetric_plate.hpp): in-plane displacement u + z beta_x, v + z beta_y,
// transverse w, z = 0 at the bottom face of layer 0 (the reference plane).
// Generalised strains e = [eps; kappa],
//   eps   = [u,x, v,y, u,y + v,x]                         (membrane)
//   kappa = [beta_x,x, beta_y,y, beta_x,y + beta_y,x]     (bending; Kirchhoff beta = -grad w)
// and resultants [N; M] = [A B; B D] e - [N_p; M_p] with the section's ABD matrix
// (A_ij = sum Q_ij t, B_ij = sum Q_ij (z1^2 - z0^2)/2, D_ij = sum Q_ij (z1^3 - z0^3)/3)
// and the piezo free resultants N_p = M_p-like sums of E/(1-nu) d31 V/t (laminate.hpp).
//   K = sum_e int B^T C B dA        f = sum_e int (B^T s_p + N_w^T q) dA
//   M = sum_e int [I0 (N_u N_u + N_v N_v + N_w N_w) + I1 (N_u N_bx + N_v N_by + sym.)
//                  + I2 (N_bx N_bx + N_by N_by)] dA      (kinetic energy of u + z beta, w)
//
// Element. Bending: DKT, the Discrete Kirchhoff Triangle (Batoz, Bathe & Ho,
// IJNME 15, 1980): DOFs w, theta_x = dw/dy, theta_y = -dw/dx at the corners
// (right-hand rotations about x and y); beta = (beta_x, beta_y) = (theta_y, -theta_x)
// is quadratic, equal to -grad w at the corners, with the tangential component at
// each mid-side equal to -dw/ds of the Hermite-cubic edge w and the normal component
// linear along the edge. kappa is linear in the element, so K is exact with a
// 3-point rule. The mass and the pressure load need w inside the element: the
// reduced Hermite cubic (Ciarlet), whose centroid value is eliminated by
// w_c = sum_i [w_i / 3 + grad w_i . (c - x_i) / 6] (exact for quadratics); along each
// edge it is the same cubic DKT assumes, so w is C0 and the load is consistent.
// Rotary inertia I2 and the membrane-rotation coupling I1 are included, with the
// DKT beta field.
//
// Membrane: quadratic (LST, 6 nodes: u, v at the corners and mid-sides; default) or
// linear (CST). LST strain is linear like the DKT curvature, so an eccentric
// laminate (B != 0, e.g. a piezo unimorph, whose neutral plane lies off z = 0)
// can hold eps = -z_n kappa element by element; CST's constant strain cannot, which
// stiffens the coupled bending. Measured on the seed piezo disc (clamped, centre
// deflection vs CLPT, h = 2 / 1 / 0.5 mm; tests/fem/test_planform_plate_validation.cpp):
//   10 kPa: LST +3.2e-3 / +8.7e-4 / +2.4e-4 (2235 / 8147 / 33272 DOFs)
//           CST -2.5e-2 / -8.1e-3 / -2.0e-3 (975 / 3625 / 14970 DOFs)
//   60 V:   LST -1.2e-3 / -1.5e-3 / -4.0e-4; CST -5.0e-4 / -1.5e-3 / -3.7e-4
// so LST is ~8x more accurate per mesh under pressure, and better at equal DOFs.
//
// Why Kirchhoff (DKT), not Reissner-Mindlin, for the valve arms (100 um SU-8,
// L/t ~ 3..12): the shear share of a fixed-guided beam's compliance is
// 12 E I / (k G A L^2) = 2 (1 + nu) t^2 / (k L^2) = 2.93 (t/L)^2 for nu = 0.22,
// k = 5/6: 33 % at L/t = 3, 7.3 % at L/t = 6, 2.0 % at L/t = 12. The arm compliance
// is sum L_i^3 / (w_i t^3), dominated by its longest segment (L/t ~ 10..12, 2-3 %),
// so shear softens the arm by ~2-3 % (shear term weighted by L_i, not L_i^3), inside
// the uncertainty of the SU-8 modulus (2-5 GPa); a Mindlin element would add shear
// locking risk at these ratios for that. The built-in device's arm (0.25 + 1.2 +
// 0.25 mm, valve_plate.hpp): 2.93 t^2 sum L_i / sum L_i^3 = 2.8 % (the 0.25 mm radial
// segments, L/t = 2.5, are shear-dominated but carry 1.8 % of the bending compliance).
//
// Supports on tagged mesh edges (meshes::TaggedEdge::tag):
//   clamped:          w = theta_x = theta_y = 0 and u = v = 0 on every node of the edge;
//   simply_supported: w = 0 and u = v = 0 (pinned; rotations free). Note: unlike the
//                     axisymmetric SS (N_r = 0), the in-plane motion is held.
// K on the free DOFs is factorised once by CHOLMOD (supernodal LL^T) and reused for
// every load and for the sigma = 0 shift-invert modes.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "microcomp/fem/laminate.hpp"
#include "microcomp/meshes/planform.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace microcomp::fem {

/// The layer stack on some mesh regions, bottom to top; z = 0 is the bottom face.
struct PlanformSection {
  std::vector<int> regions;   ///< triangle region tags this stack covers
  std::vector<Layer> layers;  ///< their free strain: the sign rule of laminate.hpp
};

/// A supported edge: clamped or simply supported (EdgeCondition::elastic is the
/// axisymmetric plate's rotational spring and is rejected here).
struct EdgeSupport {
  int tag = 0;  ///< tag of meshes::TaggedEdge
  EdgeCondition condition = EdgeCondition::clamped;
};

/// Saint-Venant torsion of a narrow strip on one triangle. A Kirchhoff plate strip
/// of width w twists with G w t^3 / 3 whatever w / t; a bar has G J(w, t)
/// (bar_section.hpp), up to 8x less for w / t = 0.4. On this triangle the section's
/// twisting stiffness about its mid-plane in the strip's axes (s along the strip,
/// n across) is scaled: D_sn' = B_sn^2 / A_sn + ratio (D_sn - B_sn^2 / A_sn), so a
/// uniform twist of the strip stores ratio times the plate's torsion energy;
/// bending along and across the strip and the membrane are unchanged.
struct StripTorsion {
  int triangle = 0;            ///< index into mesh.triangles
  double direction = 0.0;      ///< strip axis s, rad from +x
  double torsion_ratio = 1.0;  ///< J / (w t^3 / 3), in (0, 1]
};

struct PlanformPlateModel {
  meshes::TriangleMesh mesh;              ///< m; every triangle region in exactly one section
  std::vector<PlanformSection> sections;  ///< >= 1
  std::vector<EdgeSupport> supports;      ///< >= 1 (a free plate has 6 rigid modes)
  MembraneInterpolation membrane = MembraneInterpolation::quadratic;
  std::vector<StripTorsion> strip_torsion;  ///< at most one per triangle; none = Kirchhoff

  /// Throws InputError: "model.mesh" (empty, degenerate or clockwise triangle),
  /// "model.sections[i].layers[j].thickness" etc., "model.sections[i].regions"
  /// (a region in two sections), "model.mesh.triangle_region" (a region in none),
  /// "model.supports[i].tag" (no such edge tag), "model.supports",
  /// "model.strip_torsion[i]" (triangle out of range or twice, ratio outside (0, 1]).
  void validate() const;
};

/// A transverse point force at a mesh vertex.
struct PointForce {
  meshes::Point2 point;  ///< m; must coincide with a mesh vertex (else InputError)
  double force = 0.0;    ///< N along +z
};

/// One static load case (linear: loads superpose).
struct PlanformLoad {
  /// (region tag, q): uniform transverse load q in Pa along +z on that region's triangles.
  std::vector<std::pair<int, double>> region_pressure;
  std::vector<PointForce> point_forces;
  /// (layer name, V): voltage on every piezoelectric layer of that name.
  std::vector<std::pair<std::string, double>> layer_voltage;
};

/// Solution of one load case.
struct PlanformStaticSolution {
  Eigen::VectorXd dofs;            ///< free DOFs (PlanformPlate numbering)
  std::vector<double> w;           ///< per vertex, m (+z)
  std::vector<double> rotation_x;  ///< per vertex, theta_x = dw/dy, rad
  std::vector<double> rotation_y;  ///< per vertex, theta_y = -dw/dx, rad
  std::vector<double> u, v;        ///< per vertex, in-plane displacement at z = 0, m
};

/// Modes of K phi = omega^2 M phi, ascending.
struct PlanformModes {
  std::vector<double> frequency;       ///< Hz
  std::vector<double> omega_squared;   ///< (rad/s)^2
  Eigen::MatrixXd shapes;              ///< free-DOF vectors, mass normalised (phi^T M phi = 1)
  std::vector<std::vector<double>> w;  ///< vertex w of each mode (m per unit modal coordinate)
};

/// Unconstrained K and M of a model on all DOFs (supports ignored), for invariant
/// checks (a free plate has 3 membrane + 3 bending rigid modes). Full DOF numbering:
/// vertex i has w, theta_x, theta_y, u, v at 5 i + 0..4; with the quadratic membrane,
/// mid-side node m (meshes::make_quadratic numbering, m >= vertex_count) has u, v at
/// 5 V + 2 (m - V) + 0..1.
struct PlanformMatrices {
  Eigen::SparseMatrix<double> stiffness, mass;
};
PlanformMatrices assemble_planform_matrices(const PlanformPlateModel& model);

/// An axisymmetric laminate (laminate.hpp) as a planform model: concentric discs at
/// its region radii (meshes::mesh_concentric_discs; region k = annulus k), one
/// section per region holding the layers present there at their absolute z, and the
/// laminate's edge support on the outer circle (clamped or simply supported). Layer names are kept,
/// so a layer_voltage entry drives the same layers as laminate.hpp's voltage_load.
/// @throws InputError from laminate validation or the mesher
PlanformPlateModel concentric_laminate_model(const Laminate& laminate,
                                             const meshes::PlanformMeshOptions& mesh = {});

/// The plate model of one mesh and layer stack. Const member functions reuse the
/// CHOLMOD factor, whose workspace is shared: do not call them concurrently on one
/// object.
class PlanformPlate {
 public:
  /// Validates, assembles K and M, eliminates the supported DOFs, factorises K.
  /// @throws InputError (PlanformPlateModel::validate); SolverError if K is not SPD
  ///         (a mechanism: e.g. a region held by no support)
  explicit PlanformPlate(const PlanformPlateModel& model);
  ~PlanformPlate();
  PlanformPlate(PlanformPlate&&) noexcept;
  PlanformPlate& operator=(PlanformPlate&&) noexcept;
  PlanformPlate(const PlanformPlate&) = delete;
  PlanformPlate& operator=(const PlanformPlate&) = delete;

  const meshes::TriangleMesh& mesh() const;
  const PlanformPlateModel& model() const;
  int dof_count() const;                                 ///< free DOFs
  const Eigen::SparseMatrix<double>& stiffness() const;  ///< K on the free DOFs
  const Eigen::SparseMatrix<double>& mass() const;       ///< M on the free DOFs

  /// Consistent load vector (free DOFs; N, N m) of a load case.
  /// @throws InputError "load.region_pressure[i]" (unknown region), "load.point_forces[i].point"
  ///         (not a vertex), "load.layer_voltage[i]" (no piezo layer of that name)
  Eigen::VectorXd load_vector(const PlanformLoad& load) const;
  /// f = L p: consistent load of a P1 (vertex) transverse pressure field p (Pa, +z) on the
  /// triangles of `regions`; L is dof_count x vertex_count (fluid-structure coupling).
  Eigen::SparseMatrix<double> pressure_load_matrix(const std::vector<int>& regions) const;

  /// K x = f (reuses the factorisation). @throws SolverError if the solve is not finite.
  PlanformStaticSolution solve_static(const PlanformLoad& load) const;
  PlanformStaticSolution solve_static(const Eigen::VectorXd& load_vector) const;

  /// w at every vertex of a free-DOF vector (0 on supported vertices), m.
  std::vector<double> vertex_deflection(const Eigen::VectorXd& dofs) const;
  /// Work-conjugate mean deflection on `regions`: (int_regions w dA) / area, with the
  /// element's cubic w (so that p * area * mean is the work of a uniform p there), m.
  double mean_deflection(const Eigen::VectorXd& dofs, const std::vector<int>& regions) const;
  /// Share of phi^T M phi that is not the in-plane motion of the sections' mass
  /// centres (translation along z and rotation of the sections), in [0, 1].
  double out_of_plane_fraction(const Eigen::VectorXd& dofs) const;
  /// Area of the triangles of `regions`, m^2.
  double area(const std::vector<int>& regions) const;

  /// Lowest `count` modes above shift_hz: Spectra SymGEigsShiftSolver, shift-invert,
  /// CHOLMOD factors (the static factor for shift 0).
  /// @throws InputError "modes.count", "modes.shift_hz", "model.sections" (no mass);
  ///         SolverError if Spectra does not converge
  PlanformModes solve_modes(int count, double shift_hz = 0.0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace microcomp::fem
