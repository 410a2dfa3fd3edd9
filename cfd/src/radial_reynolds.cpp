#include "microcomp/cfd/radial_reynolds.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"

namespace microcomp::cfd {
namespace {

constexpr double kPi = std::numbers::pi;

/// Mass flux through one cell and its derivatives with respect to the pressure
/// at the cell's inner (a) and outer (b) node.
struct CellFlux {
  double mass_flow, d_inner, d_outer;
};

struct Cell {
  double conductance;  // pi h^3 / (6 mu ln(r_b/r_a)), m^3/(Pa s)
  double slip_term;    // compressible: 6 lambda_amb p_amb / h (Pa); incompressible: 6 lambda/h (-)
};

CellFlux cell_flux(const Cell& c, double pa, double pb, const physics::Gas& gas,
                   const ReynoldsOptions& o) {
  if (o.gas_model == GasModel::incompressible) {
    // m = rho C (1 + 6 Kn) (pa - pb): exact for a uniform gap across the cell.
    const double g = gas.density * c.conductance * (1.0 + c.slip_term);
    return {g * (pa - pb), g, -g};
  }
  // m = (rho_amb/p_amb) C [ (pa^2 - pb^2)/2 + s (pa - pb) ]: p^2 form, exact per cell.
  const double k = gas.density / gas.ambient_pressure * c.conductance;
  return {k * (0.5 * (pa * pa - pb * pb) + c.slip_term * (pa - pb)), k * (pa + c.slip_term),
          -k * (pb + c.slip_term)};
}

double density(double p, const physics::Gas& gas, const ReynoldsOptions& o) {
  return o.gas_model == GasModel::incompressible ? gas.density
                                                 : gas.density * p / gas.ambient_pressure;
}

double density_slope(const physics::Gas& gas, const ReynoldsOptions& o) {
  return o.gas_model == GasModel::incompressible ? 0.0 : gas.density / gas.ambient_pressure;
}

/// Solves a tridiagonal system in place (Thomas algorithm; the Reynolds
/// Jacobian is diagonally dominant, so no pivoting is needed).
void solve_tridiagonal(std::vector<double> lower, std::vector<double> diag,
                       std::vector<double> upper, std::vector<double>& rhs) {
  const std::size_t n = diag.size();
  for (std::size_t i = 1; i < n; ++i) {
    const double w = lower[i] / diag[i - 1];
    diag[i] -= w * upper[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  rhs[n - 1] /= diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) rhs[i] = (rhs[i] - upper[i] * rhs[i + 1]) / diag[i];
}

}  // namespace

void ReynoldsOptions::validate() const {
  MICROCOMP_REQUIRE(cells >= 1, "options.cells", "must be >= 1, got " + std::to_string(cells));
  MICROCOMP_REQUIRE(rel_tol > 0.0, "options.rel_tol", "must be > 0");
  MICROCOMP_REQUIRE(max_newton >= 1, "options.max_newton", "must be >= 1");
}

void RadialReynoldsProblem::validate() const {
  MICROCOMP_REQUIRE(std::isfinite(inner_radius) && inner_radius > 0.0, "problem.inner_radius",
                    "must be > 0 m, got " + format_number(inner_radius));
  MICROCOMP_REQUIRE(std::isfinite(outer_radius) && outer_radius > inner_radius,
                    "problem.outer_radius",
                    "must be larger than inner_radius (" + format_number(inner_radius) +
                        " m), got " + format_number(outer_radius));
  MICROCOMP_REQUIRE(static_cast<bool>(gap_height), "problem.gap_height",
                    "no gap profile h(r) given");
  MICROCOMP_REQUIRE(inlet_pressure > 0.0, "problem.inlet_pressure",
                    "absolute pressure must be > 0 Pa, got " + format_number(inlet_pressure));
  MICROCOMP_REQUIRE(outlet_pressure > 0.0, "problem.outlet_pressure",
                    "absolute pressure must be > 0 Pa, got " + format_number(outlet_pressure));
  MICROCOMP_REQUIRE(std::isfinite(gap_rate), "problem.gap_rate", "must be finite");
}

RadialReynoldsSolution solve_radial_reynolds(const RadialReynoldsProblem& problem,
                                             const physics::Gas& gas,
                                             const ReynoldsOptions& options) {
  problem.validate();
  gas.validate();
  options.validate();
  const int n = options.cells;
  const double r1 = problem.inner_radius, r2 = problem.outer_radius;

  RadialReynoldsSolution s;
  s.radius.resize(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) s.radius[i] = r1 + (r2 - r1) * i / n;

  std::vector<Cell> cells(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double ra = s.radius[i], rb = s.radius[i + 1];
    const double rm = 0.5 * (ra + rb);
    const double h = problem.gap_height(rm);
    if (!(std::isfinite(h) && h > 0.0))
      throw InputError("problem.gap_height", "h(" + format_number(rm) +
                                                 " m) = " + format_number(h) +
                                                 " m; the gap must be > 0 on [r1, r2]");
    const double slip = !options.slip ? 0.0
                        : options.gas_model == GasModel::incompressible
                            ? 6.0 * gas.mean_free_path / h
                            : 6.0 * gas.mean_free_path * gas.ambient_pressure / h;
    cells[i] = {1.0 / physics::viscous_coefficient({ra, rb}, gas.viscosity, h), slip};  // Eq. 3-21
  }
  // Plan area of each node's control volume (between cell midpoints), for the squeeze term.
  std::vector<double> area(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const double lo = i == 0 ? s.radius[0] : 0.5 * (s.radius[i - 1] + s.radius[i]);
    const double hi = i == n ? s.radius[n] : 0.5 * (s.radius[i] + s.radius[i + 1]);
    area[i] = kPi * (hi * hi - lo * lo);
  }

  // Start from the uniform-gap incompressible profile, linear in ln r.
  std::vector<double>& p = s.pressure;
  p.resize(static_cast<std::size_t>(n) + 1);
  const double p_in = problem.inlet_pressure, p_out = problem.outlet_pressure;
  for (int i = 0; i <= n; ++i)
    p[i] = p_in + (p_out - p_in) * std::log(s.radius[i] / r1) / std::log(r2 / r1);

  const double scale = std::max(p_in, p_out);
  const double hdot = problem.gap_rate;
  const double drho = density_slope(gas, options);
  for (int it = 1; it <= options.max_newton; ++it) {
    s.newton_iterations = it;
    if (n == 1) {  // no interior node: the pressures are the boundary values
      s.newton_update = 0.0;
      break;
    }
    const std::size_t m = static_cast<std::size_t>(n) - 1;
    std::vector<double> lower(m, 0.0), diag(m, 0.0), upper(m, 0.0), rhs(m, 0.0);
    for (int i = 1; i < n; ++i) {
      // R_i = m_(i-1) - m_i - rho(p_i) dh/dt A_i   (mass balance of node i's volume)
      const CellFlux in = cell_flux(cells[i - 1], p[i - 1], p[i], gas, options);
      const CellFlux out = cell_flux(cells[i], p[i], p[i + 1], gas, options);
      const std::size_t k = static_cast<std::size_t>(i) - 1;
      rhs[k] = -(in.mass_flow - out.mass_flow - density(p[i], gas, options) * hdot * area[i]);
      diag[k] = in.d_outer - out.d_inner - drho * hdot * area[i];
      if (i > 1) lower[k] = in.d_inner;
      if (i < n - 1) upper[k] = -out.d_outer;
    }
    solve_tridiagonal(lower, diag, upper, rhs);
    double update = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      p[k + 1] += rhs[k];
      update = std::max(update, std::abs(rhs[k]) / scale);
    }
    s.newton_update = update;
    for (double v : p)
      if (!(std::isfinite(v) && v > 0.0))
        throw SolverError("radial Reynolds Newton iteration",
                          "iteration " + std::to_string(it) +
                              ": a nodal pressure became non-positive or non-finite (" +
                              format_number(v) + " Pa)");
    if (update < options.rel_tol) break;
    if (it == options.max_newton)
      throw SolverError("radial Reynolds Newton iteration",
                        "no convergence after " + std::to_string(it) +
                            " iterations, last relative update " + format_number(update));
  }

  s.inlet_mass_flow = cell_flux(cells.front(), p[0], p[1], gas, options).mass_flow +
                      density(p[0], gas, options) * hdot * area[0];
  s.outlet_mass_flow = cell_flux(cells.back(), p[n - 1], p[n], gas, options).mass_flow -
                       density(p[n], gas, options) * hdot * area[n];
  s.inlet_volume_flow = s.inlet_mass_flow / gas.density;

  // Load: the hole at p_in, then each cell with p logarithmic in r (exact for a
  // uniform incompressible gap): int_a^b r ln(r/a) dr = b^2 ln(b/a)/2 - (b^2 - a^2)/4.
  double load = kPi * r1 * r1 * (p_in - p_out);
  for (int i = 0; i < n; ++i) {
    const double a = s.radius[i], b = s.radius[i + 1], l = std::log(b / a);
    load += 2.0 * kPi *
            ((p[i] - p_out) * 0.5 * (b * b - a * a) +
             (p[i + 1] - p[i]) / l * (0.5 * b * b * l - 0.25 * (b * b - a * a)));
  }
  s.load = load;
  s.converged = true;
  s.message = "converged";
  return s;
}

}  // namespace microcomp::cfd
