// Valve fluid-structure coupling, quasi-steady part and the film operators:
//  - the reusable Reynolds operator equals solve_planform_reynolds on vertex gap values;
//  - a stiff rigid plate on a spring reproduces the rigid-plate closed form
//    (corrected Eq. 3-26 / 3-27) at 1..11 kPa;
//  - squeeze-film damping of a rigid disc and of the annulus (closed forms in
//    valve_fsi.hpp) converges under mesh refinement;
//  - a coupling that does not converge throws SolverError naming pressure and
//    iteration, and the sweep keeps the converged points.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "microcomp/cfd/radial_gap.hpp"
#include "microcomp/cfd/reynolds_2d.hpp"
#include "microcomp/cfd/valve_fsi.hpp"
#include "microcomp/core/errors.hpp"

namespace cfd = microcomp::cfd;
using std::numbers::pi;

namespace {
const microcomp::physics::Gas kAir{};
constexpr double kR1 = 0.5e-3, kR2 = 0.8e-3, kH0 = 10e-6, kK = 473.0;

// Squeeze-film damping coefficients (physics/radial_gap.hpp; derived in valve_fsi.hpp).
double disc_damping(double R, double h) {
  return microcomp::physics::disc_squeeze_film_damping(R, kAir.viscosity, h);
}
double annulus_damping(double r1, double r2, double h) {
  return microcomp::physics::annulus_squeeze_film_damping({r1, r2}, kAir.viscosity, h);
}
}  // namespace

TEST(PlanformReynoldsOperator, MatchesSolverOnVertexGapValues) {
  const cfd::ValveFilm film = cfd::annular_valve_film(kR1, kR2, kH0, 48);
  const auto& m = film.mesh;
  std::vector<double> h(m.vertex_count()), hdot(m.vertex_count());
  for (int i = 0; i < m.vertex_count(); ++i) {
    h[i] = kH0 * (1.0 + 0.4 * m.vertices[i].x / kR2 + 0.1 * m.vertices[i].y / kR2);
    hdot[i] = -1e-3 * (1.0 + m.vertices[i].y / kR2);
  }
  cfd::PlanformReynoldsProblem p;
  p.mesh = m;
  p.gap_height_at_vertices = h;
  p.gap_rate_at_vertices = hdot;
  p.pressure_boundaries = {{1, 5000.0}, {2, 0.0}};
  const cfd::PlanformReynoldsSolution ref = cfd::solve_planform_reynolds(p, kAir);
  cfd::PlanformReynoldsOperator op(m, {1, 2}, kAir);
  for (int pass = 0; pass < 2; ++pass) {  // the second pass reuses the symbolic analysis
    op.set_gap(h);
    const cfd::PlanformReynoldsSolution s = op.solve({5000.0, 0.0}, hdot);
    // Same quadrature and definitions: equal up to the factorisation's rounding.
    for (int i = 0; i < m.vertex_count(); ++i)
      ASSERT_NEAR(s.pressure[i], ref.pressure[i], 1e-9 * 5000.0);
    for (int b = 0; b < 2; ++b)
      EXPECT_NEAR(s.boundary_inflow[b], ref.boundary_inflow[b],
                  1e-9 * std::abs(ref.boundary_inflow[0]));
    EXPECT_NEAR(s.load, ref.load, 1e-10 * std::abs(ref.load));
    EXPECT_NEAR(s.moment_y, ref.moment_y, 1e-9 * std::abs(ref.moment_y));
  }
  // Mass balance with squeeze: in - out = int dh/dt dA (P1 hdot integrated exactly).
  op.set_gap(h);
  const cfd::PlanformReynoldsSolution s = op.solve({5000.0, 0.0}, hdot);
  double squeeze = 0.0;
  const auto areas = op.vertex_areas();
  for (int i = 0; i < m.vertex_count(); ++i) squeeze += areas[i] * hdot[i];
  EXPECT_NEAR(s.boundary_inflow[0] + s.boundary_inflow[1], squeeze, 1e-9 * std::abs(squeeze));
  EXPECT_THROW(op.set_gap(std::vector<double>(m.vertex_count(), -1e-6)), microcomp::InputError);
  EXPECT_THROW(op.solve({1.0}), microcomp::InputError);  // one pressure for two boundaries
}

TEST(ValveCoupling, RigidPlateOnSpringReproducesClosedForm) {
  // Stiff (rigid) plate on the FEA tether stiffness; gap h0 + h2, h2 = W / k (Eq. 3-26
  // corrected), Q2 = pi (h0 + h2)^3 p_in / (6 mu ln(r2/r1)) (Eq. 3-27 with the h0 offset).
  const cfd::ValveFilm film = cfd::annular_valve_film(kR1, kR2, kH0, 128);
  const auto plate = cfd::rigid_plate_deflection(film, kK);
  std::vector<double> pressures;
  for (double p = 1000.0; p <= 11000.0; p += 2000.0) pressures.push_back(p);
  const cfd::ValveCurve curve = cfd::sweep_valve_curve(film, kAir, plate, pressures);
  ASSERT_TRUE(curve.failures.empty());
  ASSERT_EQ(curve.points.size(), pressures.size());
  double worst_h = 0.0, worst_q = 0.0;
  for (const auto& pt : curve.points) {
    const cfd::RadialGap g0{kR1, kR2, kH0};
    const double h2 = cfd::equilibrium_gap(g0, pt.inlet_pressure, kK);  // Eq. 3-26
    const cfd::RadialGap g{kR1, kR2, kH0 + h2};
    const double q2 = cfd::lubrication_flow(g, kAir, pt.inlet_pressure);  // Eq. 3-27
    const double eh = pt.lift / h2 - 1, eq = pt.volume_flow / q2 - 1;
    std::printf(
        "p_in %5.0f Pa: h2 %.4f um (closed %.4f, err %.2e), Q %.4e m^3/s (closed %.4e, "
        "err %.2e), W %.4e N, iterations %d, change %.1e\n",
        pt.inlet_pressure, pt.lift * 1e6, h2 * 1e6, eh, pt.volume_flow, q2, eq, pt.load,
        pt.iterations, pt.deflection_change);
    worst_h = std::max(worst_h, std::abs(eh));
    worst_q = std::max(worst_q, std::abs(eq));
    EXPECT_TRUE(pt.converged);
    EXPECT_LT(pt.deflection_change, 1e-8);  // the coupling's stop rule, rel_tol 1e-8
    // Volume flow is the mass flow over rho by definition: round-off.
    EXPECT_NEAR(pt.mass_flow, kAir.density * pt.volume_flow, 1e-12 * pt.mass_flow);
    EXPECT_NEAR(pt.min_gap, kH0 + pt.lift, 1e-18);  // rigid: uniform w, round-off of 1e-5 m
    EXPECT_LT(pt.tilt_angle, 1e-12);                // rigid piston: no tilt but round-off
    // W = k h2 at equilibrium (spring balance), to 10x the coupling rel_tol 1e-8.
    EXPECT_NEAR(pt.load, kK * pt.lift, 1e-7 * pt.load);
  }
  std::printf("worst relative error: h2 %.2e, Q2 %.2e (128 rim segments)\n", worst_h, worst_q);
  // The mesh's error: P1 and the inscribed polygon, both O(h^2). The polygon's
  // area deficit (2 pi / n)^2 / 6 is 4.0e-4 at n = 128; the bound is 4x that.
  EXPECT_LT(worst_h, 1.6e-3);
  EXPECT_LT(worst_q, 1.6e-3);
}

TEST(ValveCoupling, TiltedSpringsGiveTiltAndCentredLoad) {
  // A rigid plate on a piston spring and a tilt spring about the y axis, with a
  // pre-tilt alpha0 (tether arms of unequal length): w = W / k + (alpha0 + M_y / k_t) x.
  // The narrower side (x < 0) carries more pressure, which opens it (restoring moment),
  // so the converged tilt is below the pre-tilt, in the +x direction.
  const cfd::ValveFilm film = cfd::annular_valve_film(kR1, kR2, kH0, 48);
  const auto areas = cfd::film_vertex_areas(film);
  const double alpha0 = 0.25 * kH0 / kR2, k_tilt = 2e-4;  // rad, N m / rad
  const auto& m = film.mesh;
  cfd::StaticDeflection plate = [&](const std::vector<double>& p, double p_in) {
    double w = film.hole_area * p_in, my = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      w += areas[i] * p[i];
      my += areas[i] * p[i] * m.vertices[i].x;  // int x p dA (lumped), tilts the +x side up
    }
    std::vector<double> out(p.size());
    const double a = alpha0 + my / k_tilt;
    for (std::size_t i = 0; i < p.size(); ++i) out[i] = w / kK + a * m.vertices[i].x;
    return out;
  };
  const cfd::ValveOperatingPoint pt = cfd::solve_valve_point(film, kAir, plate, 3000.0);
  std::printf("tilted: lift %.4f um, tilt %.4e rad (pre-tilt %.4e) towards %.3f rad, %d it\n",
              pt.lift * 1e6, pt.tilt_angle, alpha0, pt.tilt_direction, pt.iterations);
  EXPECT_TRUE(pt.converged);
  EXPECT_GT(pt.iterations, 2);  // the film now depends on w: a true fixed point
  EXPECT_LT(pt.tilt_angle, alpha0);
  EXPECT_GT(pt.tilt_angle, 0.0);
  EXPECT_NEAR(pt.tilt_direction, 0.0, 1e-6);  // plane fit recovers the +x direction exactly
  // Spring balance of the piston part: k * lift = W (the area mean of the tilt term
  // a x vanishes on the annulus up to the mesh's asymmetry, ~1e-3 of the lift).
  EXPECT_NEAR(pt.load / kK, pt.lift, 1e-3 * pt.lift);
}

TEST(ValveCoupling, NonConvergenceThrowsSolverErrorAndSweepKeepsConvergedPoints) {
  const cfd::ValveFilm film = cfd::annular_valve_film(kR1, kR2, kH0, 32);
  const auto plate = cfd::rigid_plate_deflection(film, kK);
  cfd::ValveCouplingOptions o;
  o.max_iterations = 1;  // one film solve cannot both move w and check it
  try {
    cfd::solve_valve_point(film, kAir, plate, 7000.0, o);
    ADD_FAILURE() << "expected SolverError";
  } catch (const microcomp::SolverError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.what_failed(), "valve fluid-structure coupling");
    EXPECT_NE(what.find("at inlet pressure 7 kPa, iteration 1, relative change"), std::string::npos)
        << what;
  }
  // Destabilising setting: fixed over-relaxation 1.95 without Aitken multiplies the
  // residual by 1 - 1.95 = -0.95 per iteration, so 50 iterations leave 0.95^50 ~ 8%.
  o = {};
  o.aitken = false;
  o.relaxation = 1.95;
  EXPECT_THROW(cfd::solve_valve_point(film, kAir, plate, 7000.0, o), microcomp::SolverError);

  // A compliant plate (local compliance on top of the spring: the film pressure now
  // depends on w), plain iteration from the undeflected plate: the iteration count
  // grows with p_in (printed), so a cap of 11 keeps the low pressures and fails the
  // high ones. The failed 11 kPa point sits between converged ones in the sweep order.
  const auto areas = cfd::film_vertex_areas(film);
  const double compliance = 5e-9;  // m/Pa, local w per film pressure
  cfd::StaticDeflection soft = [&](const std::vector<double>& p, double p_in) {
    double w = film.hole_area * p_in;
    for (std::size_t i = 0; i < p.size(); ++i) w += areas[i] * p[i];
    std::vector<double> out(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) out[i] = w / kK + compliance * p[i];
    return out;
  };
  o = {};
  o.aitken = false;
  o.relaxation = 1.0;
  std::vector<int> iterations;
  const std::vector<double> pressures = {1000, 11000, 3000, 5000};
  for (double p : pressures) {
    cfd::ValveCouplingOptions uncapped = o;
    uncapped.max_iterations = 500;
    iterations.push_back(cfd::solve_valve_point(film, kAir, soft, p, uncapped).iterations);
    std::printf("compliant plate, plain iteration: p_in %5.0f Pa -> %d iterations\n", p,
                iterations.back());
  }
  o.max_iterations = 11;
  const cfd::ValveCurve curve =
      cfd::sweep_valve_curve(film, kAir, soft, pressures, o, /*continuation=*/false);
  for (const auto& f : curve.failures) std::printf("failed: %s\n", f.message.c_str());
  std::vector<double> kept, failed;
  for (std::size_t k = 0; k < pressures.size(); ++k)
    (iterations[k] <= o.max_iterations ? kept : failed).push_back(pressures[k]);
  ASSERT_FALSE(kept.empty());
  ASSERT_FALSE(failed.empty());
  ASSERT_EQ(curve.points.size(), kept.size());
  ASSERT_EQ(curve.failures.size(), failed.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    EXPECT_EQ(curve.points[k].inlet_pressure, kept[k]);
    EXPECT_TRUE(curve.points[k].converged);
  }
  for (std::size_t k = 0; k < failed.size(); ++k) {
    EXPECT_EQ(curve.failures[k].inlet_pressure, failed[k]);
    EXPECT_NE(curve.failures[k].message.find("valve fluid-structure coupling"), std::string::npos);
    EXPECT_NE(curve.failures[k].message.find("kPa, iteration 11, relative change"),
              std::string::npos)
        << curve.failures[k].message;
  }
  EXPECT_NE(curve.failures.front().message.find("at inlet pressure 11 kPa"), std::string::npos);
  // Aitken converges the same plate at every pressure within the same cap.
  o.aitken = true;
  o.relaxation = 0.5;
  o.max_iterations = 20;
  EXPECT_TRUE(cfd::sweep_valve_curve(film, kAir, soft, pressures, o).failures.empty());
}

TEST(SqueezeFilm, DiscAndAnnulusDampingConvergeToClosedForms) {
  // (a) film force for a unit plate velocity: F = -c * 1 m/s.
  const double h = 10e-6;
  std::vector<double> e_disc, e_ann;
  for (int n : {32, 64, 128, 256}) {
    for (int kind = 0; kind < 2; ++kind) {
      const cfd::ValveFilm film =
          kind == 0 ? cfd::disc_film(kR2, h, n) : cfd::annular_valve_film(kR1, kR2, h, n);
      const double c = kind == 0 ? disc_damping(kR2, h) : annulus_damping(kR1, kR2, h);
      std::vector<int> tags = {2};
      if (film.inlet_tag) tags.insert(tags.begin(), *film.inlet_tag);
      cfd::PlanformReynoldsOperator op(film.mesh, tags, kAir);
      op.set_gap(std::vector<double>(film.mesh.vertex_count(), h));
      const auto s = op.solve(std::vector<double>(tags.size(), 0.0),
                              std::vector<double>(film.mesh.vertex_count(), 1.0));
      const double e = -s.load / c - 1;
      (kind == 0 ? e_disc : e_ann).push_back(std::abs(e));
      // The modal damping of a rigid piston (mass m) is the same film force: C_00 = c / m.
      const double mass = 3.6e-7;
      const auto C = cfd::film_damping_matrix(film, kAir, cfd::rigid_piston_basis(film, mass, kK));
      // The same film operator on the same mesh: equal up to the factorisation's rounding.
      EXPECT_NEAR(C[0] * mass, -s.load, 1e-9 * -s.load);
      std::printf("%s n %3d: c_FE %.5e N s/m, closed %.5e, rel err %.2e\n",
                  kind == 0 ? "disc   " : "annulus", n, -s.load, c, e);
    }
  }
  for (std::size_t k = 1; k < e_disc.size(); ++k) {
    // P1 + inscribed-polygon errors, both O(h^2): order 2 less a scatter margin.
    EXPECT_GT(std::log2(e_disc[k - 1] / e_disc[k]), 1.7);
  }
  // The finest mesh (n = 256) within 2x of order 2 carried from the coarsest
  // (n = 32): e_32 / 4^3.
  EXPECT_LT(e_disc.back(), 2.0 * e_disc.front() / 64.0);
  EXPECT_LT(e_ann.back(), 2.0 * e_ann.front() / 64.0);
  EXPECT_LT(e_ann.back(), e_ann.front());  // converging
}

TEST(ValveCoupling, BadInputThrowsInputError) {
  const cfd::ValveFilm film = cfd::annular_valve_film(kR1, kR2, kH0, 24);
  const auto plate = cfd::rigid_plate_deflection(film, kK);
  cfd::ValveCouplingOptions o;
  o.relaxation = 2.5;
  EXPECT_THROW(cfd::solve_valve_point(film, kAir, plate, 1000.0, o), microcomp::InputError);
  cfd::StaticDeflection wrong = [](const std::vector<double>&, double) {
    return std::vector<double>(3, 0.0);
  };
  EXPECT_THROW(cfd::solve_valve_point(film, kAir, wrong, 1000.0), microcomp::InputError);
  cfd::ValveFilm bad = film;
  bad.initial_gap = 0.0;
  EXPECT_THROW(cfd::solve_valve_point(bad, kAir, plate, 1000.0), microcomp::InputError);
  cfd::ModalBasis b = cfd::rigid_piston_basis(film, 3.6e-7, kK);
  b.shapes.pop_back();
  EXPECT_THROW(b.validate(film.mesh.vertex_count()), microcomp::InputError);
  EXPECT_THROW(cfd::annular_valve_film(kR2, kR1, kH0, 24), microcomp::InputError);
}
