// Three-dimensional linear elasticity of a flat part: a planform triangle mesh
// extruded through the thickness. It is the reference the plate models of the
// valve (valve_plate.hpp) are judged against, because it assumes nothing about
// the ratio of width to thickness: an arm narrower than it is thick twists,
// shears and warps as 3-D elasticity says, where a Kirchhoff plate gives a strip
// the torsion constant w t^3 / 3 whatever its width.
//
// Field equations (isotropic, small strain):
//   eps = (grad u + grad u^T) / 2,  sigma = lambda tr(eps) I + 2 mu eps,
//   lambda = E nu / ((1 + nu)(1 - 2 nu)),  mu = G = E / (2 (1 + nu)).
// Galerkin with u = sum_a N_a u_a:
//   K_(ai)(bj) = int [lambda N_a,i N_b,j + mu (delta_ij grad N_a . grad N_b + N_a,j N_b,i)] dV
//   M_(ai)(bj) = delta_ij int rho N_a N_b dV
//   f_(ai)     = int_face N_a t_i dA       (traction t on a face)
//
// Element: the 18-node Lagrange wedge, the product of the 6-node (P2) triangle
// of the planform and the 3-node line through one layer, N = T_a(L) Q_j(zeta)
// with Q = (zeta (zeta - 1) / 2, 1 - zeta^2, zeta (zeta + 1) / 2). The planform
// triangles are straight-sided and the layers flat, so the Jacobian is constant
// per element; the integrands of K and M are polynomials of degree 4 in the
// triangle and 4 in zeta, integrated exactly by the 7-point degree-5 triangle
// rule times 3-point Gauss. Quadratic elements do not shear-lock in bending (a
// layer holds the linear bending stress exactly) and represent the bilinear
// warping of a twisted strip; several layers resolve the parabolic transverse
// shear and the edge boundary layers of torsion.
//
// Node numbering: node (level l, planform P2 node i) is l * P + i, levels
// 0 (bottom face, z = 0) to 2 * layers (top face, z = t), P planform nodes;
// DOFs 3 n + (0, 1, 2) = (u_x, u_y, u_z). Supports act on the side faces above
// tagged planform edges (every node of those faces, every level). K on the free
// DOFs is factorised once by CHOLMOD; modes by Spectra shift-invert on it.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "microcomp/fem/laminate.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace microcomp::fem {

/// An isotropic elastic solid (SI).
struct SolidMaterial {
  double youngs_modulus = 0.0;  ///< E, Pa (> 0)
  double poisson_ratio = 0.0;   ///< nu, -1 < nu < 0.5
  double density = 0.0;         ///< rho, kg/m^3 (> 0 for modes)
};

/// Prescribed displacement components on the side faces above the planform
/// edges of one tag; a component without a value is free.
struct SolidFaceSupport {
  int edge_tag = 0;
  std::array<std::optional<double>, 3> displacement;  ///< m (u_x, u_y, u_z)

  /// Every component held at zero (a clamped face).
  static SolidFaceSupport clamped(int edge_tag);
};

struct ExtrudedSolidModel {
  meshes::TriangleMesh planform;  ///< m; counter-clockwise triangles
  double thickness = 0.0;         ///< m (> 0)
  int layers = 2;                 ///< quadratic element layers through the thickness (>= 1)
  SolidMaterial material;
  std::vector<SolidFaceSupport> supports;  ///< >= 1; a free solid has 6 rigid modes

  /// Throws InputError: "solid.thickness", "solid.layers", "solid.material.*",
  /// "solid.planform" (no triangle, a clockwise or degenerate one),
  /// "solid.supports" (none), "solid.supports[i].edge_tag" (no such edge).
  void validate() const;
};

/// A static solution on every node (supported ones at their prescribed values).
struct SolidStaticSolution {
  Eigen::VectorXd dofs;   ///< free DOFs
  Eigen::MatrixX3d node;  ///< row l * P + i: (u_x, u_y, u_z) of node (level l, planform node i), m
};

/// Modes of K phi = omega^2 M phi, ascending, mass normalised (phi^T M phi = 1).
struct SolidModes {
  std::vector<double> frequency;      ///< Hz
  std::vector<double> omega_squared;  ///< (rad/s)^2
  Eigen::MatrixXd shapes;             ///< free-DOF vectors, one column per mode
};

/// A position-dependent traction (Pa) on a face: t(x, y, z).
using Traction = std::function<Eigen::Vector3d(const Eigen::Vector3d& position)>;

class ExtrudedSolid {
 public:
  /// Validates, assembles K and M, factorises K on the free DOFs.
  /// @throws InputError (ExtrudedSolidModel::validate); SolverError if K is not
  ///         positive definite on the free DOFs (a part held by no support)
  explicit ExtrudedSolid(const ExtrudedSolidModel& model);
  ~ExtrudedSolid();
  ExtrudedSolid(ExtrudedSolid&&) noexcept;
  ExtrudedSolid& operator=(ExtrudedSolid&&) noexcept;
  ExtrudedSolid(const ExtrudedSolid&) = delete;
  ExtrudedSolid& operator=(const ExtrudedSolid&) = delete;

  const ExtrudedSolidModel& model() const;
  const meshes::QuadraticTriangleMesh& planform() const;  ///< the P2 planform nodes
  int levels() const;                                     ///< 2 * layers + 1 node levels
  int dof_count() const;                                  ///< free DOFs
  Eigen::Vector3d node_position(int level, int planform_node) const;  ///< m

  /// Consistent load (free DOFs, N) of a traction on the bottom or top face of the
  /// triangles of `regions`. @throws InputError "load.regions" (a region with no triangle)
  Eigen::VectorXd face_load(const std::vector<int>& regions, Face face,
                            const Traction& traction) const;
  /// f = L p: consistent load of a P1 pressure field p (Pa on the planform vertices,
  /// acting along +z) on one face of the triangles of `regions`; L is dof_count x
  /// vertex count (fluid-structure coupling).
  /// @throws InputError "load.regions" (a region with no triangle)
  Eigen::SparseMatrix<double> pressure_load_matrix(const std::vector<int>& regions,
                                                   Face face) const;
  /// Consistent load of a traction on the side faces above the planform edges of a tag.
  /// @throws InputError "load.edge_tag" (no such edge)
  Eigen::VectorXd side_load(int edge_tag, const Traction& traction) const;

  /// K x = f on the free DOFs, with the supports' prescribed displacements.
  /// @throws SolverError if the solution is not finite
  SolidStaticSolution solve_static(const Eigen::VectorXd& load) const;
  /// u_z of every planform vertex (the linear mesh's vertices) at one level, m.
  std::vector<double> vertex_w(const SolidStaticSolution& x, int level) const;
  /// (int_face u_z dA) / area over the triangles of `regions` on one face, m: the
  /// work-conjugate mean deflection of a uniform pressure there.
  double mean_face_deflection(const SolidStaticSolution& x, const std::vector<int>& regions,
                              Face face) const;
  /// Planform area of the triangles of `regions`, m^2.
  double area(const std::vector<int>& regions) const;

  /// A free-DOF vector (a mode) on every node, supports at zero.
  SolidStaticSolution expand(const Eigen::VectorXd& dofs) const;
  /// Share of phi^T M phi in the out-of-plane component u_z, in [0, 1].
  double out_of_plane_fraction(const Eigen::VectorXd& dofs) const;

  /// Lowest `count` modes (Spectra shift-invert at 0, the static factor).
  /// @throws InputError "modes.count"; SolverError if Spectra does not converge
  SolidModes solve_modes(int count) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace microcomp::fem
