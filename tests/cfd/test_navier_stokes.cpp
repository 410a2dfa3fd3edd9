// Taylor-Hood P2-P1 Navier-Stokes: Hagen-Poiseuille pipe and plane Poiseuille
// channel (exact in P2-P1: round-off), a manufactured axisymmetric solution with
// observed orders (velocity L2 ~ 3, pressure ~ 2) that exercises every
// axisymmetric term (hoop viscous term, r-weighted divergence, convection,
// traction boundary), and the Newton failure report.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "microcomp/cfd/navier_stokes.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/triangle_mesh.hpp"

namespace cfd = microcomp::cfd;
namespace mm = microcomp::meshes;
using std::numbers::pi;

namespace {

// Rectangle [0,a]x[0,b] with tags bottom 1, right 2, top 3, left 4.
mm::QuadraticTriangleMesh rectangle(double a, double b, double size) {
  mm::PlanarDomain d;
  const mm::Point2 v[] = {{0, 0}, {a, 0}, {a, b}, {0, b}};
  const int tags[] = {1, 2, 3, 4};
  d.add_polygon(v, tags);
  d.regions = {{{0.5 * a, 0.5 * b}, 0}};
  mm::MeshSizeCriteria c;
  c.max_size = size;
  return mm::make_quadratic(mm::triangulate(d, c));
}

// Second-order jet in (r, z): value, gradient and Hessian, for exact forcing terms.
struct Jet {
  double v = 0, r = 0, z = 0, rr = 0, rz = 0, zz = 0;
};
[[maybe_unused]] Jet operator+(Jet a, Jet b) {
  return {a.v + b.v, a.r + b.r, a.z + b.z, a.rr + b.rr, a.rz + b.rz, a.zz + b.zz};
}
Jet operator-(Jet a, Jet b) {
  return {a.v - b.v, a.r - b.r, a.z - b.z, a.rr - b.rr, a.rz - b.rz, a.zz - b.zz};
}
Jet operator*(double s, Jet a) { return {s * a.v, s * a.r, s * a.z, s * a.rr, s * a.rz, s * a.zz}; }
Jet operator*(Jet a, Jet b) {
  return {a.v * b.v,
          a.r * b.v + a.v * b.r,
          a.z * b.v + a.v * b.z,
          a.rr * b.v + 2 * a.r * b.r + a.v * b.rr,
          a.rz * b.v + a.r * b.z + a.z * b.r + a.v * b.rz,
          a.zz * b.v + 2 * a.z * b.z + a.v * b.zz};
}
Jet sin(Jet a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {s,
          c * a.r,
          c * a.z,
          -s * a.r * a.r + c * a.rr,
          -s * a.r * a.z + c * a.rz,
          -s * a.z * a.z + c * a.zz};
}
Jet cos(Jet a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {c,
          -s * a.r,
          -s * a.z,
          -c * a.r * a.r - s * a.rr,
          -c * a.r * a.z - s * a.rz,
          -c * a.z * a.z - s * a.zz};
}

// Exact axisymmetric field from the Stokes stream function psi = r^2 cos(r) sin(z):
// u_r = -(1/r) dpsi/dz, u_z = (1/r) dpsi/dr, so div u = 0 exactly; p = cos(r) sin(z).
struct Exact {
  Jet ur, uz, p;
};
Exact exact(double r, double z) {
  const Jet R{r, 1, 0, 0, 0, 0}, Z{z, 0, 1, 0, 0, 0};
  return {-1.0 * (R * cos(R) * cos(Z)), (2.0 * cos(R) - R * sin(R)) * sin(Z), cos(R) * sin(Z)};
}
constexpr double kMu = 0.5, kRho = 1.0;

cfd::NavierStokesProblem manufactured_problem(double size) {
  cfd::NavierStokesProblem p;
  p.mesh = rectangle(1.0, 1.0, size);
  p.geometry = cfd::FlowGeometry::axisymmetric;
  p.viscosity = kMu;
  p.density = kRho;
  auto velocity = [](double r, double z) {
    const Exact e = exact(r, z);
    return std::array<double, 2>{e.ur.v, e.uz.v};
  };
  cfd::FlowBoundaryCondition dirichlet;
  dirichlet.fix_first = dirichlet.fix_second = true;
  dirichlet.velocity = velocity;
  cfd::FlowBoundaryCondition bottom = dirichlet, right = dirichlet;
  bottom.tag = 1;
  right.tag = 2;
  cfd::FlowBoundaryCondition top;  // traction t = mu du/dn - p n, n = (0, 1)
  top.tag = 3;
  top.traction = [](double r, double z, double, double) {
    const Exact e = exact(r, z);
    return std::array<double, 2>{kMu * e.ur.z, kMu * e.uz.z - e.p.v};
  };
  p.boundary_conditions = {bottom, right, top, cfd::symmetry_axis(4)};
  // f = rho (u.grad)u - mu (lap u - u_r/r^2 e_r) + grad p, lap = d_rr + (1/r) d_r + d_zz.
  p.body_force = [](double r, double z) {
    const Exact e = exact(r, z);
    const double lap_r = e.ur.rr + e.ur.r / r + e.ur.zz - e.ur.v / (r * r);
    const double lap_z = e.uz.rr + e.uz.r / r + e.uz.zz;
    return std::array<double, 2>{kRho * (e.ur.v * e.ur.r + e.uz.v * e.ur.z) - kMu * lap_r + e.p.r,
                                 kRho * (e.ur.v * e.uz.r + e.uz.v * e.uz.z) - kMu * lap_z + e.p.z};
  };
  return p;
}

}  // namespace

TEST(NavierStokesExact, HagenPoiseuillePipeToRoundOff) {
  // Pipe radius R, length L, pressure dp at z = 0 and 0 at z = L: u_z = dp (R^2 - r^2)/(4 mu L),
  // p = dp (1 - z/L) lie in P2 x P1 and the convection vanishes, so the FE solution is exact.
  const double R = 0.5e-3, L = 2e-3, mu = 1.983e-5, rho = 1.225, dp = 20.0;
  cfd::NavierStokesProblem p;
  p.mesh = rectangle(R, L, 0.2e-3);
  p.viscosity = mu;
  p.density = rho;
  p.boundary_conditions = {cfd::pressure_opening(1, dp, true, false), cfd::no_slip_wall(2),
                           cfd::pressure_opening(3, 0.0, true), cfd::symmetry_axis(4)};
  cfd::NavierStokesSolver solver(p);
  const cfd::NavierStokesSolution s = solver.solve();
  ASSERT_TRUE(s.converged);
  const double umax = dp * R * R / (4 * mu * L);
  double err_u = 0, err_p = 0;
  for (int i = 0; i < p.mesh.node_count(); ++i) {
    const auto x = p.mesh.nodes[i];
    err_u = std::max({err_u, std::abs(s.velocity_r[i]),
                      std::abs(s.velocity_z[i] - umax * (1 - x.x * x.x / (R * R)))});
    if (i < p.mesh.vertex_count)
      err_p = std::max(err_p, std::abs(s.pressure[i] - dp * (1 - x.y / L)));
  }
  // Exact in the discrete space: only the LU round-off of a ~1e4-conditioned system remains.
  EXPECT_LT(err_u / umax, 1e-10);
  EXPECT_LT(err_p / dp, 1e-10);
  const double q = pi * std::pow(R, 4) * dp / (8 * mu * L);  // Hagen-Poiseuille
  EXPECT_NEAR(cfd::boundary_flux(p, s, 3) / q, 1.0, 1e-10);
  EXPECT_NEAR(-cfd::boundary_flux(p, s, 1) / q, 1.0, 1e-10);
  EXPECT_NEAR(cfd::mean_pressure(p, s, 1), dp, 1e-10 * dp);
}

TEST(NavierStokesExact, PlanePoiseuilleChannelToRoundOff) {
  // Channel between walls x = 0 and x = H, flow along y: u_y = dp x (H - x) / (2 mu L).
  const double H = 1.0, L = 3.0, mu = 0.1, rho = 10.0, dp = 2.0;
  cfd::NavierStokesProblem p;
  p.mesh = rectangle(H, L, 0.25);
  p.geometry = cfd::FlowGeometry::planar;
  p.viscosity = mu;
  p.density = rho;
  p.boundary_conditions = {cfd::pressure_opening(1, dp, true, false), cfd::no_slip_wall(2),
                           cfd::pressure_opening(3, 0.0, true), cfd::no_slip_wall(4)};
  cfd::NavierStokesSolver solver(p);
  const cfd::NavierStokesSolution s = solver.solve();
  ASSERT_TRUE(s.converged);
  const double scale = dp * H * H / (8 * mu * L);
  double err_u = 0;
  for (int i = 0; i < p.mesh.node_count(); ++i) {
    const auto x = p.mesh.nodes[i];
    err_u = std::max({err_u, std::abs(s.velocity_r[i]),
                      std::abs(s.velocity_z[i] - dp * x.x * (H - x.x) / (2 * mu * L))});
  }
  EXPECT_LT(err_u / scale, 1e-10);  // exact in P2; round-off only
  EXPECT_NEAR(cfd::boundary_flux(p, s, 3) / (dp * H * H * H / (12 * mu * L)), 1.0, 1e-10);
}

TEST(NavierStokesManufactured, AxisymmetricObservedOrdersAreThreeAndTwo) {
  std::vector<double> hs, eu, ep;
  for (double size : {0.2, 0.1, 0.05}) {
    const cfd::NavierStokesProblem p = manufactured_problem(size);
    cfd::NavierStokesSolver solver(p);
    const cfd::NavierStokesSolution s = solver.solve();
    ASSERT_TRUE(s.converged);
    EXPECT_GE(s.newton_iterations, 2);  // the convection term is really nonlinear here
    const auto e = cfd::flow_error_norms(
        p, s,
        [](double r, double z) {
          const Exact x = exact(r, z);
          return std::array<double, 2>{x.ur.v, x.uz.v};
        },
        [](double r, double z) { return exact(r, z).p.v; });
    hs.push_back(1.0 /
                 std::sqrt(static_cast<double>(p.mesh.triangle_count())));  // h ~ sqrt(area/N)
    eu.push_back(e.velocity_l2 / e.velocity_norm);
    ep.push_back(e.pressure_l2 / e.pressure_norm);
  }
  for (std::size_t k = 1; k < hs.size(); ++k) {
    const double ou = std::log(eu[k - 1] / eu[k]) / std::log(hs[k - 1] / hs[k]);
    const double op = std::log(ep[k - 1] / ep[k]) / std::log(hs[k - 1] / hs[k]);
    SCOPED_TRACE(::testing::Message()
                 << "level " << k << ": velocity order " << ou << ", pressure order " << op
                 << ", eu " << eu[k] << ", ep " << ep[k]);
    std::printf(
        "MMS level %zu: h %.4f, velocity L2 rel %.3e order %.2f, pressure L2 rel %.3e order %.2f\n",
        k, hs[k], eu[k], ou, ep[k], op);
    // P2-P1: 3 and 2 asymptotically; unstructured meshes scatter the rate by ~0.3.
    EXPECT_GT(ou, 2.6);
    EXPECT_LT(ou, 3.6);
    EXPECT_GT(op, 1.6);
  }
  EXPECT_LT(eu.back(), 1e-4);  // and the error itself is small
}

TEST(NavierStokesErrors, DivergingNewtonThrowsSolverErrorWithIterationAndResidual) {
  cfd::NavierStokesProblem p = manufactured_problem(0.2);
  p.density = 1e4;  // Re ~ 1e4: one Newton step cannot converge
  cfd::NavierStokesSolver solver(p);
  cfd::NavierStokesOptions o;
  o.max_newton = 2;
  try {
    solver.solve(o, nullptr, "test case");
    FAIL() << "expected SolverError";
  } catch (const microcomp::SolverError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("test case"), std::string::npos) << m;
    EXPECT_NE(m.find("iteration 2"), std::string::npos) << m;
    EXPECT_NE(m.find("residual"), std::string::npos) << m;
  }
  EXPECT_EQ(solver.last_newton_iterations(), 2);  // the failed attempt's cost is known
  cfd::NavierStokesProblem bad = manufactured_problem(0.2);
  bad.viscosity = 0.0;
  EXPECT_THROW(cfd::NavierStokesSolver{bad}, microcomp::InputError);
}

// From rest at Re ~ 1e4 the line search cuts the first steps hard. With a stall
// allowance of one such iteration, Newton gives up there as stalled instead of
// crawling on to max_newton, and says so.
TEST(NavierStokesErrors, StalledNewtonGivesUpEarlyAndSaysSo) {
  cfd::NavierStokesProblem p = manufactured_problem(0.2);
  p.density = 1e4;
  cfd::NavierStokesSolver solver(p);
  cfd::NavierStokesOptions o;
  o.max_stalled_iterations = 1;
  try {
    solver.solve(o, nullptr, "test case");
    FAIL() << "expected SolverError";
  } catch (const microcomp::SolverError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stalled"), std::string::npos) << m;
    std::printf("[measured] %s\n", m.c_str());
  }
  EXPECT_LT(solver.last_newton_iterations(), o.max_newton);
  o.max_stalled_iterations = 0;
  try {
    solver.solve(o);
    FAIL() << "expected InputError";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "newton.max_stalled_iterations");
  }
  o.max_stalled_iterations = 4;
  o.krylov_iterations = -1;
  try {
    solver.solve(o);
    FAIL() << "expected InputError";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "newton.krylov_iterations");
  }
  o.krylov_iterations = 6;
  for (double forcing : {1e-9, 1.0}) {
    o.max_forcing = forcing;
    try {
      solver.solve(o);
      FAIL() << "expected InputError for max_forcing " << forcing;
    } catch (const microcomp::InputError& e) {
      EXPECT_EQ(e.field(), "newton.max_forcing");
    }
  }
}
