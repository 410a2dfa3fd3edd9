// The valve-gap domain (hole + gap + outlet region), its mesh, and the
// pressure-flow sweep with continuation in the pressure drop.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <optional>
#include <string>
#include <utility>

#include "microcomp/cfd/navier_stokes.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"

namespace microcomp::cfd {
namespace {

/// How far the continuation got, for the message of a point that failed.
std::string continuation_reached(int halvings, double step) {
  return "; continuation step halved " + std::to_string(halvings) + " times to " +
         format_number(step) + " Pa";
}

std::vector<FlowBoundaryCondition> valve_conditions(double dp, bool outlet_backflow) {
  return {pressure_opening(valve_inlet, dp, /*tangential_zero=*/true, /*backflow=*/false),
          no_slip_wall(valve_wall), pressure_opening(valve_outlet, 0.0, false, outlet_backflow),
          symmetry_axis(valve_axis)};
}

// Secant predictor for continuation: u(dp) ~ u1 + (dp - dp1) (u1 - u0) / (dp1 - dp0).
NavierStokesSolution extrapolate(const NavierStokesSolution& u0, double dp0,
                                 const NavierStokesSolution& u1, double dp1, double dp) {
  NavierStokesSolution g = u1;
  const double t = (dp - dp1) / (dp1 - dp0);
  for (std::size_t i = 0; i < g.velocity_r.size(); ++i) {
    g.velocity_r[i] += t * (u1.velocity_r[i] - u0.velocity_r[i]);
    g.velocity_z[i] += t * (u1.velocity_z[i] - u0.velocity_z[i]);
  }
  for (std::size_t k = 0; k < g.pressure.size(); ++k)
    g.pressure[k] += t * (u1.pressure[k] - u0.pressure[k]);
  return g;
}

/// What every mesh of a sweep's chain shares.
struct ValveSweepSetting {
  const ValveFlowGeometry& geometry;
  const physics::Gas& gas;
  const ValveFlowOptions& options;
};

/// The last two converged fields of a continuation on one mesh.
struct Continuation {
  struct Reached {
    double pressure_drop = 0.0;
    NavierStokesSolution field;
  };
  std::optional<Reached> current, previous;

  void accept(double dp, const NavierStokesSolution& s) {
    previous = std::move(current);
    current = Reached{dp, s};
  }
  /// The start of Newton at dp: the secant through the last two fields, else the
  /// last field, else none (rest).
  std::optional<NavierStokesSolution> predictor(double dp) const {
    if (current && previous)
      return extrapolate(previous->field, previous->pressure_drop, current->field,
                         current->pressure_drop, dp);
    if (current) return current->field;
    return std::nullopt;
  }
};

/// One point's Newton solve on one mesh.
struct Attempt {
  bool converged = false;
  int newton_iterations = 0;
  std::string message;
  NavierStokesSolution field;
};

/// Continuation from the last converged drop of `c` (or from rest) to `target`,
/// halving a failed step up to options.max_step_halvings times.
Attempt continue_to(NavierStokesSolver& solver, Continuation& c, double target,
                    const ValveFlowOptions& options, const std::string& where) {
  Attempt a;
  double from = c.current ? c.current->pressure_drop : 0.0;
  double step = target - from;
  int halvings = 0;
  while (true) {
    const bool full_step = from + step >= target;
    const double dp = full_step ? target : from + step;
    solver.set_boundary_conditions(valve_conditions(dp, options.outlet_backflow_stabilization));
    try {
      const std::optional<NavierStokesSolution> guess = c.predictor(dp);
      NavierStokesSolution s = solver.solve(options.newton, guess ? &*guess : nullptr,
                                            where + ", dp = " + format_number(dp) + " Pa");
      a.newton_iterations += s.newton_iterations;
      c.accept(dp, s);
      from = dp;
      if (full_step) {
        a.converged = true;
        a.message = s.message;
        a.field = std::move(s);
        return a;
      }
      step = target - from;
    } catch (const SolverError& e) {
      a.newton_iterations += solver.last_newton_iterations();
      a.message = e.what() + std::string(halvings > 0 ? continuation_reached(halvings, step) : "");
      if (++halvings > options.max_step_halvings) return a;
      step *= 0.5;
    }
  }
}

/// A point on a refined mesh: chord iterations from the prolonged coarse field,
/// else (no coarse field, or no convergence) continuation on this mesh.
Attempt refine_point(NavierStokesSolver& solver, Continuation& c, double target,
                     const NavierStokesSolution* prolonged, const ValveFlowOptions& options,
                     const std::string& where) {
  int spent = 0;
  if (prolonged != nullptr) {
    solver.set_boundary_conditions(valve_conditions(target, options.outlet_backflow_stabilization));
    NavierStokesOptions chord = options.newton;
    chord.reuse_factorisation = true;
    // Newton's own error in Q stays below 1e-3 of the discretisation tolerance.
    if (options.flow_tolerance > 0.0)
      chord.rel_tol = std::max(chord.rel_tol, 1e-3 * options.flow_tolerance);
    try {
      NavierStokesSolution s =
          solver.solve(chord, prolonged, where + ", dp = " + format_number(target) + " Pa");
      c.accept(target, s);
      Attempt a{true, s.newton_iterations, s.message, {}};
      a.field = std::move(s);
      return a;
    } catch (const SolverError&) {
      spent = solver.last_newton_iterations();  // what the failed start cost; continuation follows
    }
  }
  Attempt a = continue_to(solver, c, target, options, where);
  a.newton_iterations += spent;
  return a;
}

/// Q, the drop across the gap alone, Re, Mach and the validity flags of a
/// converged field (Eq. 3-8, 3-10 at r1).
void measure_point(ValveFlowPoint& point, const NavierStokesProblem& pr,
                   const NavierStokesSolution& field, const ValveSweepSetting& setting) {
  const RadialGap gap = setting.geometry.radial_gap();
  const physics::Gas& gas = setting.gas;
  point.converged = true;
  point.message = field.message;
  point.volume_flow = -boundary_flux(pr, field, valve_inlet);  // inflow is u . n < 0
  point.gap_pressure_drop =
      mean_pressure(pr, field, valve_gap_entrance) - mean_pressure(pr, field, valve_gap_exit);
  point.reynolds = reynolds_number(gap, gas, point.volume_flow, gap.inner_radius);  // Eq. 3-8
  point.mach = mach_number(gap, gas, point.volume_flow, gap.inner_radius);          // Eq. 3-10
  point.max_speed = 0.0;
  for (std::size_t i = 0; i < field.velocity_r.size(); ++i)
    point.max_speed =
        std::max(point.max_speed, std::hypot(field.velocity_r[i], field.velocity_z[i]));
  point.hole_reynolds =
      2.0 * gas.density * point.volume_flow / (std::numbers::pi * gap.inner_radius * gas.viscosity);
  point.mach_warning = point.mach > setting.options.mach_warning;
  point.reynolds_warning =
      std::max(point.reynolds, point.hole_reynolds) > setting.options.laminar_reynolds;
}

std::string mesh_context(double h, int adaptation, bool refined_pair) {
  return "h = " + format_number(h * 1e6) + " um, adaptation " + std::to_string(adaptation) +
         (refined_pair ? " (uniformly refined pair)" : "");
}

/// A row of pressure drops at one gap height, solved on one mesh adapted to the
/// row: each adaptation solves the points not yet accurate on the mesh M and on
/// its uniform refinement R(M) (the pair gives the estimate), then halves the
/// elements of M where those points lose most flux (goal-oriented indicator).
class AdaptiveRow {
 public:
  AdaptiveRow(const ValveSweepSetting& setting, std::span<const double> drops,
              ValveFlowSweep& sweep)
      : setting_(setting), drops_(drops), sweep_(sweep) {
    const std::size_t n = drops.size();
    coarse_.resize(n);
    coarse_flow_.assign(n, std::numeric_limits<double>::quiet_NaN());
    reported_.assign(n, 0);
    solved_on_mesh_.assign(n, 0);
    paired_on_mesh_.assign(n, 0);
    sweep.points.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      sweep.points[k].gap_height = setting.geometry.gap_height;
      sweep.points[k].pressure_drop = drops[k];
    }
  }

  /// Adapts from `base` (labelled for bisection) until every point is accurate
  /// or options.max_adaptations is spent.
  void solve(meshes::TriangleMesh base) {
    const ValveFlowOptions& o = setting_.options;
    mesh_ = std::move(base);
    start_mesh(nullptr);
    sweep_.velocity_dofs = solver_->velocity_dofs();
    sweep_.pressure_dofs = solver_->pressure_dofs();
    // The mesh is adapted to one point at a time, the lead. The first lead is
    // the highest drop that converged on the first mesh: its Reynolds number is
    // the row's largest, its boundary layers and exit jet the thinnest. Later
    // leads are the open point with the largest estimate. The others ride along
    // (their fields carried over) and are solved again once the lead is
    // accurate, or at the last adaptation. A mesh that resolves the hardest
    // point of a row mostly resolves the rest.
    int lead = -1;  // -1: every open point
    for (int cycle = 0;; ++cycle) {
      solve_coarse(cycle, lead);
      if (o.flow_tolerance <= 0.0) {
        for (std::size_t k = 0; k < drops_.size(); ++k) finish(k, sweep_.points[k].converged);
        return;
      }
      if (cycle == 0) lead = highest_converged_point();
      std::vector<double> eta = solve_refined_pairs(cycle, lead);
      const bool lead_done = lead >= 0 && (sweep_.points[lead].accurate ||
                                           std::accumulate(eta.begin(), eta.end(), 0.0) <= 0.0);
      if (lead_done || (lead >= 0 && cycle == o.max_adaptations)) {
        solve_coarse(cycle, -1);
        eta = solve_refined_pairs(cycle, -1);
      }
      if (all_accurate() || cycle == o.max_adaptations) return;
      lead = hardest_open_point();
      adapt(eta);
    }
  }

  /// Calls point_done for the points that end without reaching the tolerance.
  void finish_remaining() {
    for (std::size_t k = 0; k < drops_.size(); ++k) finish(k, sweep_.points[k].accurate);
  }

 private:
  void start_mesh(const meshes::RefinedTriangleMesh* from) {
    NavierStokesProblem problem;
    if (solver_) {
      problem = solver_->problem();
    } else {
      problem.geometry = FlowGeometry::axisymmetric;
      problem.viscosity = setting_.gas.viscosity;
      problem.density = setting_.gas.density;
      problem.boundary_conditions = valve_conditions(
          drops_.empty() ? 0.0 : drops_[0], setting_.options.outlet_backflow_stabilization);
    }
    problem.mesh = meshes::make_quadratic(mesh_);
    auto solver = std::make_unique<NavierStokesSolver>(std::move(problem));
    if (from != nullptr)  // carry the converged fields onto the bisected mesh
      for (auto& f : coarse_)
        if (f) f = prolong_to_refined(solver_->problem().mesh, *from, solver->problem().mesh, *f);
    solver_ = std::move(solver);
  }

  /// Every point not yet accurate on M: by continuation on the first mesh, from
  /// its field of the mesh before (chord iterations) on an adapted one.
  void solve_coarse(int cycle, int only) {
    const std::string where = mesh_context(setting_.geometry.gap_height, cycle, false);
    Continuation c;
    for (std::size_t k = 0; k < drops_.size(); ++k) {
      ValveFlowPoint& p = sweep_.points[k];
      if (p.accurate || (only >= 0 && k != std::size_t(only)) || solved_on_mesh_[k]) continue;
      solved_on_mesh_[k] = 1;
      const std::optional<NavierStokesSolution> start = std::move(coarse_[k]);
      coarse_[k].reset();
      coarse_flow_[k] = std::numeric_limits<double>::quiet_NaN();
      Attempt a = cycle == 0 ? continue_to(*solver_, c, drops_[k], setting_.options, where)
                             : refine_point(*solver_, c, drops_[k], start ? &*start : nullptr,
                                            setting_.options, where);
      p.newton_iterations += a.newton_iterations;
      if (!a.converged) {
        if (!p.converged) p.message = a.message;
        continue;
      }
      if (!p.converged || setting_.options.flow_tolerance <= 0.0) {  // first result of the point
        measure_point(p, solver_->problem(), a.field, setting_);
        p.unknowns = solver_->velocity_dofs() + solver_->pressure_dofs();
        record(k, solver_->problem(), a.field);
      }
      coarse_flow_[k] = -boundary_flux(solver_->problem(), a.field, valve_inlet);
      coarse_[k] = std::move(a.field);
    }
  }

  /// The points solved on M again on R(M) with their estimates, and the
  /// indicators of those still above the tolerance, each point's normalised to
  /// a sum of 1 so that every point counts alike.
  std::vector<double> solve_refined_pairs(int cycle, int only) {
    const meshes::RefinedTriangleMesh r = meshes::refine_uniformly(mesh_);
    NavierStokesProblem problem = solver_->problem();
    problem.mesh = meshes::make_quadratic(r.mesh);
    NavierStokesSolver fine(std::move(problem));
    const std::string where = mesh_context(setting_.geometry.gap_height, cycle, true);
    const int unknowns = fine.velocity_dofs() + fine.pressure_dofs();
    std::vector<double> eta(mesh_.triangles.size(), 0.0);
    Continuation c;
    for (std::size_t k = 0; k < drops_.size(); ++k) {
      ValveFlowPoint& p = sweep_.points[k];
      if (p.accurate || !coarse_[k] || (only >= 0 && k != std::size_t(only)) || paired_on_mesh_[k])
        continue;
      paired_on_mesh_[k] = 1;
      const NavierStokesSolution start =
          prolong_to_refined(solver_->problem().mesh, r, fine.problem().mesh, *coarse_[k]);
      Attempt a = refine_point(fine, c, drops_[k], &start, setting_.options, where);
      p.newton_iterations += a.newton_iterations;
      if (!a.converged) {
        p.message += "; on the refined pair: " + a.message;
        continue;
      }
      measure_point(p, fine.problem(), a.field, setting_);
      p.adaptations = cycle;
      p.unknowns = unknowns;
      // Where M loses flux against R(M): the goal-oriented contributions, summed
      // over each coarse triangle. Their sum is Q_M - Q_R; the sum of their
      // magnitudes bounds it without letting regions of opposite sign cancel
      // (a pair can agree by chance while the corners and the exit jet are both
      // unresolved, their errors of opposite sign). That bound is the estimate.
      const std::vector<double> fine_terms =
          fine.flux_error_contributions(a.field, start, valve_inlet, solver_->problem().mesh, r);
      std::vector<double> e(mesh_.triangles.size(), 0.0);
      for (std::size_t t = 0; t < fine_terms.size(); ++t) e[r.parent[t]] += fine_terms[t];
      double bound = 0.0;
      for (double& x : e) bound += (x = std::abs(x));
      const double pair = std::abs(p.volume_flow - coarse_flow_[k]);
      p.volume_flow_error = std::max(bound, pair) / std::abs(p.volume_flow);
      p.accurate = p.volume_flow_error <= setting_.options.flow_tolerance;
      record(k, fine.problem(), a.field);
      if (p.accurate) {
        finish(k, true);
        continue;
      }
      if (bound > 0.0)
        for (std::size_t t = 0; t < e.size(); ++t) eta[t] += e[t] / bound;
    }
    return eta;
  }

  /// Halves the fewest elements of M that hold options.marking_fraction of the
  /// summed indicator (Doerfler marking), and carries the fields over.
  void adapt(const std::vector<double>& eta) {
    std::vector<int> order(eta.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return eta[a] > eta[b]; });
    const double total = std::accumulate(eta.begin(), eta.end(), 0.0);
    std::vector<char> marked(eta.size(), 0);
    double held = 0.0;
    for (int t : order) {
      if (held >= setting_.options.marking_fraction * total) break;
      marked[t] = 1;
      held += eta[t];
    }
    // Two bisections of a marked element halve its size (as one uniform
    // refinement would); the closure keeps the mesh conforming around it.
    meshes::RefinedTriangleMesh once = meshes::refine_locally(mesh_, marked);
    std::vector<char> again(once.mesh.triangles.size());
    for (std::size_t t = 0; t < again.size(); ++t) again[t] = marked[once.parent[t]];
    meshes::RefinedTriangleMesh twice = meshes::refine_locally(once.mesh, again);
    for (int& parent : twice.parent) parent = once.parent[parent];
    mesh_ = twice.mesh;
    start_mesh(&twice);
    std::fill(solved_on_mesh_.begin(), solved_on_mesh_.end(), 0);
    std::fill(paired_on_mesh_.begin(), paired_on_mesh_.end(), 0);
  }

  /// The highest drop solved on M; -1 if none.
  int highest_converged_point() const {
    for (std::size_t k = drops_.size(); k-- > 0;)
      if (coarse_[k]) return int(k);
    return -1;
  }

  /// The open point with the largest estimate; -1 if none has one.
  int hardest_open_point() const {
    int hardest = -1;
    for (std::size_t k = 0; k < drops_.size(); ++k) {
      const ValveFlowPoint& p = sweep_.points[k];
      if (p.accurate || !coarse_[k] || !std::isfinite(p.volume_flow_error)) continue;
      if (hardest < 0 || p.volume_flow_error > sweep_.points[hardest].volume_flow_error)
        hardest = int(k);
    }
    return hardest;
  }

  bool all_accurate() const {
    return std::all_of(sweep_.points.begin(), sweep_.points.end(),
                       [](const ValveFlowPoint& p) { return p.accurate; });
  }
  void record(std::size_t k, const NavierStokesProblem& problem,
              const NavierStokesSolution& field) {
    if (static_cast<int>(k) < last_converged_) return;
    last_converged_ = static_cast<int>(k);
    sweep_.problem = problem;
    sweep_.last_solution = field;
  }
  void finish(std::size_t k, bool accurate) {
    sweep_.points[k].accurate = accurate;
    if (reported_[k] != 0) return;
    reported_[k] = 1;
    if (setting_.options.point_done) setting_.options.point_done();
  }

  const ValveSweepSetting& setting_;
  std::span<const double> drops_;
  ValveFlowSweep& sweep_;
  meshes::TriangleMesh mesh_;                                // M, labelled for bisection
  std::unique_ptr<NavierStokesSolver> solver_;               // on M
  std::vector<std::optional<NavierStokesSolution>> coarse_;  // converged on M, per drop
  std::vector<double> coarse_flow_;                          // Q on M
  std::vector<char> reported_;
  std::vector<char> solved_on_mesh_;  // per drop: solved on the current M already
  std::vector<char> paired_on_mesh_;  // ... and on its refinement R(M)
  int last_converged_ = -1;
};

/// The message of a finished point: the meshes it took and its error estimate.
void describe_accuracy(ValveFlowPoint& p, const ValveFlowOptions& options) {
  if (!p.converged || options.flow_tolerance <= 0.0) return;
  const std::string estimate =
      std::isfinite(p.volume_flow_error)
          ? "estimated error of Q " + format_number(100.0 * p.volume_flow_error) + " %"
          : "no error estimate (the uniformly refined pair did not converge)";
  p.message =
      std::to_string(p.newton_iterations) + " Newton iterations, " + std::to_string(p.adaptations) +
      " adaptation(s), " + std::to_string(p.unknowns) + " unknowns; " + estimate +
      (p.accurate ? std::string()
                  : "; above the tolerance " + format_number(100.0 * options.flow_tolerance) +
                        " % after " + std::to_string(options.max_adaptations) + " adaptations (" +
                        p.message + ")");
}

}  // namespace

void ValveFlowGeometry::validate() const {
  MICROCOMP_REQUIRE(std::isfinite(hole_radius) && hole_radius > 0.0, "geometry.hole_radius",
                    "must be > 0 m, got " + format_number(hole_radius));
  MICROCOMP_REQUIRE(std::isfinite(plate_radius) && plate_radius > hole_radius,
                    "geometry.plate_radius",
                    "must be larger than hole_radius (" + format_number(hole_radius) + " m), got " +
                        format_number(plate_radius));
  MICROCOMP_REQUIRE(std::isfinite(gap_height) && gap_height > 0.0, "geometry.gap_height",
                    "must be > 0 m, got " + format_number(gap_height));
  MICROCOMP_REQUIRE(std::isfinite(plate_thickness) && plate_thickness > 0.0,
                    "geometry.plate_thickness",
                    "must be > 0 m, got " + format_number(plate_thickness));
  MICROCOMP_REQUIRE(std::isfinite(hole_length) && hole_length > 0.0, "geometry.hole_length",
                    "must be > 0 m, got " + format_number(hole_length));
  MICROCOMP_REQUIRE(std::isfinite(outlet_length) && outlet_length > 0.0, "geometry.outlet_length",
                    "must be > 0 m, got " + format_number(outlet_length));
}

void ValveMeshOptions::validate() const {
  MICROCOMP_REQUIRE(elements_across_gap >= 1, "mesh.elements_across_gap",
                    "must be >= 1, got " + std::to_string(elements_across_gap));
  MICROCOMP_REQUIRE(growth > 0.0, "mesh.growth", "must be > 0, got " + format_number(growth));
  MICROCOMP_REQUIRE(refinement > 0.0, "mesh.refinement",
                    "must be > 0, got " + format_number(refinement));
  MICROCOMP_REQUIRE(radial_stretch >= 1.0, "mesh.radial_stretch",
                    "must be >= 1, got " + format_number(radial_stretch));
  MICROCOMP_REQUIRE(max_element_size > 0.0, "mesh.max_element_size",
                    "must be > 0 m, got " + format_number(max_element_size));
}

void ValveFlowOptions::validate() const {
  mesh.validate();
  newton.validate();
  MICROCOMP_REQUIRE(max_step_halvings >= 0, "options.max_step_halvings", "must be >= 0");
  MICROCOMP_REQUIRE(mach_warning > 0.0, "options.mach_warning",
                    "must be > 0, got " + format_number(mach_warning));
  MICROCOMP_REQUIRE(laminar_reynolds > 0.0, "options.laminar_reynolds",
                    "must be > 0, got " + format_number(laminar_reynolds));
  MICROCOMP_REQUIRE(
      std::isfinite(flow_tolerance) && flow_tolerance >= 0.0 && flow_tolerance < 1.0,
      "options.flow_tolerance",
      "must be in [0, 1) (0: one mesh, no estimate), got " + format_number(flow_tolerance));
  MICROCOMP_REQUIRE(max_adaptations >= 0, "options.max_adaptations",
                    "must be >= 0, got " + std::to_string(max_adaptations));
  MICROCOMP_REQUIRE(marking_fraction > 0.0 && marking_fraction <= 1.0, "options.marking_fraction",
                    "must be in (0, 1], got " + format_number(marking_fraction));
}

meshes::TriangleMesh make_valve_gap_mesh(const ValveFlowGeometry& g, const ValveMeshOptions& o) {
  g.validate();
  o.validate();
  // Stretched coordinates: r' = r / S, z' = z.
  const double S = o.radial_stretch;
  const double r1 = g.hole_radius / S, r2 = g.plate_radius / S, h = g.gap_height;
  const double L = g.hole_length, R = (g.plate_radius + g.outlet_length) / S;
  const double top = h + g.plate_thickness;
  meshes::PlanarDomain d;
  const int p0 = d.add_point({0, -L}), p1 = d.add_point({r1, -L}), p2 = d.add_point({r1, 0});
  const int p3 = d.add_point({r2, 0}), p4 = d.add_point({R, 0}), p5 = d.add_point({R, top});
  const int p6 = d.add_point({r2, top}), p7 = d.add_point({r2, h}), p8 = d.add_point({r1, h});
  const int p9 = d.add_point({0, h}), p10 = d.add_point({0, 0});
  d.segments = {{p0, p1, valve_inlet},    {p1, p2, valve_wall},     {p2, p3, valve_wall},
                {p3, p4, valve_wall},     {p4, p5, valve_outlet},   {p5, p6, valve_outlet},
                {p6, p7, valve_wall},     {p7, p8, valve_wall},     {p8, p9, valve_wall},
                {p9, p10, valve_axis},    {p10, p0, valve_axis},    {p2, p8, valve_gap_entrance},
                {p3, p7, valve_gap_exit}, {p10, p2, valve_hole_top}};
  d.regions = {{{0.5 * r1, -0.5 * L}, valve_region_hole},
               {{0.5 * r1, 0.5 * h}, valve_region_hole},
               {{0.5 * (r1 + r2), 0.5 * h}, valve_region_gap},
               {{0.5 * (r2 + R), 0.5 * top}, valve_region_outlet}};
  meshes::MeshSizeCriteria c;
  c.min_angle_degrees = o.min_angle_degrees;
  c.max_size =
      o.max_element_size / (S * o.refinement);  // so that no element is longer than this in r
  const double s_gap = h / (o.elements_across_gap * o.refinement);
  // Size h/n inside the gap r1 <= r <= r2, 0 <= z <= h, growing linearly away from it.
  c.size_field = [=](meshes::Point2 p) {
    const double dr = std::max({r1 - p.x, 0.0, p.x - r2});
    const double dz = std::max({-p.y, 0.0, p.y - h});
    return s_gap + o.growth * std::hypot(dr, dz);
  };
  meshes::TriangleMesh mesh = meshes::triangulate(d, c);
  for (meshes::Point2& v : mesh.vertices) v.x *= S;  // back to physical r
  return mesh;
}

ValveFlowSweep solve_valve_gap_flow(const ValveFlowGeometry& geometry, const physics::Gas& gas,
                                    std::span<const double> pressure_drops,
                                    const ValveFlowOptions& options) {
  geometry.validate();
  gas.validate();
  options.validate();
  for (std::size_t k = 0; k < pressure_drops.size(); ++k)
    MICROCOMP_REQUIRE(std::isfinite(pressure_drops[k]) && pressure_drops[k] > 0.0,
                      "pressure_drops[" + std::to_string(k) + "]",
                      "must be > 0 Pa, got " + format_number(pressure_drops[k]));
  const ValveSweepSetting setting{geometry, gas, options};
  ValveFlowSweep sweep;
  meshes::TriangleMesh base = make_valve_gap_mesh(geometry, options.mesh);
  sweep.mesh_quality = meshes::mesh_quality(base);
  meshes::label_longest_edges(base);
  AdaptiveRow row(setting, pressure_drops, sweep);
  row.solve(std::move(base));
  row.finish_remaining();
  for (ValveFlowPoint& p : sweep.points) describe_accuracy(p, options);
  return sweep;
}

}  // namespace microcomp::cfd
