// Fluid-structure coupling of the valve plate and the gas film under it
// (Section 3.2, Eq. 3-19 to 3-27 and 3-33).
//
// The valve: a plate disc (radius r2) over a seat with a hole (radius r1). Gas at the
// inlet pressure p_in (gauge) fills the hole and pushes on the plate over the hole
// area; it flows radially through the film under the plate over the seat land
// r1 < r < r2 and leaves at r2 at the ambient pressure (gauge 0). The film is the
// incompressible Reynolds equation on a P1 triangle mesh of the land
// (reynolds_2d.hpp):
//   div( rho h^3 / (12 mu) grad p ) = rho dh/dt,   h = h0 + w(x, y),
// with w the plate deflection (+ = opening), p = p_in on the inner (hole) boundary
// and p = 0 on the outer rim.
//
// cfd/ does not know the plate's structural model. The caller passes it as plain
// data, at the film vertices (the pipeline fills it from fem/'s planform plate FE):
//  - quasi-steady: a callback w = deflection(p_film, p_in) (solve K w = f(p));
//  - transient: a mass-normalised modal basis (ModalBasis).
// Vectors over modes x film vertices are row-major (index k * vertex_count + i).
// SI units throughout: m, Pa, s, kg.
//
// Two rigid-plate references this module is tested against:
//  - Rigid plate on a spring k (corrected Eq. 3-26, 3-27, xi = 1): the load on the
//    plate W = pi p_in (r2^2 - r1^2) / (2 ln(r2/r1)) (film + hole, Eq. 3-19) does not
//    depend on a uniform h for an incompressible film at fixed boundary pressures (the
//    profile stays logarithmic; a non-uniform gap does change W), so the
//    opening is h2 = W / k, the gap h0 + h2 and Q2 = pi (h0 + h2)^3 p_in / (6 mu ln(r2/r1)).
//  - Squeeze-film damping of a rigid plate moving at dh/dt = v (film force F = -c v):
//    disc of radius R (no hole, p = 0 at r = R):  c = 3 pi mu R^4 / (2 h^3);
//    annulus with p fixed at r1 and r2:
//      c = (3 pi mu / (2 h^3)) [r2^4 - r1^4 - (r2^2 - r1^2)^2 / ln(r2/r1)].
//    Derivation: (1/r)(r p')' = 12 mu v / h^3 gives p = (3 mu v / h^3) r^2 + A ln r + B;
//    p(r1) = p(r2) = 0 gives A = -(3 mu v / h^3)(r2^2 - r1^2) / ln(r2/r1); integrating
//    2 pi r p from r1 to r2 (the ln terms give (r2^2 - r1^2)^2 / (2 ln(r2/r1)) after
//    using the boundary conditions) gives F = -(3 pi mu v / (2 h^3)) [ ... ] above.
//    The hole adds nothing: its pressure is p_in, fixed.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace microcomp::cfd {

/// The film under the valve plate.
struct ValveFilm {
  meshes::TriangleMesh mesh;     ///< planform of the film (the seat land), x-y in m
  std::optional<int> inlet_tag;  ///< edge tag of the hole boundary (p = p_in); none = no inlet
  int outlet_tag = 2;            ///< edge tag of the rim (p = 0 gauge)
  double hole_area = 0.0;        ///< m^2, plate area loaded by p_in (pi r1^2); 0 without inlet
  double initial_gap = 0.0;      ///< h0, m (> 0): gap of the undeflected plate

  /// Throws InputError ("valve_film.mesh", "valve_film.inlet_tag", "valve_film.outlet_tag",
  /// "valve_film.hole_area", "valve_film.initial_gap").
  void validate() const;
};

/// Film of a circular valve: the annulus r1 < r < r2 (inner tag 1, outer tag 2),
/// outer_segments chords on the outer circle, proportionally fewer on the inner one,
/// mesh size 2 pi r2 / outer_segments; hole_area = pi r1^2.
/// Throws InputError ("valve_film.radii", "valve_film.outer_segments", ...).
ValveFilm annular_valve_film(double inner_radius, double outer_radius, double initial_gap,
                             int outer_segments);

/// Film of a disc of radius R without a hole (rim tag 2, no inlet), for squeeze-film
/// checks; outer_segments chords on the rim, mesh size 2 pi R / outer_segments.
ValveFilm disc_film(double radius, double initial_gap, int outer_segments);

/// int N_i dA of every film vertex, m^2: the consistent P1 film load of a unit
/// pressure at vertex i on a uniform (piston) deflection.
std::vector<double> film_vertex_areas(const ValveFilm& film);

// ---------------------------------------------------------------------------
// Quasi-steady coupling
// ---------------------------------------------------------------------------

/// The caller's plate: deflection w (m, + = opening) at every film vertex for the film
/// pressure at every film vertex (Pa gauge, P1 nodal values) and the inlet pressure
/// p_in (Pa gauge, acting on the plate over the hole). May throw SolverError.
using StaticDeflection = std::function<std::vector<double>(const std::vector<double>& film_pressure,
                                                           double inlet_pressure)>;

/// A rigid plate on a spring k (N/m): w = W / k at every vertex, W = film load
/// (consistent P1, sum_i area_i p_i) + p_in * film.hole_area.
StaticDeflection rigid_plate_deflection(const ValveFilm& film, double stiffness);

struct ValveCouplingOptions {
  int max_iterations = 50;  ///< coupling iterations per inlet pressure (>= 1)
  /// Converged when |G(w) - w|_2 / |G(w)|_2 and the relative change of the load W
  /// between iterations are both below rel_tol (G = deflection of the film pressure at w).
  double rel_tol = 1e-8;
  /// Relaxation of the first update w <- w + omega (G(w) - w), in (0, 2); Aitken
  /// (Irons-Tuck) updates omega from then on if aitken, else it stays fixed.
  double relaxation = 0.5;
  bool aitken = true;
  /// Weights at the film vertices of the plate mean ("lift"); normalised internally.
  /// Empty = the film-area mean (vertex areas): equal to the plate mean for a rigid
  /// plate, the land mean otherwise. The pipeline passes the plate FE's weights.
  std::vector<double> lift_weights;

  /// Throws InputError ("valve_coupling.max_iterations", ".rel_tol", ".relaxation",
  /// ".lift_weights").
  void validate(int film_vertices) const;
};

/// One converged point of the valve curve.
struct ValveOperatingPoint {
  bool converged = false;
  std::string message = "not solved";
  double inlet_pressure = 0.0;  ///< p_in, Pa gauge
  double lift = 0.0;            ///< m, weighted mean of w (ValveCouplingOptions::lift_weights)
  double min_gap = 0.0;         ///< m, smallest h0 + w at a film vertex
  /// Least-squares plane w ~ a + b x + c y over the film (vertex-area weights):
  double tilt_angle = 0.0;      ///< rad, atan(sqrt(b^2 + c^2))
  double tilt_direction = 0.0;  ///< rad, atan2(c, b): the direction in which the plate opens most
  double volume_flow = 0.0;     ///< Q, m^3/s into the film through the hole boundary
  double mass_flow = 0.0;       ///< kg/s, rho Q
  double film_load = 0.0;       ///< N, int p dA over the film
  double hole_load = 0.0;       ///< N, p_in * hole_area
  double load = 0.0;            ///< W = film_load + hole_load, N
  int iterations = 0;           ///< coupling iterations (film solves)
  double deflection_change = 0.0;  ///< final |G(w) - w| / |G(w)|
  double load_change = 0.0;        ///< final |W_k - W_(k-1)| / |W_k|
  std::vector<double> deflection;  ///< w at the film vertices, m (the state of p and Q)
  std::vector<double> pressure;    ///< film pressure at the vertices, Pa gauge
};

/// Couples the film and the plate at one inlet pressure: fixed point
/// w <- w + omega (G(w) - w), G(w) = deflection(p(h0 + w), p_in), with Aitken relaxation,
/// from initial_deflection (empty = undeflected). If an update would close the gap
/// (h0 + w <= 0 at a vertex) the step is halved (up to 30 times).
/// Throws SolverError("valve fluid-structure coupling", "at inlet pressure X kPa,
/// iteration N, relative change R") if it does not converge in max_iterations, or the
/// gap cannot be kept open; InputError for bad input or a deflection of the wrong size.
ValveOperatingPoint solve_valve_point(const ValveFilm& film, const physics::Gas& gas,
                                      const StaticDeflection& deflection, double inlet_pressure,
                                      const ValveCouplingOptions& options = {},
                                      const std::vector<double>& initial_deflection = {});

struct ValveCurveFailure {
  double inlet_pressure = 0.0;  ///< Pa gauge
  std::string message;          ///< the SolverError's what()
};

/// A valve curve: the converged points in input order, and the pressures that failed.
struct ValveCurve {
  std::vector<ValveOperatingPoint> points;
  std::vector<ValveCurveFailure> failures;
};

/// Solves every inlet pressure in order. With continuation each starts from the
/// deflection of the last converged point (the undeflected plate before the first);
/// without, every point starts undeflected. A point whose coupling throws SolverError
/// is recorded in failures (pressure + message) and skipped, and the sweep goes on
/// (a failure never discards the curve); InputError propagates.
ValveCurve sweep_valve_curve(const ValveFilm& film, const physics::Gas& gas,
                             const StaticDeflection& deflection,
                             const std::vector<double>& inlet_pressures,
                             const ValveCouplingOptions& options = {}, bool continuation = true);

// ---------------------------------------------------------------------------
// Transient coupling in modal coordinates
// ---------------------------------------------------------------------------

/// Mass-normalised modal basis of the plate at the film vertices (n modes, V vertices):
///   q_k'' + 2 zeta_k omega_k q_k' + omega_k^2 q_k = F_k,
///   F_k = sum_i film_load[k V + i] p_i + inlet_load[k] p_in,
///   w_i = sum_k shapes[k V + i] q_k,   lift = sum_k lift_per_mode[k] q_k.
/// q_k has the unit m kg^(1/2) (shapes in m per unit q, i.e. kg^(-1/2)).
struct ModalBasis {
  std::vector<double> omega_squared;  ///< omega_k^2, (rad/s)^2, > 0
  std::vector<double> shapes;         ///< n x V row-major, w per unit q_k, kg^(-1/2)
  std::vector<double> film_load;      ///< n x V row-major, dF_k / dp_i (phi_k^T L), m^2 kg^(-1/2)
  std::vector<double> inlet_load;     ///< n, dF_k / dp_in (hole integral of phi_k), m^2 kg^(-1/2)
  std::vector<double> lift_per_mode;  ///< n, mean plate-disc deflection per unit q_k, kg^(-1/2)
  std::vector<double> damping_ratio;  ///< n structural zeta_k, or empty (= 0)

  int mode_count() const { return static_cast<int>(omega_squared.size()); }
  /// Throws InputError ("modal_basis.omega_squared", ".shapes", ".film_load",
  /// ".inlet_load", ".lift_per_mode", ".damping_ratio") for sizes or values.
  void validate(int film_vertices) const;
  /// The first n modes (1 <= n <= mode_count()).
  ModalBasis truncated(int n) const;
};

/// One piston mode of a rigid plate of mass m (kg) on a spring k (N/m): shape 1/sqrt(m)
/// everywhere, omega^2 = k/m, consistent P1 film load area_i / sqrt(m), inlet load
/// hole_area / sqrt(m), lift 1/sqrt(m).
ModalBasis rigid_piston_basis(const ValveFilm& film, double mass, double stiffness,
                              double damping_ratio = 0.0);

/// A mode given by its shape function on the plate (for synthetic bases).
struct AnalyticMode {
  double frequency = 0.0;                           ///< f_k, Hz
  std::function<double(double x, double y)> shape;  ///< mass-normalised w per unit q, kg^(-1/2)
  double inlet_load = 0.0;  ///< integral of shape over the hole, m^2 kg^(-1/2)
  double lift = 0.0;        ///< mean of shape over the plate disc, kg^(-1/2)
  double damping_ratio = 0.0;
};

/// Modal basis from analytic shapes: shapes sampled at the film vertices, film load
/// = P1 mass matrix times the sampled shape (phi^T L with L_ij = int N_i N_j dA).
ModalBasis modal_basis_from_shapes(const ValveFilm& film, const std::vector<AnalyticMode>& modes);

/// Film damping matrix at the modal state q (n x n row-major, 1/s per unit modal mass):
/// C_jk = - sum_i film_load[j V + i] S_k,i with S_k the film pressure for
/// dh/dt = shapes_k and zero boundary pressures, at h = h0 + sum_k shapes_k q_k.
/// The film force is F = F_static(q) - C(q) q'. Empty q = undeflected.
std::vector<double> film_damping_matrix(const ValveFilm& film, const physics::Gas& gas,
                                        const ModalBasis& basis,
                                        const std::vector<double>& modal_displacement = {});

struct ValveTransientOptions {
  double time_step = 1e-6;  ///< s (> 0)
  double end_time = 3e-3;   ///< s (> time_step)
  /// p_in(t), Pa gauge; empty = a step to step_pressure at t = 0 (p_in = step_pressure
  /// for every t > 0).
  std::function<double(double t)> inlet_pressure;
  double step_pressure = 7000.0;             ///< Pa
  std::vector<double> initial_displacement;  ///< q(0), empty = 0 (plate at rest at h0)
  std::vector<double> initial_velocity;      ///< q'(0), empty = 0
  int output_every = 1;                      ///< keep every n-th step in the trace (>= 1)

  /// Throws InputError ("valve_transient.time_step", ".end_time", ".output_every",
  /// ".initial_displacement", ".initial_velocity").
  void validate(int modes) const;
};

struct ValveTransientSample {
  double time = 0.0;            ///< s
  double lift = 0.0;            ///< m, plate mean: sum_k lift_per_mode_k q_k
  double min_gap = 0.0;         ///< m, smallest h at a film vertex
  double inlet_pressure = 0.0;  ///< Pa
  double volume_flow = 0.0;     ///< m^3/s in through the hole boundary (0 without inlet)
  double mass_flow = 0.0;       ///< kg/s
  double outflow = 0.0;         ///< m^3/s out through the rim (differs from Q by the squeeze)
  double film_load = 0.0;       ///< N, int p dA over the film (squeeze included)
  double load = 0.0;            ///< N, film_load + p_in * hole_area
  std::vector<double> q;        ///< modal coordinates
  std::vector<double> q_dot;    ///< modal velocities
};

struct ValveTransient {
  bool completed = false;
  std::string message = "not run";
  std::vector<ValveTransientSample> samples;  ///< t = 0 first, then every output_every steps
  int steps = 0;
  int factorisations = 0;  ///< film operator factorisations
};

/// Integrates the plate in modal coordinates with the quasi-steady incompressible
/// squeeze film: F = L (p_static(h) + sum_k S_k(h) q_k'), i.e.
///   q'' + (D + C(q)) q' + Omega^2 q = L p_static(q) + f_in p_in(t),
/// D = diag(2 zeta_k omega_k), C the film damping matrix (film_damping_matrix).
/// Scheme: linearly implicit trapezoidal rule (Crank-Nicolson) on (q, q'), second order,
/// A-stable (stiff film damping at small gaps is stable; not L-stable, so an unresolved
/// overdamped component alternates in sign instead of being damped out). Per step the
/// film (p_static, C) is frozen at the predicted midpoint q* = q_n + dt/2 q'_n (an O(dt^2)
/// predictor keeps the order 2) and p_in at t_(n+1/2):
///   [I + dt/2 (D + C*) + dt^2/4 Omega^2] v_(n+1)
///       = [I - dt/2 (D + C*) - dt^2/4 Omega^2] v_n - dt Omega^2 q_n + dt (L p*_static + f_in p_in)
///   q_(n+1) = q_n + dt/2 (v_n + v_(n+1)).
/// Each output sample solves the film again at (q, q') of the sample (Q, load).
/// Gap closing is not modelled (no contact): h <= 0 at a vertex, at the predictor or
/// the new state, throws SolverError("valve transient: the gap closed", "t = ... s, min
/// gap ... m at vertex i (x, y)"). InputError for bad input.
ValveTransient simulate_valve_transient(const ValveFilm& film, const physics::Gas& gas,
                                        const ModalBasis& basis,
                                        const ValveTransientOptions& options = {});

}  // namespace microcomp::cfd
