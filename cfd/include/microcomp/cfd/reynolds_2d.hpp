// Two-dimensional Reynolds (lubrication) equation on a triangle mesh of the
// valve-plate planform, for any gap field h(x, y) (tilted or deflected plate)
// and a moving plate (squeeze film); incompressible or isothermal compressible
// gas, with or without first-order slip (the options of radial_reynolds.hpp).
//
//   div( rho h^3 F / (12 mu) grad p ) = rho dh/dt     (Reynolds, x-y plane)
//
//   incompressible:           rho = gas.density,                  F = 1 + 6 lambda_amb / h
//   isothermal compressible:  rho = gas.density p / p_amb (p abs), F = 1 + 6 lambda / h,
//                             lambda = lambda_amb p_amb / p
//   (F = 1 without slip; lambda_amb = gas.mean_free_path, p_amb = gas.ambient_pressure).
// As in the radial solver the squeeze term is quasi-steady (d rho/dt neglected).
//
// Weak form with linear (P1) triangles, v vanishing on pressure boundaries:
//   integral of c(p) grad p . grad v dA  =  - integral of rho(p) dh/dt v dA,
//   c = rho h^3 F / (12 mu)
// (coefficients evaluated at 3 Gauss points per triangle, p interpolated there).
// The incompressible form is linear (one SPD solve, sparse LDLT); the
// compressible form is solved by Newton (sparse LU on the exact Jacobian),
// started from the incompressible pressure field.
// Boundary edges with a prescribed pressure are Dirichlet; every other
// boundary edge is closed (no flux, the natural condition).
//
// Outputs: pressure at the vertices; the flow through each pressure boundary
// from the discrete residual at its vertices (the weak form tested with the
// P1 function equal to 1 on that boundary and 0 at every other vertex). This
// flux is conservative and variationally consistent: its error is of the
// order of the energy error squared, O(h^2) for P1 (it equals the discrete
// dissipation for a two-boundary incompressible problem, bounded below by the
// exact one). On a polygonal mesh of a curved domain the flux converges to the
// flux of the polygonal domain; the polygon itself differs from the curve by
// O(h^2) as well, with the opposite sign for inscribed polygons, so comparing
// with the curved domain's closed form mixes two partly cancelling errors (an
// observed order below 2 on unstructured meshes). The load W = integral of p dA
// (p gauge), its centre and its moments about the origin.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/radial_reynolds.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace microcomp::cfd {

struct PressureBoundary {
  int tag = 0;            ///< mesh edge tag
  double pressure = 0.0;  ///< Pa, gauge (relative to the ambient)
};

struct PlanformReynoldsProblem {
  meshes::TriangleMesh mesh;                             ///< planform, x-y in m
  std::function<double(double x, double y)> gap_height;  ///< h, m (> 0 everywhere)
  std::function<double(double x, double y)> gap_rate;    ///< dh/dt, m/s; empty = 0
  /// The gap as P1 vertex values (h_i at mesh.vertices[i], m; interpolated linearly
  /// inside each triangle). When not empty it replaces gap_height (size = vertex count).
  std::vector<double> gap_height_at_vertices;
  /// dh/dt as P1 vertex values, m/s; when not empty it replaces gap_rate.
  std::vector<double> gap_rate_at_vertices;
  std::vector<PressureBoundary> pressure_boundaries;  ///< at least one

  /// Throws InputError ("reynolds2d.mesh", "reynolds2d.gap_height",
  /// "reynolds2d.gap_rate", "reynolds2d.pressure_boundaries").
  void validate() const;
};

/// Gas model of the 2-D solver (the radial solver's cfd::GasModel and slip flag).
struct PlanformReynoldsOptions {
  GasModel gas_model = GasModel::incompressible;
  bool slip = false;       ///< first-order slip, F = 1 + 6 lambda/h
  double rel_tol = 1e-10;  ///< Newton: stop when max |dp| / max p (absolute) is below this
  int max_newton = 50;     ///< Newton iterations (>= 1) before SolverError

  /// Throws InputError ("reynolds2d.options.rel_tol", "reynolds2d.options.max_newton").
  void validate() const;
};

struct PlanformReynoldsSolution {
  bool converged = false;
  std::string message = "not solved";
  std::vector<double> pressure;  ///< Pa (gauge, p_abs - gas.ambient_pressure) at every vertex
  /// m^3/s into the film through each entry of problem.pressure_boundaries (same order);
  /// negative where the gas leaves. Compressible: boundary_mass_inflow / gas.density
  /// (volume at the ambient density).
  std::vector<double> boundary_inflow;
  /// kg/s into the film through each pressure boundary (rho as of the gas model).
  std::vector<double> boundary_mass_inflow;
  int newton_iterations = 0;   ///< 0 for the linear (incompressible) form
  double newton_update = 0.0;  ///< last relative Newton update, max |dp| / max p_abs
  double load = 0.0;           ///< N, integral of p dA over the mesh (the film only)
  double center_x = 0.0;       ///< m, centre of pressure: integral of x p dA / load
  double center_y = 0.0;       ///< m
  double moment_x = 0.0;       ///< N m about the x axis: integral of y p dA
  double moment_y = 0.0;       ///< N m about the y axis: - integral of x p dA
};

/// Assembles and solves the Reynolds equation. Pressures in problem are gauge
/// (Pa, relative to gas.ambient_pressure); the compressible form needs
/// p_abs = gauge + p_amb > 0 everywhere.
/// Throws InputError for bad input, SolverError if a factorisation fails or
/// Newton does not converge in options.max_newton iterations (message names
/// the iteration and the last relative update).
PlanformReynoldsSolution solve_planform_reynolds(const PlanformReynoldsProblem& problem,
                                                 const physics::Gas& gas,
                                                 const PlanformReynoldsOptions& options = {});

/// The incompressible Reynolds operator of one mesh, set up once for many gaps and
/// right-hand sides (fluid-structure iterations, time steps). For a given gap h the
/// incompressible film is linear in the boundary pressures and in dh/dt:
///   K(h) p = - rho M dh/dt   on the free vertices,   K_ij = int c grad N_i . grad N_j dA,
///   c = rho h^3 F / (12 mu),  M_ij = int N_i N_j dA   (the weak form above, P1, 3 Gauss points),
/// so one factorisation of K(h) serves every boundary-pressure and gap-rate load.
/// Geometry, the sparsity pattern and the symbolic (fill-reducing) analysis are done
/// once in the constructor; set_gap assembles K(h) and refactorises it numerically.
/// The results equal solve_planform_reynolds with the incompressible model and the
/// same vertex gap values (same quadrature, same flux and load definitions).
class PlanformReynoldsOperator {
 public:
  /// @param mesh            planform, x-y in m
  /// @param pressure_tags   edge tags of the pressure (Dirichlet) boundaries, at least one;
  ///                        the order of the boundary pressures passed to solve()
  /// @param gas             viscosity and density (incompressible: rho = gas.density)
  /// @param slip            first-order slip, F = 1 + 6 lambda_amb / h
  /// Throws InputError ("reynolds2d.mesh", "reynolds2d.pressure_boundaries").
  PlanformReynoldsOperator(const meshes::TriangleMesh& mesh, std::vector<int> pressure_tags,
                           const physics::Gas& gas, bool slip = false);
  ~PlanformReynoldsOperator();
  PlanformReynoldsOperator(PlanformReynoldsOperator&&) noexcept;
  PlanformReynoldsOperator& operator=(PlanformReynoldsOperator&&) noexcept;

  int vertex_count() const;
  /// int N_i dA for every vertex, m^2 (sums to the mesh area; the film load of a
  /// P1 pressure is sum_i area_i p_i exactly).
  const std::vector<double>& vertex_areas() const;
  /// int N_i v dA for the P1 field with vertex values v (the consistent mass matrix
  /// times v), m^2 times the unit of v.
  std::vector<double> mass_times(const std::vector<double>& vertex_values) const;

  /// Assembles K(h) for the gap h_i at each vertex (m, > 0; size = vertex count) and
  /// factorises it. Throws InputError ("reynolds2d.gap_height") for a non-positive or
  /// non-finite gap (naming the vertex), SolverError if the factorisation fails.
  void set_gap(const std::vector<double>& gap_at_vertices);
  /// The gap set last (empty before the first set_gap).
  const std::vector<double>& gap() const;

  /// Solves for the pressure at the gap of the last set_gap.
  /// @param boundary_pressures   Pa gauge, one per pressure tag (constructor order)
  /// @param gap_rate_at_vertices dh/dt at the vertices, m/s; empty = 0 (no squeeze)
  /// Returns pressure, boundary_inflow (m^3/s in through each pressure boundary),
  /// boundary_mass_inflow (kg/s), load and its centre and moments, as
  /// solve_planform_reynolds. Throws InputError for wrong sizes, SolverError if
  /// set_gap was not called.
  PlanformReynoldsSolution solve(const std::vector<double>& boundary_pressures,
                                 const std::vector<double>& gap_rate_at_vertices = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace microcomp::cfd
