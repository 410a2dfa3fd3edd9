// Discretised radial Reynolds (lubrication) equation for the valve gap with any
// gap profile h(r): a deflected or coned plate, a moving plate (squeeze film),
// an incompressible or isothermal compressible gas, with or without slip.
//
//   d/dr( rho r h^3 F / (12 mu) dp/dr ) = r d(rho h)/dt        (Reynolds, axisymmetric)
//
// F = 1 + 6 Kn is the first-order slip factor (Kn = lambda/h, lambda ~ 1/p).
// The squeeze term is rho dh/dt: the plate moves at a uniform rate and the
// pressure field is quasi-steady (its own time derivative is neglected, valid
// for a small squeeze number).
//
// Finite volumes on nodes r1 = r_0 < ... < r_N = r2 (uniform in r). Each cell
// carries the mass flux of a uniform gap h(r_mid) integrated exactly across the
// cell (logarithmic profile), so a uniform gap is solved exactly for any cell
// count and a varying gap converges at second order. Newton iterations on the
// tridiagonal system for the nonlinear (compressible/slip) forms.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "microcomp/cfd/radial_gap.hpp"

namespace microcomp::cfd {

enum class GasModel {
  incompressible,          ///< rho = gas.density everywhere
  isothermal_compressible  ///< rho = gas.density * p / gas.ambient_pressure
};

struct ReynoldsOptions {
  GasModel gas_model = GasModel::incompressible;
  bool slip = false;       ///< first-order slip, F = 1 + 6 lambda/h
  int cells = 200;         ///< radial cells (>= 1)
  double rel_tol = 1e-12;  ///< Newton: max |dp| / (p_in - p_out + p_out) below this
  int max_newton = 50;

  /// Throws InputError naming the field ("options.cells", ...).
  void validate() const;
};

struct RadialReynoldsProblem {
  double inner_radius = 0.0;                 ///< r1, m (> 0): where the gas enters the gap
  double outer_radius = 0.0;                 ///< r2, m (> r1)
  std::function<double(double)> gap_height;  ///< h(r), m (> 0 on [r1, r2])
  double inlet_pressure = 0.0;               ///< absolute, Pa, at r1 (and over the hole)
  double outlet_pressure = 0.0;              ///< absolute, Pa, at r2
  double gap_rate = 0.0;                     ///< dh/dt, m/s (> 0: the plate lifts)

  void validate() const;
};

struct RadialReynoldsSolution {
  bool converged = false;
  std::string message = "not solved";
  std::vector<double> radius;      ///< node radii r_i, m
  std::vector<double> pressure;    ///< absolute pressure at the nodes, Pa
  double inlet_mass_flow = 0.0;    ///< kg/s entering the gap at r1
  double outlet_mass_flow = 0.0;   ///< kg/s leaving at r2 (differs by the squeeze volume)
  double inlet_volume_flow = 0.0;  ///< m^3/s: inlet_mass_flow / gas.density (ambient density)
  /// N, along the plate normal, gauge to the outlet: the hole (p_in over 0..r1)
  /// plus the gap, integral of 2 pi r (p - p_out) dr (Eq. 3-19 generalised).
  double load = 0.0;
  int newton_iterations = 0;
  double newton_update = 0.0;  ///< last relative Newton update
};

/// Solves the radial Reynolds equation. Throws InputError for bad input and
/// SolverError if Newton does not converge (with the iteration and update).
RadialReynoldsSolution solve_radial_reynolds(const RadialReynoldsProblem& problem,
                                             const physics::Gas& gas,
                                             const ReynoldsOptions& options = {});

}  // namespace microcomp::cfd
