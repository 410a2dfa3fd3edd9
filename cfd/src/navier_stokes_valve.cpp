// The valve-gap domain (hole + gap + outlet region), its mesh, and the
// pressure-flow sweep with continuation in the pressure drop.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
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

std::string point_context(double h, double dp) {
  return "h = " + format_number(h * 1e6) + " um, dp = " + format_number(dp) + " Pa";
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
  const double h = geometry.gap_height;
  const RadialGap gap = geometry.radial_gap();

  const meshes::TriangleMesh linear = make_valve_gap_mesh(geometry, options.mesh);
  ValveFlowSweep sweep;
  sweep.mesh_quality = meshes::mesh_quality(linear);
  NavierStokesProblem problem;
  problem.mesh = meshes::make_quadratic(linear);
  problem.geometry = FlowGeometry::axisymmetric;
  problem.viscosity = gas.viscosity;
  problem.density = gas.density;
  problem.boundary_conditions = valve_conditions(pressure_drops.empty() ? 0.0 : pressure_drops[0],
                                                 options.outlet_backflow_stabilization);
  NavierStokesSolver solver(problem);
  sweep.velocity_dofs = solver.velocity_dofs();
  sweep.pressure_dofs = solver.pressure_dofs();

  NavierStokesSolution current;  // last converged field
  bool have_current = false;
  double current_dp = 0.0;
  NavierStokesSolution previous;  // the one before, for the secant predictor
  bool have_previous = false;
  double previous_dp = 0.0;
  for (double target : pressure_drops) {
    ValveFlowPoint point;
    point.gap_height = h;
    point.pressure_drop = target;
    point.unknowns = sweep.velocity_dofs + sweep.pressure_dofs;
    // Continuation from the last converged drop: halve the step on failure.
    double step = target - current_dp;
    int halvings = 0;
    std::string last_error;
    while (true) {
      const bool full_step = current_dp + step >= target;
      const double dp = full_step ? target : current_dp + step;
      solver.set_boundary_conditions(valve_conditions(dp, options.outlet_backflow_stabilization));
      try {
        NavierStokesSolution guess;
        if (have_previous) guess = extrapolate(previous, previous_dp, current, current_dp, dp);
        NavierStokesSolution s = solver.solve(options.newton,
                                              have_previous  ? &guess
                                              : have_current ? &current
                                                             : nullptr,
                                              point_context(h, dp));
        point.newton_iterations += s.newton_iterations;
        if (have_current) {
          previous = std::move(current);
          previous_dp = current_dp;
          have_previous = true;
        }
        current = std::move(s);
        have_current = true;
        current_dp = dp;
        if (full_step) break;
        step = target - current_dp;
      } catch (const SolverError& e) {
        last_error =
            e.what() + std::string(halvings > 0 ? continuation_reached(halvings, step) : "");
        if (++halvings > options.max_step_halvings) break;
        step *= 0.5;
      }
    }
    if (have_current && current_dp == target) {
      const NavierStokesProblem& pr = solver.problem();
      point.converged = true;
      point.message = current.message;
      point.volume_flow = -boundary_flux(pr, current, valve_inlet);  // inflow is u . n < 0
      point.gap_pressure_drop = mean_pressure(pr, current, valve_gap_entrance) -
                                mean_pressure(pr, current, valve_gap_exit);
      point.reynolds = reynolds_number(gap, gas, point.volume_flow, gap.inner_radius);  // Eq. 3-8
      point.mach = mach_number(gap, gas, point.volume_flow, gap.inner_radius);          // Eq. 3-10
      for (std::size_t i = 0; i < current.velocity_r.size(); ++i)
        point.max_speed =
            std::max(point.max_speed, std::hypot(current.velocity_r[i], current.velocity_z[i]));
      point.hole_reynolds = 2.0 * gas.density * point.volume_flow /
                            (std::numbers::pi * gap.inner_radius * gas.viscosity);
      point.mach_warning = point.mach > options.mach_warning;
      point.reynolds_warning =
          std::max(point.reynolds, point.hole_reynolds) > options.laminar_reynolds;
    } else {
      point.message = last_error.empty() ? "not solved" : last_error;
    }
    sweep.points.push_back(std::move(point));
    if (options.point_done) options.point_done();
  }
  sweep.problem = solver.problem();
  if (have_current) sweep.last_solution = std::move(current);
  return sweep;
}

}  // namespace microcomp::cfd
