// The valve-gap flow as a table Q(h, dp), interpolated: the lumped valve's
// flow law where one quadratic loss law (Eq. 3-14 with constant xi1, xi2) does
// not describe the whole operating range. The table is what the Navier-Stokes
// reference computes (`microcomp loss-factors`: valve_pressure_flow_navier_stokes.csv),
// for one gas (density, viscosity).
//
// Interpolation, in three steps:
//   gas      Incompressible Navier-Stokes for one geometry has one parameter:
//            with U = mu/(rho L) and P = mu^2/(rho L^2) the equations lose rho
//            and mu, so Q(dp; rho, mu) = (mu rho_t)/(rho mu_t) Q_t(dp rho mu_t^2 /
//            (rho_t mu^2)) exactly (Reynolds similarity; rho_t, mu_t the table's gas).
//            The viscous limit Q = dp/a(mu) and the inertial one Q = sqrt(dp/b(rho))
//            both follow.
//   drop     Along one gap height the resistance R = dp/Q is taken linear in Q
//            between neighbouring points, R = alpha + beta Q: the quadratic loss
//            law dp = alpha Q + beta Q^2 (Eq. 3-14's form) through the two points,
//            solved for Q (physics::quadratic_loss_flow). A table of one quadratic
//            law is reproduced exactly. Below the first and above the last drop
//            the end segment's law continues (its alpha is the viscous resistance
//            the points extrapolate to at dp -> 0).
//   gap      Between neighbouring heights the scaled resistance f = R h^3 =
//            dp h^3 / Q is interpolated linearly in h at fixed Q, i.e. at fixed
//            gap and hole Reynolds numbers (both go as Q alone). With constant
//            loss factors Eq. 3-14 reads f = xi1 A + xi2 B Q h (A, B of the
//            geometry and gas), linear in h: a table of one (xi1, xi2) is
//            reproduced at every height, the viscous h^3 law included. Outside
//            the heights the end height's loss factors are held, f(h, Q) =
//            f_e(Q h / h_e), as the loss_table model holds its end values.
#pragma once

#include <string>
#include <vector>

namespace microcomp::lumped {

/// The volume flows of one gap height over increasing pressure drops.
struct FlowTableRow {
  double gap = 0.0;                   // m, h
  std::vector<double> pressure_drop;  // Pa, > 0 and increasing
  std::vector<double> volume_flow;    // m^3/s, > 0 and increasing with the drop
};

struct FlowTable {
  std::vector<FlowTableRow> rows;  // gaps increasing, at least 2, each with >= 2 points
  double density = 0.0;            // kg/m^3, rho_t: the gas the table was computed for
  double viscosity = 0.0;          // Pa s, mu_t

  /// Throws InputError naming field + ".rows[i]..." for the first value out of
  /// range, including a segment whose quadratic law is not monotonic (the
  /// interpolated flow would jump).
  void validate(const std::string& field = "flow_table") const;

  /// Q (m^3/s) through gap h >= 0 at drop dp >= 0 for a gas of density rho and
  /// viscosity mu (see the header comment); 0 at h = 0 or dp = 0.
  double volume_flow(double gap, double pressure_drop, double density, double viscosity) const;
};

}  // namespace microcomp::lumped
