// Taylor-Hood P2-P1 steady Navier-Stokes: assembly of the residual and Newton
// Jacobian (weak form in navier_stokes.hpp), Newton with line search, UMFPACK.
#include "microcomp/cfd/navier_stokes.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "microcomp/meshes/triangle_kernel.hpp"
#include "sparse_lu.hpp"

namespace microcomp::cfd {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vec2 = std::array<double, 2>;

// 7-point Gauss rule on the triangle, exact for degree 5 (Dunavant / Strang-Fix).
// Barycentric coordinates and weights (summing to 1; multiply by the area).
// Dunavant degree 5, 7 points: exact for the degree-4 products of P2 functions.
const std::array<meshes::TrianglePoint, 7>& kRule = meshes::triangle_rule_degree5();

// 3-point Gauss rule on [0, 1] (degree 5).
constexpr double kEdgeT[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
constexpr double kEdgeW[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};

using meshes::TriangleGeometry;

/// One Gauss point of a straight P2 edge: the edge's nodes (end, midside, end),
/// their shape values there, the point, its weight len * w_q (before any 2 pi r
/// of an axisymmetric integral) and the outward normal (the domain on the left).
struct EdgePoint {
  int nodes[3];
  double phi[3];
  double x, y, weight, nx, ny;
};

/// Calls visit(EdgePoint) at the 3 Gauss points of an edge (exact for P2
/// products up to degree 5 on a straight edge).
template <class Visit>
void for_each_edge_point(const meshes::QuadraticTriangleMesh& m,
                         const meshes::QuadraticTriangleMesh::Edge& edge, Visit&& visit) {
  const meshes::Point2 pa = m.nodes[edge.a], pb = m.nodes[edge.b];
  const double dx = pb.x - pa.x, dy = pb.y - pa.y, len = std::hypot(dx, dy);
  for (int q = 0; q < 3; ++q) {
    const double t = kEdgeT[q];
    visit(EdgePoint{{edge.a, edge.mid, edge.b},
                    {(1 - t) * (1 - 2 * t), 4 * t * (1 - t), t * (2 * t - 1)},
                    pa.x + t * dx,
                    pa.y + t * dy,
                    kEdgeW[q] * len,
                    dy / len,
                    -dx / len});
  }
}

/// The flux through the edges with `tag`, J = int u . n ds (times 2 pi r when
/// axisymmetric), is linear in the nodal velocities: J = sum w_r u_r + w_z u_z.
/// Calls add(node, w_r, w_z) for every quadrature point's share of each edge
/// node (3-point Gauss, exact for P2 on a straight edge in planar geometry).
template <class Add>
void for_each_flux_weight(const NavierStokesProblem& problem, int tag, Add&& add) {
  const auto& m = problem.mesh;
  const bool axi = problem.geometry == FlowGeometry::axisymmetric;
  for (const auto& edge : m.edges) {
    if (edge.tag != tag) continue;
    for_each_edge_point(m, edge, [&](const EdgePoint& p) {
      const double w = p.weight * (axi ? 2.0 * std::numbers::pi * p.x : 1.0);
      for (int a = 0; a < 3; ++a) add(p.nodes[a], w * p.phi[a] * p.nx, w * p.phi[a] * p.ny);
    });
  }
}

TriangleGeometry triangle_geometry(const meshes::QuadraticTriangleMesh& m, int t) {
  const auto& tri = m.triangles[t];
  return meshes::triangle_geometry(m.nodes[tri[0]], m.nodes[tri[1]], m.nodes[tri[2]]);
}

/// Position of a quadrature point (barycentric l) and its integration weight,
/// r-weighted for the axisymmetric form (int f r dr dz).
struct QuadraturePoint {
  double x, y, weight;
};

QuadraturePoint quadrature_point(const TriangleGeometry& geo, const meshes::TrianglePoint& tp,
                                 bool axisymmetric) {
  const meshes::Point2 p = geo.point_at(tp.L);
  return {p.x, p.y, tp.w * geo.area * (axisymmetric ? p.x : 1.0)};
}

// The P2 shape functions (corners, then midsides 01, 12, 20) and their
// gradients, in the arrays the element loops index.
void p2_shape(const meshes::TrianglePoint& tp, const TriangleGeometry& g, double n[6],
              double dn[6][2]) {
  const meshes::P2Values v = meshes::p2_shape(tp.L, g);
  for (int a = 0; a < 6; ++a) {
    n[a] = v.N[a];
    dn[a][0] = v.dx[a];
    dn[a][1] = v.dy[a];
  }
}

/// What the element loops take at point q of the 7-point rule: the P1 shape
/// values l (barycentric), the P2 shape values n and their gradients dn, the
/// point (x, y), its weight w (times r where axisymmetric) and 1/r (0 where
/// planar).
struct ElementPoint {
  const double* l;
  double n[6];
  double dn[6][2];
  double x, y, w, inv_r;
};
ElementPoint element_point(const TriangleGeometry& geo, int q, bool axisymmetric) {
  ElementPoint e;
  e.l = kRule[q].L.data();
  p2_shape(kRule[q], geo, e.n, e.dn);
  const auto [x, y, w] = quadrature_point(geo, kRule[q], axisymmetric);
  e.x = x, e.y = y, e.w = w;
  e.inv_r = axisymmetric ? 1.0 / x : 0.0;
  return e;
}

}  // namespace

FlowBoundaryCondition no_slip_wall(int tag) {
  FlowBoundaryCondition bc;
  bc.tag = tag;
  bc.fix_first = bc.fix_second = true;
  return bc;
}

FlowBoundaryCondition symmetry_axis(int tag) {
  FlowBoundaryCondition bc;
  bc.tag = tag;
  bc.fix_first = true;
  return bc;
}

FlowBoundaryCondition pressure_opening(int tag, double pressure, bool tangential_zero,
                                       bool backflow_stabilization) {
  FlowBoundaryCondition bc;
  bc.tag = tag;
  bc.fix_first = tangential_zero;
  bc.traction = [pressure](double, double, double nx, double ny) {
    return Vec2{-pressure * nx, -pressure * ny};
  };
  bc.backflow_stabilization = backflow_stabilization;
  return bc;
}

void NavierStokesProblem::validate() const {
  MICROCOMP_REQUIRE(viscosity > 0.0 && std::isfinite(viscosity), "problem.viscosity",
                    "must be > 0 Pa s, got " + format_number(viscosity));
  MICROCOMP_REQUIRE(density >= 0.0 && std::isfinite(density), "problem.density",
                    "must be >= 0 kg/m^3, got " + format_number(density));
  MICROCOMP_REQUIRE(mesh.triangle_count() > 0 && mesh.vertex_count > 0, "problem.mesh", "is empty");
  for (int t = 0; t < mesh.triangle_count(); ++t)
    MICROCOMP_REQUIRE(triangle_geometry(mesh, t).area > 0.0, "problem.mesh",
                      "triangle " + std::to_string(t) + " is not counter-clockwise");
  if (geometry == FlowGeometry::axisymmetric)
    for (const meshes::Point2& p : mesh.nodes)
      MICROCOMP_REQUIRE(p.x >= -1e-12 * (1.0 + std::abs(p.y)), "problem.mesh",
                        "an axisymmetric mesh needs r = x >= 0, got " + format_number(p.x));
  for (std::size_t i = 0; i < boundary_conditions.size(); ++i)
    for (std::size_t j = i + 1; j < boundary_conditions.size(); ++j)
      MICROCOMP_REQUIRE(
          boundary_conditions[i].tag != boundary_conditions[j].tag, "problem.boundary_conditions",
          "tag " + std::to_string(boundary_conditions[i].tag) + " has two conditions");
}

namespace {

/// The tightest forcing term: a Krylov step to 1e-8 of the residual is as good
/// as a direct solve for Newton (its own update test is relative 1e-9 on u).
constexpr double kMinForcing = 1e-8;

/// The forcing term eta_k of the next inexact Newton step (Eisenstat and Walker
/// 1996, choice 2 with gamma = 0.9, alpha = 2, and their safeguard), from the
/// residual norms of this iterate and the one before (0 before the first step)
/// and the last eta.
double forcing_term(double residual, double previous_residual, double last, double max_forcing) {
  if (previous_residual <= 0.0) return max_forcing;
  const double ratio = residual / previous_residual;
  double eta = 0.9 * ratio * ratio;
  const double safeguard = 0.9 * last * last;  // eta may not fall much faster than it did
  if (safeguard > 0.1) eta = std::max(eta, safeguard);
  return std::clamp(eta, kMinForcing, max_forcing);
}

}  // namespace

void NavierStokesOptions::validate() const {
  MICROCOMP_REQUIRE(rel_tol > 0.0 && rel_tol < 1.0, "newton.rel_tol",
                    "must be in (0, 1), got " + format_number(rel_tol));
  MICROCOMP_REQUIRE(max_newton >= 1, "newton.max_newton", "must be >= 1");
  MICROCOMP_REQUIRE(max_backtracks >= 0, "newton.max_backtracks", "must be >= 0");
  MICROCOMP_REQUIRE(max_stalled_iterations >= 1, "newton.max_stalled_iterations",
                    "must be >= 1, got " + std::to_string(max_stalled_iterations));
  MICROCOMP_REQUIRE(krylov_iterations >= 0, "newton.krylov_iterations",
                    "must be >= 0, got " + std::to_string(krylov_iterations));
  MICROCOMP_REQUIRE(max_forcing >= kMinForcing && max_forcing < 1.0, "newton.max_forcing",
                    "must be in [1e-8, 1), got " + format_number(max_forcing));
}

namespace {

/// The solve with an LU held from an earlier matrix (or with its transpose) as
/// a preconditioner of Eigen's iterative solvers (their preconditioner
/// interface; the LU is not recomputed from the matrix they are given).
struct KeptLu {
  const SparseLu* lu = nullptr;
  bool transposed = false;
  template <typename M>
  KeptLu& analyzePattern(const M&) {
    return *this;
  }
  template <typename M>
  KeptLu& factorize(const M&) {
    return *this;
  }
  template <typename M>
  KeptLu& compute(const M&) {
    return *this;
  }
  template <typename B>
  Eigen::VectorXd solve(const B& b) const {
    return lu->solve(b, transposed);
  }
  Eigen::ComputationInfo info() const { return Eigen::Success; }
};

}  // namespace

struct NavierStokesSolver::Impl {
  NavierStokesProblem problem;
  int n2 = 0, n1 = 0, ndof = 0;
  bool axisymmetric = true;
  std::vector<char> fixed;  // per dof
  std::vector<double> fixed_value;
  std::vector<int> edge_bc;  // per mesh edge: index into boundary_conditions or -1
  SparseMatrix jacobian;
  std::vector<int> element_pos;  // 15 x 15 value positions per triangle
  std::vector<int> diagonal_pos;
  std::vector<double> stokes_jacobian;  // Jacobian values of the linear terms
  SparseLu lu;                          // of the last Jacobian Newton factorised
  SparseLu adjoint_lu;  // of a Jacobian solved transposed, where lu does not serve the adjoint
  int last_newton_iterations = 0;

  int dof_ur(int node) const { return node; }
  int dof_uz(int node) const { return n2 + node; }
  int dof_p(int vertex) const { return 2 * n2 + vertex; }

  /// The unknowns U of a field on this mesh (InputError naming `field` otherwise).
  Eigen::VectorXd unknowns_of(const NavierStokesSolution& f, const char* field) const {
    MICROCOMP_REQUIRE(static_cast<int>(f.velocity_r.size()) == n2 &&
                          static_cast<int>(f.velocity_z.size()) == n2 &&
                          static_cast<int>(f.pressure.size()) == n1,
                      field, "does not match the mesh");
    Eigen::VectorXd u(ndof);
    for (int i = 0; i < n2; ++i) u[dof_ur(i)] = f.velocity_r[i], u[dof_uz(i)] = f.velocity_z[i];
    for (int k = 0; k < n1; ++k) u[dof_p(k)] = f.pressure[k];
    return u;
  }
  NavierStokesSolution field_of(const Eigen::VectorXd& u) const {
    NavierStokesSolution f;
    f.velocity_r.resize(n2);
    f.velocity_z.resize(n2);
    f.pressure.resize(n1);
    for (int i = 0; i < n2; ++i) f.velocity_r[i] = u[dof_ur(i)], f.velocity_z[i] = u[dof_uz(i)];
    for (int k = 0; k < n1; ++k) f.pressure[k] = u[dof_p(k)];
    return f;
  }

  void local_dofs(int t, int g[15]) const {
    const auto& tri = problem.mesh.triangles[t];
    for (int a = 0; a < 6; ++a) g[a] = dof_ur(tri[a]), g[6 + a] = dof_uz(tri[a]);
    for (int k = 0; k < 3; ++k) g[12 + k] = dof_p(tri[k]);
  }

  int position(int row, int col) const {
    const int* inner = jacobian.innerIndexPtr();
    const int* begin = inner + jacobian.outerIndexPtr()[col];
    const int* end = inner + jacobian.outerIndexPtr()[col + 1];
    const int* it = std::lower_bound(begin, end, row);
    return static_cast<int>(it - inner);
  }

  void setup_boundary() {
    const auto& m = problem.mesh;
    fixed.assign(ndof, 0);
    fixed_value.assign(ndof, 0.0);
    edge_bc.assign(m.edges.size(), -1);
    for (std::size_t e = 0; e < m.edges.size(); ++e) {
      if (!m.edges[e].boundary) continue;
      for (std::size_t b = 0; b < problem.boundary_conditions.size(); ++b)
        if (problem.boundary_conditions[b].tag == m.edges[e].tag) edge_bc[e] = static_cast<int>(b);
    }
    for (std::size_t e = 0; e < m.edges.size(); ++e) {
      if (edge_bc[e] < 0) continue;
      const FlowBoundaryCondition& bc = problem.boundary_conditions[edge_bc[e]];
      for (int node : {m.edges[e].a, m.edges[e].mid, m.edges[e].b}) {
        const meshes::Point2 p = m.nodes[node];
        const Vec2 g = bc.velocity ? bc.velocity(p.x, p.y) : Vec2{0.0, 0.0};
        if (bc.fix_first) fixed[dof_ur(node)] = 1, fixed_value[dof_ur(node)] = g[0];
        if (bc.fix_second) fixed[dof_uz(node)] = 1, fixed_value[dof_uz(node)] = g[1];
      }
    }
  }

  /// The Jacobian's pattern: column j holds the dofs that share a triangle
  /// with dof j, and j itself (the diagonal of a fixed dof's row).
  void setup_pattern() {
    const auto& m = problem.mesh;
    std::vector<int> first(ndof + 1, 0);  // triangles around each dof, compressed
    int g[15];
    for (int t = 0; t < m.triangle_count(); ++t) {
      local_dofs(t, g);
      for (int a : g) ++first[a + 1];
    }
    for (int i = 0; i < ndof; ++i) first[i + 1] += first[i];
    std::vector<int> around(first[ndof]);
    std::vector<int> cursor(first.begin(), first.end() - 1);
    for (int t = 0; t < m.triangle_count(); ++t) {
      local_dofs(t, g);
      for (int a : g) around[cursor[a]++] = t;
    }
    // Column by column: its rows (marked once each, then sorted), and where
    // each triangle around it puts its entries there.
    std::vector<int> outer(ndof + 1, 0), inner, rows, where(ndof, -1);
    inner.reserve(std::size_t(m.triangle_count()) * 225 + ndof);  // at most
    element_pos.resize(static_cast<std::size_t>(m.triangle_count()) * 225);
    for (int j = 0; j < ndof; ++j) {
      rows.assign(1, j);
      where[j] = j;
      for (int k = first[j]; k < first[j + 1]; ++k) {
        local_dofs(around[k], g);
        for (int a : g)
          if (where[a] != j) where[a] = j, rows.push_back(a);
      }
      std::sort(rows.begin(), rows.end());
      const int start = static_cast<int>(inner.size());
      for (std::size_t i = 0; i < rows.size(); ++i) where[rows[i]] = start + static_cast<int>(i);
      for (int k = first[j]; k < first[j + 1]; ++k) {
        const int t = around[k];
        local_dofs(t, g);
        const int b = static_cast<int>(std::find(g, g + 15, j) - g);  // j's local index
        for (int a = 0; a < 15; ++a) element_pos[t * 225 + a * 15 + b] = where[g[a]];
      }
      inner.insert(inner.end(), rows.begin(), rows.end());
      outer[j + 1] = static_cast<int>(inner.size());
      for (int r : rows) where[r] = -1;
    }
    jacobian.resize(ndof, ndof);
    jacobian.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
    std::copy(outer.begin(), outer.end(), jacobian.outerIndexPtr());
    std::copy(inner.begin(), inner.end(), jacobian.innerIndexPtr());
    std::fill(jacobian.valuePtr(), jacobian.valuePtr() + inner.size(), 0.0);
    diagonal_pos.resize(ndof);
    for (int i = 0; i < ndof; ++i) diagonal_pos[i] = position(i, i);
  }

  // The state-independent part of the Jacobian: viscous, hoop and the
  // pressure-divergence coupling (the Stokes operator), rows of fixed dofs left
  // out. Assembled once per mesh; each Newton Jacobian starts from it.
  void assemble_stokes_jacobian() {
    const auto& m = problem.mesh;
    const double mu = problem.viscosity;
    const double hoop = axisymmetric ? 1.0 : 0.0;
    stokes_jacobian.assign(jacobian.nonZeros(), 0.0);
    for (int t = 0; t < m.triangle_count(); ++t) {
      const TriangleGeometry geo = triangle_geometry(m, t);
      int g[15];
      local_dofs(t, g);
      double ke[15][15] = {{0.0}};
      for (int q = 0; q < 7; ++q) {
        const auto& [l, n, dn, x, y, w, inv_r] = element_point(geo, q, axisymmetric);
        for (int i = 0; i < 6; ++i) {
          for (int j = 0; j < 6; ++j) {
            const double visc =
                mu * (dn[j][0] * dn[i][0] + dn[j][1] * dn[i][1]);  // grad v_j . grad v_i
            ke[i][j] += w * (visc + hoop * mu * n[j] * n[i] * inv_r * inv_r);
            ke[6 + i][6 + j] += w * visc;
          }
          for (int k = 0; k < 3; ++k) {
            const double br = -l[k] * (dn[i][0] + hoop * n[i] * inv_r);  // -q (dv/dr + v/r)
            const double bz = -l[k] * dn[i][1];
            ke[i][12 + k] += w * br;
            ke[6 + i][12 + k] += w * bz;
            ke[12 + k][i] += w * br;
            ke[12 + k][6 + i] += w * bz;
          }
        }
      }
      for (int a = 0; a < 15; ++a) {
        if (fixed[g[a]]) continue;
        const int* pos = &element_pos[t * 225 + a * 15];
        for (int b = 0; b < 15; ++b) stokes_jacobian[pos[b]] += ke[a][b];
      }
    }
  }

  // Residual R(U) and (if want_jacobian) the Jacobian values dR/dU: the Stokes
  // part held plus the linearised convection rho ((u . grad) du + (du . grad) u).
  void assemble(const Eigen::VectorXd& u, Eigen::VectorXd& res, bool want_jacobian) {
    const auto& m = problem.mesh;
    const double mu = problem.viscosity, rho = problem.density;
    const double hoop = axisymmetric ? 1.0 : 0.0;
    res.setZero(ndof);
    double* jv = jacobian.valuePtr();
    if (want_jacobian) std::copy(stokes_jacobian.begin(), stokes_jacobian.end(), jv);

    for (int t = 0; t < m.triangle_count(); ++t) {
      const TriangleGeometry geo = triangle_geometry(m, t);
      int g[15];
      local_dofs(t, g);
      double ue[15];
      for (int a = 0; a < 15; ++a) ue[a] = u[g[a]];
      double re[15] = {0.0};
      double ke[12][12] = {{0.0}};  // velocity block: convection is all the state enters
      for (int q = 0; q < 7; ++q) {
        const auto& [l, n, dn, x, y, w, inv_r] = element_point(geo, q, axisymmetric);
        double ur = 0, uz = 0, ur_r = 0, ur_z = 0, uz_r = 0, uz_z = 0, p = 0;
        for (int a = 0; a < 6; ++a) {
          ur += n[a] * ue[a], uz += n[a] * ue[6 + a];
          ur_r += dn[a][0] * ue[a], ur_z += dn[a][1] * ue[a];
          uz_r += dn[a][0] * ue[6 + a], uz_z += dn[a][1] * ue[6 + a];
        }
        for (int k = 0; k < 3; ++k) p += l[k] * ue[12 + k];
        const Vec2 f = problem.body_force ? problem.body_force(x, y) : Vec2{0.0, 0.0};
        const double conv_r = ur * ur_r + uz * ur_z;  // ((u . grad) u)_r
        const double conv_z = ur * uz_r + uz * uz_z;  // ((u . grad) u)_z
        const double div = ur_r + hoop * ur * inv_r + uz_z;
        for (int i = 0; i < 6; ++i) {
          // mu (grad u_r . grad v + u_r v / r^2) + rho conv_r v - p (dv/dr + v/r) - f_r v
          re[i] +=
              w * (mu * (ur_r * dn[i][0] + ur_z * dn[i][1] + hoop * ur * n[i] * inv_r * inv_r) +
                   rho * conv_r * n[i] - p * (dn[i][0] + hoop * n[i] * inv_r) - f[0] * n[i]);
          // mu grad u_z . grad v + rho conv_z v - p dv/dz - f_z v
          re[6 + i] += w * (mu * (uz_r * dn[i][0] + uz_z * dn[i][1]) + rho * conv_z * n[i] -
                            p * dn[i][1] - f[1] * n[i]);
        }
        for (int k = 0; k < 3; ++k) re[12 + k] += -w * l[k] * div;  // - q div u
        if (!want_jacobian) continue;
        double adv[6];  // (u . grad) v_j
        for (int j = 0; j < 6; ++j) adv[j] = ur * dn[j][0] + uz * dn[j][1];
        for (int i = 0; i < 6; ++i) {
          const double wv = w * rho * n[i];
          for (int j = 0; j < 6; ++j) {
            ke[i][j] += wv * (adv[j] + n[j] * ur_r);
            ke[i][6 + j] += wv * n[j] * ur_z;
            ke[6 + i][j] += wv * n[j] * uz_r;
            ke[6 + i][6 + j] += wv * (adv[j] + n[j] * uz_z);
          }
        }
      }
      for (int a = 0; a < 15; ++a) {
        if (fixed[g[a]]) continue;
        res[g[a]] += re[a];
        if (!want_jacobian || a >= 12) continue;
        const int* pos = &element_pos[t * 225 + a * 15];
        for (int b = 0; b < 12; ++b) jv[pos[b]] += ke[a][b];
      }
    }

    assemble_boundary_edges(u, res, want_jacobian);

    for (int i = 0; i < ndof; ++i) {
      if (!fixed[i]) continue;
      res[i] = u[i] - fixed_value[i];
      if (want_jacobian) jv[diagonal_pos[i]] = 1.0;
    }
  }

  // Boundary edges: traction (natural) and backflow stabilisation, added to R and
  // (if want_jacobian) to the Jacobian values.
  void assemble_boundary_edges(const Eigen::VectorXd& u, Eigen::VectorXd& res, bool want_jacobian) {
    const auto& m = problem.mesh;
    const double rho = problem.density;
    double* jv = jacobian.valuePtr();
    for (std::size_t e = 0; e < m.edges.size(); ++e) {
      if (edge_bc[e] < 0) continue;
      const FlowBoundaryCondition& bc = problem.boundary_conditions[edge_bc[e]];
      if (!bc.traction && !bc.backflow_stabilization) continue;
      for_each_edge_point(m, m.edges[e], [&](const EdgePoint& p) {
        const auto& nodes = p.nodes;
        const auto& phi = p.phi;
        const double x = p.x, y = p.y, nx = p.nx, ny = p.ny;
        const double w = p.weight * (axisymmetric ? x : 1.0);
        const Vec2 tr = bc.traction ? bc.traction(x, y, nx, ny) : Vec2{0.0, 0.0};
        double uu[2] = {0.0, 0.0};
        for (int a = 0; a < 3; ++a)
          uu[0] += phi[a] * u[dof_ur(nodes[a])], uu[1] += phi[a] * u[dof_uz(nodes[a])];
        const double un = uu[0] * nx + uu[1] * ny;
        const bool back = bc.backflow_stabilization && un < 0.0;
        const double nn[2] = {nx, ny};
        for (int a = 0; a < 3; ++a) {
          for (int c = 0; c < 2; ++c) {
            const int row = c == 0 ? dof_ur(nodes[a]) : dof_uz(nodes[a]);
            if (fixed[row]) continue;
            res[row] -= w * tr[c] * phi[a];  // - t . v
            if (!back) continue;
            res[row] += -0.5 * rho * un * uu[c] * phi[a] * w;  // -(rho/2) min(u.n,0) u . v
            if (!want_jacobian) continue;
            for (int b = 0; b < 3; ++b)
              for (int d = 0; d < 2; ++d) {
                const int col = d == 0 ? dof_ur(nodes[b]) : dof_uz(nodes[b]);
                const double dval = -0.5 * rho *
                                    (nn[d] * phi[b] * uu[c] + (c == d ? un * phi[b] : 0.0)) *
                                    phi[a] * w;
                jv[position(row, col)] += dval;
              }
          }
        }
      });
    }
  }

  double residual_norm(const Eigen::VectorXd& r) const { return r.norm(); }

  /// x with a x = b by BiCGSTAB preconditioned with the LU held (of an earlier
  /// Jacobian on this mesh; its transpose where `transposed`), to `tolerance`
  /// of |b|. Empty if that takes more than max_iterations.
  template <typename Matrix, typename Operand>
  std::optional<Eigen::VectorXd> solve_on_held_lu(const Operand& a, const Eigen::VectorXd& b,
                                                  bool transposed, int max_iterations,
                                                  double tolerance) const {
    Eigen::BiCGSTAB<Matrix, KeptLu> krylov;
    krylov.setMaxIterations(max_iterations);
    krylov.setTolerance(tolerance);
    krylov.compute(a);
    krylov.preconditioner().lu = &lu;
    krylov.preconditioner().transposed = transposed;
    Eigen::VectorXd x = krylov.solve(b);
    if (krylov.info() != Eigen::Success || !x.allFinite()) return std::nullopt;
    return x;
  }

  /// The Newton step du with J du = -res for the assembled Jacobian J, on the
  /// LU held, to `forcing` of |res| (NavierStokesOptions::max_forcing). Empty
  /// if it takes more than max_iterations.
  std::optional<Eigen::VectorXd> krylov_step(const Eigen::VectorXd& res, int max_iterations,
                                             double forcing) const {
    return solve_on_held_lu<SparseMatrix>(jacobian, -res, /*transposed=*/false, max_iterations,
                                          forcing);
  }

  /// Newton's convergence test: the update `scale` * step to `next` is at most
  /// rel_tol of max |u| over the velocities and of max |p| over the pressures.
  /// `velocity_update` gets max |du| / max |u|.
  bool small_update(const Eigen::VectorXd& next, const Eigen::VectorXd& step, double scale,
                    double rel_tol, double* velocity_update = nullptr) const {
    double umax = 0, pmax = 0, du = 0, dp = 0;
    for (int i = 0; i < 2 * n2; ++i)
      umax = std::max(umax, std::abs(next[i])), du = std::max(du, std::abs(scale * step[i]));
    for (int i = 2 * n2; i < ndof; ++i)
      pmax = std::max(pmax, std::abs(next[i])), dp = std::max(dp, std::abs(scale * step[i]));
    constexpr double tiny = std::numeric_limits<double>::min();
    if (velocity_update != nullptr) *velocity_update = du / std::max(umax, tiny);
    return du <= rel_tol * std::max(umax, tiny) && dp <= rel_tol * std::max(pmax, tiny);
  }

  /// z with J^T z = g for the assembled Jacobian J. The LU of Newton's last
  /// Jacobian, taken near the same state, preconditions BiCGSTAB on J^T; where
  /// that does not reach kAdjointTolerance in kAdjointIterations, J is
  /// factorised for a transposed solve.
  Eigen::VectorXd solve_adjoint(const Eigen::VectorXd& g) {
    constexpr int kAdjointIterations = 6;
    // Of |g|. The adjoint weights the local residuals of the error estimate, so
    // its relative error carries over to the estimate: 1e-4 leaves the
    // estimate right to ~1e-4 of itself, far below its own uncertainty.
    constexpr double kAdjointTolerance = 1e-4;
    // J^T without a copy: J's compressed columns read as rows.
    using RowMajorMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
    const Eigen::Map<const RowMajorMatrix> transposed(
        ndof, ndof, jacobian.nonZeros(), jacobian.outerIndexPtr(), jacobian.innerIndexPtr(),
        jacobian.valuePtr());
    if (lu.has_factors())
      if (std::optional<Eigen::VectorXd> z = solve_on_held_lu<RowMajorMatrix>(
              transposed, g, /*transposed=*/true, kAdjointIterations, kAdjointTolerance))
        return *std::move(z);
    MICROCOMP_REQUIRE(adjoint_lu.factorize(jacobian), "flux_error_contributions",
                      "the adjoint (transposed Jacobian) could not be factorised");
    return adjoint_lu.solve(g, /*transposed=*/true);
  }
};

NavierStokesSolver::NavierStokesSolver(NavierStokesProblem problem)
    : impl_(std::make_unique<Impl>()) {
  problem.validate();
  Impl& s = *impl_;
  s.problem = std::move(problem);
  s.axisymmetric = s.problem.geometry == FlowGeometry::axisymmetric;
  s.n2 = s.problem.mesh.node_count();
  s.n1 = s.problem.mesh.vertex_count;
  s.ndof = 2 * s.n2 + s.n1;
  s.setup_boundary();
  s.setup_pattern();
  s.assemble_stokes_jacobian();
}

NavierStokesSolver::~NavierStokesSolver() = default;
NavierStokesSolver::NavierStokesSolver(NavierStokesSolver&&) noexcept = default;
NavierStokesSolver& NavierStokesSolver::operator=(NavierStokesSolver&&) noexcept = default;

const NavierStokesProblem& NavierStokesSolver::problem() const { return impl_->problem; }
int NavierStokesSolver::velocity_dofs() const { return 2 * impl_->n2; }

std::vector<double> NavierStokesSolver::flux_error_contributions(
    const NavierStokesSolution& solution, const NavierStokesSolution& approximation, int tag,
    const meshes::QuadraticTriangleMesh& coarse, const meshes::RefinedTriangleMesh& refined) {
  Impl& s = *impl_;
  const Eigen::VectorXd u = s.unknowns_of(solution, "solution");
  const Eigen::VectorXd v = s.unknowns_of(approximation, "approximation");
  // dJ/dU of the flux J = int u . n (2 pi r) ds over the edges with `tag` (as boundary_flux).
  Eigen::VectorXd g = Eigen::VectorXd::Zero(s.ndof);
  const auto& m = s.problem.mesh;
  for_each_flux_weight(s.problem, tag, [&](int node, double wr, double wz) {
    g[s.dof_ur(node)] += wr;
    g[s.dof_uz(node)] += wz;
  });
  for (int i = 0; i < s.ndof; ++i)
    if (s.fixed[i]) g[i] = 0.0;
  // Adjoint of the midpoint Jacobian: R'((u + v)/2)^T z = dJ/dU.
  Eigen::VectorXd res;
  s.assemble(0.5 * (u + v), res, true);
  Eigen::VectorXd z = s.solve_adjoint(g);
  // z - I z: the coarse P2 nodes are the refined mesh's vertices (same numbers),
  // so I z takes z there and prolong_to_refined spreads it back.
  MICROCOMP_REQUIRE(coarse.node_count() <= s.n1 && coarse.vertex_count <= s.n1,
                    "flux_error_contributions", "the coarse mesh does not match the refined one");
  // The numbering of a uniform refinement; 1e-12 m is round-off against the
  // smallest element (a tenth of a micrometre).
  const auto same = [](double a, double b) { return std::abs(a - b) <= 1e-12; };
  for (int i = 0; i < coarse.node_count(); ++i)
    MICROCOMP_REQUIRE(
        same(coarse.nodes[i].x, m.nodes[i].x) && same(coarse.nodes[i].y, m.nodes[i].y),
        "flux_error_contributions",
        "coarse node " + std::to_string(i) + " is not vertex " + std::to_string(i) +
            " of the refined mesh (it must be the uniform refinement of coarse)");
  NavierStokesSolution zc;
  zc.velocity_r.resize(coarse.node_count());
  zc.velocity_z.resize(coarse.node_count());
  zc.pressure.resize(coarse.vertex_count);
  for (int i = 0; i < coarse.node_count(); ++i)
    zc.velocity_r[i] = z[s.dof_ur(i)], zc.velocity_z[i] = z[s.dof_uz(i)];
  for (int k = 0; k < coarse.vertex_count; ++k) zc.pressure[k] = z[s.dof_p(k)];
  const NavierStokesSolution iz = prolong_to_refined(coarse, refined, m, zc);
  for (int i = 0; i < s.n2; ++i)
    z[s.dof_ur(i)] -= iz.velocity_r[i], z[s.dof_uz(i)] -= iz.velocity_z[i];
  for (int k = 0; k < s.n1; ++k) z[s.dof_p(k)] -= iz.pressure[k];
  // J(u) - J(v) = -sum_i z_i R_i(v): each unknown's term shared equally by the
  // triangles around it (the assembled R_i is small where v is nearly right;
  // split element by element instead, its parts would be large and cancel).
  s.assemble(v, res, false);
  std::vector<int> sharing(s.ndof, 0);
  for (int t = 0; t < m.triangle_count(); ++t) {
    int dofs[15];
    s.local_dofs(t, dofs);
    for (int a : dofs) ++sharing[a];
  }
  std::vector<double> contributions(m.triangle_count(), 0.0);
  for (int t = 0; t < m.triangle_count(); ++t) {
    int dofs[15];
    s.local_dofs(t, dofs);
    for (int a : dofs)
      if (!s.fixed[a]) contributions[t] -= z[a] * res[a] / sharing[a];
  }
  return contributions;
}
int NavierStokesSolver::pressure_dofs() const { return impl_->n1; }
int NavierStokesSolver::last_newton_iterations() const { return impl_->last_newton_iterations; }

void NavierStokesSolver::set_boundary_conditions(std::vector<FlowBoundaryCondition> conditions) {
  Impl& s = *impl_;
  const std::vector<char> old_fixed = s.fixed;
  s.problem.boundary_conditions = std::move(conditions);
  s.problem.validate();
  s.setup_boundary();
  MICROCOMP_REQUIRE(s.fixed == old_fixed, "problem.boundary_conditions",
                    "new conditions must fix the same velocity components as the old ones");
}

NavierStokesSolution NavierStokesSolver::solve(const NavierStokesOptions& options,
                                               const NavierStokesSolution* initial_guess,
                                               const std::string& context) {
  options.validate();
  Impl& s = *impl_;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(s.ndof);
  if (initial_guess != nullptr) u = s.unknowns_of(*initial_guess, "initial_guess");
  for (int i = 0; i < s.ndof; ++i)
    if (s.fixed[i]) u[i] = s.fixed_value[i];

  const std::string what =
      "Newton iteration for steady Navier-Stokes" + (context.empty() ? "" : " at " + context);
  Eigen::VectorXd res, trial_res;
  s.assemble(u, res, true);
  double rnorm = s.residual_norm(res);
  const double r0 = std::max(rnorm, std::numeric_limits<double>::min());
  NavierStokesSolution sol;
  int it = 0;
  int factorisations = 0;
  bool have_factors = false;  // the LU holds a Jacobian of this solve
  int stalled = 0;            // line-search-damped iterations in a row
  const auto factorise = [&] {
    if (!s.lu.factorize(s.jacobian))
      throw SolverError(what, "iteration " + std::to_string(it) +
                                  ": UMFPACK factorisation failed (singular Jacobian), residual " +
                                  format_number(rnorm));
    have_factors = true;
    ++factorisations;
  };
  const auto solve_step = [&] {
    const Eigen::VectorXd rhs = -res;
    Eigen::VectorXd step = s.lu.solve(rhs);
    if (!step.allFinite())
      throw SolverError(what, "iteration " + std::to_string(it) +
                                  ": non-finite Newton step, residual " + format_number(rnorm));
    return step;
  };
  // The Newton step for the assembled J(u): on the LU held (of an earlier
  // Jacobian, e.g. the previous drop's) where BiCGSTAB meets the forcing term
  // on it, else by factorising J(u). Chord iterations want the factors of this
  // solve's start.
  double previous_rnorm = 0.0, forcing = 0.0;  // residual before u (0: u is the start); eta
  const auto newton_step = [&] {
    const bool held = options.reuse_factorisation ? have_factors : s.lu.has_factors();
    forcing = forcing_term(rnorm, previous_rnorm, forcing, options.max_forcing);
    if (options.krylov_iterations > 0 && held)
      if (std::optional<Eigen::VectorXd> step =
              s.krylov_step(res, options.krylov_iterations, forcing))
        return *std::move(step);
    factorise();
    return solve_step();
  };
  s.last_newton_iterations = 0;
  for (it = 1; it <= options.max_newton; ++it) {
    s.last_newton_iterations = it;
    bool chord = options.reuse_factorisation && have_factors;
    Eigen::VectorXd step = chord ? solve_step() : newton_step();
    Eigen::VectorXd trial;
    double trial_norm = 0.0;
    if (chord) {
      // A chord step is kept only if it halves the residual; otherwise the
      // Jacobian at u is factorised and the iteration is a Newton step.
      trial = u + step;
      s.assemble(trial, trial_res, false);  // chord: the Jacobian is not needed
      trial_norm = s.residual_norm(trial_res);
      if (!(std::isfinite(trial_norm) && trial_norm <= 0.5 * rnorm)) {
        s.assemble(u, res, true);
        step = newton_step();
        chord = false;
      }
    }
    // A full step below the tolerance: accept it without a line search (at
    // round-off the residual cannot decrease any more).
    if (s.small_update(u + step, step, 1.0, options.rel_tol)) {
      u += step;
      s.assemble(u, res, false);
      rnorm = s.residual_norm(res);
      break;
    }
    // The trial's Jacobian serves the next Newton step; chord iterations take a
    // chord step next (and assemble J at u again where it fails).
    const bool jacobian_next = !options.reuse_factorisation;
    double alpha = 1.0;
    for (int bt = 0; !chord; ++bt) {
      trial = u + alpha * step;
      s.assemble(trial, trial_res, jacobian_next);
      trial_norm = s.residual_norm(trial_res);
      if ((std::isfinite(trial_norm) && trial_norm <= (1.0 - 1e-4 * alpha) * rnorm) ||
          bt >= options.max_backtracks)
        break;
      alpha *= 0.5;
    }
    if (!std::isfinite(trial_norm))
      throw SolverError(what, "iteration " + std::to_string(it) + ": residual is not finite");
    double update = 0.0;
    const bool small = s.small_update(trial, step, alpha, options.rel_tol, &update);
    u.swap(trial);
    res.swap(trial_res);
    previous_rnorm = rnorm;
    rnorm = trial_norm;
    stalled = alpha <= 1.0 / 16.0 ? stalled + 1 : 0;
    if (stalled >= options.max_stalled_iterations)
      throw SolverError(
          what, "iteration " + std::to_string(it) + ": stalled, " + std::to_string(stalled) +
                    " iterations in a row with line-search steps <= 1/16; residual " +
                    format_number(rnorm) + " (" + format_number(rnorm / r0) + " of the first)");
    if (alpha == 1.0 && small) break;
    if (it == options.max_newton)
      throw SolverError(what, "iteration " + std::to_string(it) + " of " +
                                  std::to_string(options.max_newton) +
                                  " without convergence: residual " + format_number(rnorm) + " (" +
                                  format_number(rnorm / r0) + " of the first), update " +
                                  format_number(update) + " of max |u|");
  }
  sol = s.field_of(u);
  sol.newton_iterations = it;
  sol.factorisations = factorisations;
  sol.residual = rnorm / r0;
  sol.converged = true;
  sol.message = "converged in " + std::to_string(it) + " Newton iterations";
  return sol;
}

double boundary_flux(const NavierStokesProblem& problem, const NavierStokesSolution& solution,
                     int tag) {
  double flux = 0.0;
  for_each_flux_weight(problem, tag, [&](int node, double wr, double wz) {
    flux += wr * solution.velocity_r[node] + wz * solution.velocity_z[node];
  });
  return flux;
}

double mean_pressure(const NavierStokesProblem& problem, const NavierStokesSolution& solution,
                     int tag) {
  const auto& m = problem.mesh;
  double integral = 0.0, length = 0.0;
  for (const auto& edge : m.edges) {
    if (edge.tag != tag) continue;
    const double len =
        std::hypot(m.nodes[edge.b].x - m.nodes[edge.a].x, m.nodes[edge.b].y - m.nodes[edge.a].y);
    integral += 0.5 * len * (solution.pressure[edge.a] + solution.pressure[edge.b]);
    length += len;
  }
  MICROCOMP_REQUIRE(length > 0.0, "tag", "no edge has tag " + std::to_string(tag));
  return integral / length;
}

FlowErrorNorms flow_error_norms(
    const NavierStokesProblem& problem, const NavierStokesSolution& solution,
    const std::function<std::array<double, 2>(double, double)>& velocity,
    const std::function<double(double, double)>& pressure) {
  const auto& m = problem.mesh;
  const bool axi = problem.geometry == FlowGeometry::axisymmetric;
  double eu = 0, nu = 0, ep = 0, ep1 = 0, np = 0, np1 = 0, wsum = 0;
  for (int t = 0; t < m.triangle_count(); ++t) {
    const TriangleGeometry geo = triangle_geometry(m, t);
    const auto& tri = m.triangles[t];
    for (int q = 0; q < 7; ++q) {
      const auto& [l, n, dn, x, y, w, inv_r] = element_point(geo, q, axi);
      double ur = 0, uz = 0, p = 0;
      for (int a = 0; a < 6; ++a)
        ur += n[a] * solution.velocity_r[tri[a]], uz += n[a] * solution.velocity_z[tri[a]];
      for (int k = 0; k < 3; ++k) p += l[k] * solution.pressure[tri[k]];
      const std::array<double, 2> ue = velocity(x, y);
      const double pe = pressure(x, y);
      eu += w * ((ur - ue[0]) * (ur - ue[0]) + (uz - ue[1]) * (uz - ue[1]));
      nu += w * (ue[0] * ue[0] + ue[1] * ue[1]);
      ep += w * (p - pe) * (p - pe), ep1 += w * (p - pe);
      np += w * pe * pe, np1 += w * pe;
      wsum += w;
    }
  }
  FlowErrorNorms e;
  e.velocity_l2 = std::sqrt(eu);
  e.velocity_norm = std::sqrt(nu);
  e.pressure_l2 = std::sqrt(std::max(0.0, ep - ep1 * ep1 / wsum));
  e.pressure_norm = std::sqrt(std::max(0.0, np - np1 * np1 / wsum));
  return e;
}

NavierStokesSolution prolong_to_refined(const meshes::QuadraticTriangleMesh& coarse,
                                        const meshes::RefinedTriangleMesh& refined,
                                        const meshes::QuadraticTriangleMesh& fine,
                                        const NavierStokesSolution& solution) {
  MICROCOMP_REQUIRE(fine.triangle_count() == static_cast<int>(refined.parent.size()) &&
                        static_cast<int>(solution.velocity_r.size()) == coarse.node_count() &&
                        static_cast<int>(solution.pressure.size()) == coarse.vertex_count,
                    "prolongation", "the solution, the coarse and the refined mesh do not match");
  NavierStokesSolution out;
  out.converged = false;
  out.message = "prolonged from the coarse mesh";
  out.velocity_r.assign(fine.node_count(), 0.0);
  out.velocity_z.assign(fine.node_count(), 0.0);
  out.pressure.assign(fine.vertex_count, 0.0);
  std::vector<char> done(fine.node_count(), 0);
  for (int k = 0; k < fine.triangle_count(); ++k) {
    const auto& parent = coarse.triangles[refined.parent[k]];
    const meshes::TriangleGeometry g = meshes::triangle_geometry(
        coarse.nodes[parent[0]], coarse.nodes[parent[1]], coarse.nodes[parent[2]]);
    for (int node : fine.triangles[k]) {
      if (done[node] != 0) continue;
      done[node] = 1;
      const std::array<double, 3> L = g.area_coordinates(fine.nodes[node]);
      const meshes::P2Values N = meshes::p2_shape(L, g);
      for (int a = 0; a < 6; ++a) {
        out.velocity_r[node] += N.N[a] * solution.velocity_r[parent[a]];
        out.velocity_z[node] += N.N[a] * solution.velocity_z[parent[a]];
      }
      if (node < fine.vertex_count)
        for (int a = 0; a < 3; ++a) out.pressure[node] += L[a] * solution.pressure[parent[a]];
    }
  }
  return out;
}

std::vector<meshes::VtuField> flow_vtu_fields(const NavierStokesProblem& problem,
                                              const NavierStokesSolution& solution) {
  const auto& m = problem.mesh;
  meshes::VtuField vel{"velocity_m_s", 2, {}}, pres{"pressure_Pa", 1, {}};
  vel.values.resize(2 * m.nodes.size());
  pres.values.assign(m.nodes.size(), 0.0);
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    vel.values[2 * i] = solution.velocity_r[i], vel.values[2 * i + 1] = solution.velocity_z[i];
  for (int k = 0; k < m.vertex_count; ++k) pres.values[k] = solution.pressure[k];
  for (const auto& t : m.triangles) {
    pres.values[t[3]] = 0.5 * (solution.pressure[t[0]] + solution.pressure[t[1]]);
    pres.values[t[4]] = 0.5 * (solution.pressure[t[1]] + solution.pressure[t[2]]);
    pres.values[t[5]] = 0.5 * (solution.pressure[t[2]] + solution.pressure[t[0]]);
  }
  return {vel, pres};
}

}  // namespace microcomp::cfd
