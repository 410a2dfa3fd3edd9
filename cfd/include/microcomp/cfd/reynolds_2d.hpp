// Two-dimensional Reynolds (lubrication) equation on a triangle mesh of the
// valve-plate planform, for any gap field h(x, y) (tilted or deflected plate)
// and a moving plate (squeeze film). Incompressible gas.
//
//   div( h^3 / (12 mu) grad p ) = dh/dt          (Reynolds, x-y plane)
//
// Weak form with linear (P1) triangles, v vanishing on pressure boundaries:
//   integral of h^3/(12 mu) grad p . grad v dA  =  - integral of dh/dt v dA
// (stiffness with h^3 evaluated at 3 Gauss points per triangle; squeeze load).
// Boundary edges with a prescribed pressure are Dirichlet; every other
// boundary edge is closed (no flux, the natural condition).
//
// Outputs: pressure at the vertices; the volume flow through each pressure
// boundary from the consistent nodal reactions (flux-conservative, converges
// faster than differentiating p); the load W = integral of p dA (gauge), its
// centre and its moments about the origin.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "microcomp/cfd/radial_gap.hpp"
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
  std::vector<PressureBoundary> pressure_boundaries;     ///< at least one

  /// Throws InputError ("reynolds2d.mesh", "reynolds2d.gap_height",
  /// "reynolds2d.pressure_boundaries").
  void validate() const;
};

struct PlanformReynoldsSolution {
  bool converged = false;
  std::string message = "not solved";
  std::vector<double> pressure;  ///< Pa (gauge) at every vertex
  /// m^3/s into the film through each entry of problem.pressure_boundaries (same order);
  /// negative where the gas leaves.
  std::vector<double> boundary_inflow;
  double load = 0.0;      ///< N, integral of p dA over the mesh (the film only)
  double center_x = 0.0;  ///< m, centre of pressure: integral of x p dA / load
  double center_y = 0.0;  ///< m
  double moment_x = 0.0;  ///< N m about the x axis: integral of y p dA
  double moment_y = 0.0;  ///< N m about the y axis: - integral of x p dA
};

/// Assembles and solves the SPD system (sparse LDLT).
/// Throws InputError for bad input, SolverError if the factorisation fails.
PlanformReynoldsSolution solve_planform_reynolds(const PlanformReynoldsProblem& problem,
                                                 const GasProperties& gas);

}  // namespace microcomp::cfd
