// Steady incompressible laminar Navier-Stokes on a triangle mesh, axisymmetric
// (r-z plane, no swirl) or planar, with Taylor-Hood P2-P1 elements; and its
// application to the valve gap (inlet hole + gap + outlet region).
//
// Strong form (axisymmetric, u = (u_r, u_z), r >= 0):
//   rho (u . grad) u = -grad p + mu (lap u - u_r / r^2 e_r) + f,
//   div u = (1/r) d(r u_r)/dr + du_z/dz = 0.
// Weak form, every integral weighted by r (dA = r dr dz; planar: weight 1, no
// hoop terms), for test functions v (P2) and q (P1):
//   mu (grad u_r . grad v_r + u_r v_r / r^2)       viscous, incl. the hoop term
// + mu grad u_z . grad v_z
// + rho ((u . grad) u) . v                         convection (Newton-linearised)
// - p (dv_r/dr + v_r / r + dv_z/dz)                pressure (divergence with u_r/r)
// - q (du_r/dr + u_r / r + du_z/dz)                continuity
// - f . v  -  (boundary) t . v                    body force, traction
// The traction of the Laplacian form, t = mu du/dn - p n, is natural: t = 0 is
// the "do-nothing" outlet and t = -p0 n prescribes a pressure p0 on an opening
// (exact for fully developed flow). Optional backflow stabilisation on openings
// adds -(rho/2) min(u.n, 0) u . v, which is zero wherever the flow leaves.
// On the symmetry axis u_r = 0 (the r weight makes every axis term vanish).
//
// The nonlinear system is solved by Newton's method with a backtracking line
// search; each linear system is solved by sparse LU (UMFPACK), with the sparsity
// pattern analysed once per mesh, or by BiCGSTAB preconditioned with an LU the
// solver already holds (NavierStokesOptions::krylov_iterations).
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"
#include "microcomp/meshes/vtu.hpp"

namespace microcomp::cfd {

enum class FlowGeometry {
  axisymmetric,  ///< mesh x = r (>= 0), y = z; integrals weighted by r, hoop terms on
  planar         ///< mesh x, y Cartesian, per unit depth
};

/// Boundary condition on every boundary edge with one tag. A component that is
/// not fixed gets the natural (traction) condition.
struct FlowBoundaryCondition {
  int tag = 0;
  bool fix_first = false;   ///< Dirichlet on u_r (planar: u_x)
  bool fix_second = false;  ///< Dirichlet on u_z (planar: u_y)
  /// m/s at (x, y) for the fixed components; empty = 0 (no-slip wall).
  std::function<std::array<double, 2>(double x, double y)> velocity;
  /// Pa at (x, y) with outward unit normal (nx, ny), for the free components:
  /// t = mu du/dn - p n. Empty = 0 (do-nothing).
  std::function<std::array<double, 2>(double x, double y, double nx, double ny)> traction;
  bool backflow_stabilization = false;  ///< add -(rho/2) min(u.n,0) u.v on this edge set
};

/// No-slip wall: u = 0.
FlowBoundaryCondition no_slip_wall(int tag);
/// Symmetry axis r = 0 (or a planar symmetry line x = const): u_r = 0, free u_z.
FlowBoundaryCondition symmetry_axis(int tag);
/// Opening at pressure p (Pa, gauge): traction -p n, both components free.
/// tangential_zero = true fixes the tangential velocity to 0 on an opening normal
/// to y (an inlet whose flow is parallel to the axis). Backflow stabilisation is
/// for outlets (on an inlet it would change the imposed traction).
FlowBoundaryCondition pressure_opening(int tag, double pressure, bool tangential_zero = false,
                                       bool backflow_stabilization = true);

struct NavierStokesProblem {
  meshes::QuadraticTriangleMesh mesh;  ///< straight-sided P2 mesh, m
  FlowGeometry geometry = FlowGeometry::axisymmetric;
  double viscosity = 0.0;                                  ///< mu, Pa s (> 0)
  double density = 0.0;                                    ///< rho, kg/m^3 (>= 0; 0 = Stokes)
  std::vector<FlowBoundaryCondition> boundary_conditions;  ///< one per boundary tag used
  /// f, N/m^3 at (x, y); empty = 0.
  std::function<std::array<double, 2>(double x, double y)> body_force;

  /// Throws InputError ("problem.viscosity", "problem.mesh", "problem.boundary_conditions").
  void validate() const;
};

struct NavierStokesOptions {
  double rel_tol = 1e-9;   ///< converged when the full Newton step changes u and p by less
                           ///< than rel_tol times their maxima
  int max_newton = 30;     ///< iterations before SolverError
  int max_backtracks = 8;  ///< line-search halvings per iteration
  /// Iterations in a row whose line search cut the step to 1/16 or less, after
  /// which Newton gives up as stalled: the residual no longer falls along the
  /// Newton direction (near a fold of the solution branch, or no solution
  /// near the start), and the remaining iterations would crawl without
  /// converging. A converging iteration takes such short steps only briefly.
  int max_stalled_iterations = 4;
  /// Chord (simplified Newton) iterations: keep the LU factors of this solve's
  /// last factorised Jacobian while each step at least halves the residual;
  /// where one does not, take a Newton step instead (Krylov on those factors,
  /// see krylov_iterations, else a new factorisation). From a close start (a
  /// prolonged coarse solution) the chord steps converge linearly at a rate of
  /// the start's error, and each costs one back-substitution instead of a
  /// factorisation.
  bool reuse_factorisation = false;
  /// A Newton step is first solved by BiCGSTAB preconditioned with the LU
  /// factors the solver already holds (of an earlier Jacobian on this mesh:
  /// this solve's, or the previous pressure drop's), to the forcing term of
  /// the residual (see max_forcing); the Jacobian is factorised only where that
  /// takes more than this many iterations. Each iteration costs two
  /// back-substitutions, a factorisation tens of them. 0: every Newton step
  /// factorises.
  int krylov_iterations = 6;
  /// Inexact Newton: a Krylov step J du = -F is solved only to
  /// |J du + F| <= eta_k |F|, with the forcing term of Eisenstat and Walker
  /// (1996, their choice 2) eta_k = 0.9 (|F_k| / |F_k-1|)^2, kept at least
  /// 0.9 eta_k-1^2 where that exceeds 0.1, and clipped to [1e-8, max_forcing];
  /// eta_1 = max_forcing. Far from the solution a loose step moves u as far as
  /// an exact one (the linearisation, not the linear solve, limits it); close
  /// to it eta_k falls with the residual, so convergence stays superlinear and
  /// the final steps are as exact as before. A step of a direct solve is exact
  /// whatever this is. 1e-8: every Krylov step to 1e-8.
  double max_forcing = 0.1;

  /// Throws InputError ("newton.rel_tol", "newton.max_newton", "newton.max_backtracks",
  /// "newton.max_stalled_iterations", "newton.krylov_iterations", "newton.max_forcing").
  void validate() const;
};

struct NavierStokesSolution {
  bool converged = false;
  std::string message = "not solved";
  std::vector<double> velocity_r;  ///< m/s at every P2 node (planar: u_x)
  std::vector<double> velocity_z;  ///< m/s at every P2 node (planar: u_y)
  std::vector<double> pressure;    ///< Pa (gauge) at every vertex (P1)
  int newton_iterations = 0;
  /// LU factorisations of a Jacobian the solve took; its other steps reused
  /// factors already held (chord or Krylov steps).
  int factorisations = 0;
  double residual = 0.0;  ///< final residual norm relative to the first iterate's
};

/// A Navier-Stokes problem with its degree-of-freedom map, sparsity pattern and
/// LU symbolic analysis, reused for every solve (continuation, sweeps).
class NavierStokesSolver {
 public:
  /// Validates the problem and analyses the pattern. Throws InputError.
  explicit NavierStokesSolver(NavierStokesProblem problem);
  ~NavierStokesSolver();
  NavierStokesSolver(NavierStokesSolver&&) noexcept;
  NavierStokesSolver& operator=(NavierStokesSolver&&) noexcept;

  const NavierStokesProblem& problem() const;
  /// Replaces the boundary conditions (e.g. a new inlet pressure); the tags and
  /// fixed components must be the same as before (InputError otherwise).
  void set_boundary_conditions(std::vector<FlowBoundaryCondition> conditions);

  /// Newton from `initial_guess` (or from rest). Throws SolverError, prefixed by
  /// `context` (e.g. "h = 10 um, dp = 5000 Pa"), naming the iteration and the
  /// residual if Newton diverges or stalls, or if the LU factorisation fails.
  NavierStokesSolution solve(const NavierStokesOptions& options = {},
                             const NavierStokesSolution* initial_guess = nullptr,
                             const std::string& context = {});
  /// Newton iterations the last call of solve took, also when it threw: the
  /// work a failed attempt cost.
  int last_newton_iterations() const;

  /// Goal-oriented (dual-weighted residual) split of J(solution) - J(approximation)
  /// by triangle, J the flux boundary_flux(tag). R(u) = 0 at the converged
  /// `solution` u; the residual is quadratic in U (convection), so
  /// R(v) = R'((u + v) / 2) (v - u) exactly, and with the adjoint z of that
  /// midpoint Jacobian, R'((u + v)/2)^T z = dJ/dU, J(u) - J(v) = -z . R(v) (exact
  /// but for the outlet's backflow switch). The terms -z_i R_i(v) of the unknowns
  /// are shared equally among the triangles around each unknown.
  /// `approximation` is the solution of `coarse` prolonged to this mesh, the
  /// uniform refinement `refined` of it. Its residual vanishes against every
  /// coarse test function (Galerkin orthogonality of nested spaces), so z may be
  /// replaced by z - I z, I z its interpolant in the coarse space, without
  /// changing the sum; the entries are then local (no cancelling of large terms
  /// of both signs) and say where the coarse mesh loses flux.
  std::vector<double> flux_error_contributions(const NavierStokesSolution& solution,
                                               const NavierStokesSolution& approximation, int tag,
                                               const meshes::QuadraticTriangleMesh& coarse,
                                               const meshes::RefinedTriangleMesh& refined);

  int velocity_dofs() const;  ///< 2 x P2 nodes
  int pressure_dofs() const;  ///< P1 vertices

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Volume flow out through the edges with `tag` (m^3/s; planar: m^2/s per unit
/// depth): integral of u . n over the edges, times 2 pi r when axisymmetric.
double boundary_flux(const NavierStokesProblem& problem, const NavierStokesSolution& solution,
                     int tag);

/// Length-weighted mean pressure (Pa) over the edges with `tag` (boundary or
/// interface): integral of p ds / integral of ds, exact for the P1 pressure.
double mean_pressure(const NavierStokesProblem& problem, const NavierStokesSolution& solution,
                     int tag);

/// L2 errors against an exact solution, with the problem's weight (r dA or dA):
/// velocity ||u_h - u||, and pressure ||p_h - p - c|| with c the mean difference
/// (so a pressure defined up to a constant is compared fairly).
struct FlowErrorNorms {
  double velocity_l2 = 0.0;  ///< (m/s) m^(3/2) axisymmetric, (m/s) m planar
  double pressure_l2 = 0.0;
  double velocity_norm = 0.0;  ///< ||u|| for a relative error
  double pressure_norm = 0.0;  ///< ||p - mean p||
};
FlowErrorNorms flow_error_norms(
    const NavierStokesProblem& problem, const NavierStokesSolution& solution,
    const std::function<std::array<double, 2>(double, double)>& velocity,
    const std::function<double(double, double)>& pressure);

/// A solution on `coarse` carried to the P2 mesh of its uniform refinement
/// (`fine` = make_quadratic(refined.mesh)). Exact: the refined P2 velocity and P1
/// pressure spaces contain the coarse ones, so interpolating at the fine nodes
/// reproduces the coarse field. The start of Newton on the refined mesh.
NavierStokesSolution prolong_to_refined(const meshes::QuadraticTriangleMesh& coarse,
                                        const meshes::RefinedTriangleMesh& refined,
                                        const meshes::QuadraticTriangleMesh& fine,
                                        const NavierStokesSolution& solution);

/// Fields for meshes::write_vtu on problem.mesh: "velocity_m_s" (2 components)
/// and "pressure_Pa" (P1, interpolated to the midside nodes).
std::vector<meshes::VtuField> flow_vtu_fields(const NavierStokesProblem& problem,
                                              const NavierStokesSolution& solution);

// ---------------------------------------------------------------------------
// Valve gap (Section 3.2, Figure 3-15 / 3-16): the seat hole of radius r1 and
// depth L below the seat (z in [-L, 0]), the gap of height h between the seat
// (z = 0) and the plate bottom (z = h) out to the plate rim r2, and an outlet
// region r in [r2, r2 + outlet_length], z in [0, h + plate_thickness] beside
// the plate. Inlet: pressure dp at z = -L (gauge, flow parallel to the axis);
// outlet: ambient (0) on the outer and top faces of the outlet region; walls:
// hole, seat, plate bottom and rim; symmetry on r = 0.

/// Edge tags of the valve mesh.
enum ValveBoundaryTag : int {
  valve_inlet = 1,         ///< z = -L, 0 <= r <= r1
  valve_wall = 2,          ///< hole wall, seat, plate bottom and rim
  valve_outlet = 3,        ///< outlet region, outer and top faces
  valve_axis = 4,          ///< r = 0
  valve_gap_entrance = 5,  ///< interface r = r1, 0 <= z <= h (where p(r1) is measured)
  valve_gap_exit = 6,      ///< interface r = r2, 0 <= z <= h (where p(r2) is measured)
  valve_hole_top = 7       ///< interface z = 0, 0 <= r <= r1 (hole / gap above the hole)
};
/// Region tags of the valve mesh.
enum ValveRegionTag : int { valve_region_hole = 1, valve_region_gap = 2, valve_region_outlet = 3 };
/// The valve mesh's region names for VTU ("hole", "gap", "outlet").
inline std::vector<meshes::RegionName> valve_flow_region_names() {
  return {{valve_region_hole, "hole"}, {valve_region_gap, "gap"}, {valve_region_outlet, "outlet"}};
}

/// The Navier-Stokes valve flow domain: the seat hole, the radial gap over the seat
/// land and the outlet beyond the plate. Its gap alone is radial_gap() (radial_gap.hpp),
/// whose annulus is physics::RadialGapGeometry.
struct ValveFlowGeometry {
  double hole_radius = 0.5e-3;      ///< r1, m (Table 3-6)
  double plate_radius = 0.8e-3;     ///< r2, m (Table 3-6)
  double gap_height = 10e-6;        ///< h, m (Table 3-6)
  double plate_thickness = 100e-6;  ///< t_v, m (Table 3-6)
  double hole_length = 0.5e-3;      ///< L, m: hole depth from the inlet to the seat
  double outlet_length = 0.2e-3;    ///< m: radial extent of the outlet region beyond r2

  /// Throws InputError ("geometry.gap_height" <= 0, "geometry.plate_radius" <= r1, ...).
  void validate() const;
  RadialGap radial_gap() const { return {hole_radius, plate_radius, gap_height}; }
};

/// The valve mesh is made in stretched coordinates (r / radial_stretch, z) and
/// mapped back, so elements are radial_stretch times longer in r than in z: the
/// thin-gap flow varies over h in z and over ~r in r. Sizes below are in the
/// stretched coordinates (= physical sizes in z).
struct ValveMeshOptions {
  /// Element size bound in the gap (r1 <= r <= r2, 0 <= z <= h) is h / this;
  /// the measured number of elements across h is at least this.
  int elements_across_gap = 8;
  double radial_stretch = 4.0;      ///< element aspect ratio r : z (>= 1)
  double growth = 0.25;             ///< size growth with the distance from the gap
  double max_element_size = 50e-6;  ///< m, bound everywhere
  double min_angle_degrees = 20.0;  ///< in the stretched coordinates
  /// Uniform refinement: every size bound (gap and max_element_size) is divided
  /// by this (>= 1 refines); for mesh-convergence studies.
  double refinement = 1.0;

  void validate() const;
};

/// Meshes the valve domain (tags above). Throws InputError.
meshes::TriangleMesh make_valve_gap_mesh(const ValveFlowGeometry& geometry,
                                         const ValveMeshOptions& options = {});

struct ValveFlowOptions {
  ValveMeshOptions mesh;
  NavierStokesOptions newton;
  /// Continuation in the pressure drop: a failed step is halved up to this many
  /// times before the point is reported as failed.
  int max_step_halvings = 4;
  double mach_warning = 0.3;  ///< flag points whose Mach number (Eq. 3-10) exceeds this
  /// Flag points whose gap (Eq. 3-8) or hole Reynolds number exceeds this: the
  /// parallel-plate gap and the hole (a short pipe) stay laminar below about
  /// 2000 (transition in channel flow ~2000-2800, in pipe flow ~2300), and the
  /// steady laminar model says nothing beyond.
  double laminar_reynolds = 2000.0;
  /// Backflow stabilisation on the outlet (entrainment through the top face).
  bool outlet_backflow_stabilization = true;
  /// Discretisation accuracy of Q. The points of a sweep share a mesh M that
  /// is adapted to them: each is solved on M and on its uniform refinement R(M)
  /// (nested: the refined spaces contain the coarse ones), and Q of R(M) is
  /// reported with an estimate of its relative error: the sum of the magnitudes
  /// of the goal-oriented contributions to Q_R - Q_M per triangle of M
  /// (NavierStokesSolver::flux_error_contributions), over Q_R. It is at least
  /// |Q_R - Q_M| / Q_R, and no cancellation between regions can make it small.
  /// It bounds the error of Q_R whenever Q converges at least linearly in the
  /// element size: the re-entrant corners at the hole edge and the plate rim
  /// limit the flux to an order 2 lambda ~ 1.09 (lambda = 0.5445, the Stokes
  /// corner exponent of a 270-degree corner); smooth regions converge faster.
  /// While a point's estimate is above this, the triangles of M holding
  /// marking_fraction of the contributions are halved (two newest-vertex
  /// bisections) and the pair is solved again. M follows one point, the lead:
  /// first the highest drop that converged on the first M (the largest
  /// Reynolds number), later the open point with the largest estimate. The
  /// others are solved on the pair once the lead is accurate (or at the last
  /// adaptation).
  /// 0: one mesh (M), no estimate.
  double flow_tolerance = 2e-3;
  /// Adaptations of M a sweep may take; a point still above flow_tolerance after
  /// the last is kept with its estimate and counted as not accurate.
  int max_adaptations = 8;
  /// Doerfler marking: the fewest elements holding this share of the summed
  /// indicator are bisected in an adaptation.
  double marking_fraction = 0.5;
  /// Called after each pressure drop of a sweep, converged or failed (progress
  /// reporting). Sweeps of a table run on several threads: it must be thread-safe.
  std::function<void()> point_done;

  void validate() const;
};

/// One pressure-flow point of the valve.
struct ValveFlowPoint {
  bool converged = false;
  std::string message = "not solved";
  double gap_height = 0.0;     ///< h, m
  double pressure_drop = 0.0;  ///< Pa: imposed total drop, hole entrance (z = -L) to ambient
  double volume_flow = 0.0;    ///< Q, m^3/s through the inlet
  /// Pa: gap alone, p(r1) - p(r2), each the mean pressure across the gap height
  /// on the line r = r1 (resp. r2), 0 <= z <= h.
  double gap_pressure_drop = 0.0;
  double reynolds = 0.0;  ///< max Re of Eq. 3-8 in the gap (at r1, where U = Q/(2 pi r h) peaks)
  /// Re of the hole, rho (Q / pi r1^2) 2 r1 / mu = 2 rho Q / (pi r1 mu).
  double hole_reynolds = 0.0;
  double mach = 0.0;          ///< max Mach of Eq. 3-10 (at r1)
  double max_speed = 0.0;     ///< m/s, largest |u| at a node (local Mach = max_speed / c)
  bool mach_warning = false;  ///< mach > options.mach_warning: incompressibility is doubtful
  /// reynolds or hole_reynolds > options.laminar_reynolds: laminar flow is doubtful.
  bool reynolds_warning = false;
  /// Total over the meshes, with continuation steps and failed attempts.
  int newton_iterations = 0;
  int unknowns = 0;  ///< velocity + pressure degrees of freedom of its (finest) mesh
  /// Estimated relative discretisation error of volume_flow (see
  /// ValveFlowOptions::flow_tolerance); NaN when no estimate was asked for.
  double volume_flow_error = std::numeric_limits<double>::quiet_NaN();
  int adaptations = 0;    ///< adaptations of the sweep's mesh before the estimate met the tolerance
  bool accurate = false;  ///< converged with volume_flow_error <= flow_tolerance (or no tolerance)
};

/// Pressure-flow points of one gap height, solved in the order of
/// `pressure_drops` by continuation (each from the previous converged point).
struct ValveFlowSweep {
  std::vector<ValveFlowPoint> points;  ///< one per requested pressure drop, same order
  meshes::MeshQuality mesh_quality;    ///< of the base mesh, as the dofs
  int velocity_dofs = 0;
  int pressure_dofs = 0;
  /// The last converged point on the finest mesh it was solved on (for VTU).
  NavierStokesProblem problem;
  NavierStokesSolution last_solution;
};

/// Solves the valve flow at every pressure drop (Pa, > 0), each to the accuracy
/// options.flow_tolerance on nested meshes: the base mesh by continuation in the
/// drop, each refinement by Newton (chord iterations) from the prolonged field of
/// the level below. A point whose Newton iteration fails is kept with
/// converged = false and the SolverError message (h, dp, iteration, residual);
/// the sweep continues from the last converged point.
/// Throws InputError for bad geometry, gas or options.
ValveFlowSweep solve_valve_gap_flow(const ValveFlowGeometry& geometry, const physics::Gas& gas,
                                    std::span<const double> pressure_drops,
                                    const ValveFlowOptions& options = {});

}  // namespace microcomp::cfd
