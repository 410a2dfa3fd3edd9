// P1 finite elements for the 2-D Reynolds equation (see reynolds_2d.hpp).
#include "microcomp/cfd/reynolds_2d.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "microcomp/meshes/triangle_kernel.hpp"

namespace microcomp::cfd {

void PlanformReynoldsProblem::validate() const {
  MICROCOMP_REQUIRE(mesh.triangle_count() > 0, "reynolds2d.mesh", "is empty");
  MICROCOMP_REQUIRE(static_cast<bool>(gap_height) || !gap_height_at_vertices.empty(),
                    "reynolds2d.gap_height", "is not set (neither the function nor vertex values)");
  MICROCOMP_REQUIRE(gap_height_at_vertices.empty() ||
                        static_cast<int>(gap_height_at_vertices.size()) == mesh.vertex_count(),
                    "reynolds2d.gap_height",
                    "vertex values: " + std::to_string(gap_height_at_vertices.size()) + " for " +
                        std::to_string(mesh.vertex_count()) + " vertices");
  MICROCOMP_REQUIRE(gap_rate_at_vertices.empty() ||
                        static_cast<int>(gap_rate_at_vertices.size()) == mesh.vertex_count(),
                    "reynolds2d.gap_rate",
                    "vertex values: " + std::to_string(gap_rate_at_vertices.size()) + " for " +
                        std::to_string(mesh.vertex_count()) + " vertices");
  MICROCOMP_REQUIRE(!pressure_boundaries.empty(), "reynolds2d.pressure_boundaries",
                    "needs at least one (else p is defined up to a constant)");
  for (const auto& b : pressure_boundaries) {
    bool found = false;
    for (const auto& e : mesh.edges) found = found || (e.boundary && e.tag == b.tag);
    MICROCOMP_REQUIRE(found, "reynolds2d.pressure_boundaries",
                      "no boundary edge has tag " + std::to_string(b.tag));
  }
}

void PlanformReynoldsOptions::validate() const {
  MICROCOMP_REQUIRE(rel_tol > 0.0, "reynolds2d.options.rel_tol", "must be > 0");
  MICROCOMP_REQUIRE(max_newton >= 1, "reynolds2d.options.max_newton", "must be >= 1");
}

namespace {

// The degree-2 rule's three points (weights 1/3 each), exact for the P1 x P1
// products of the film equation.
const std::array<meshes::TrianglePoint, 3>& kRule = meshes::triangle_rule_degree2();

// Geometry and the gap at the 3 Gauss points of one triangle.
struct Element {
  std::array<int, 3> v;
  double area;
  double g[3][2];  // gradients of the barycentric functions
  double h[3];     // gap at the Gauss points, m
  double hdot[3];  // dh/dt at the Gauss points, m/s
};

// Constitutive law: rho(P) and c(P, h) = rho h^3 F / (12 mu) with derivatives in P.
struct Law {
  const physics::Gas& gas;
  bool compressible;
  bool slip;
  void eval(double P, double h, double& rho, double& drho, double& c, double& dc) const {
    const double h3 = h * h * h / (12.0 * gas.viscosity);
    if (!compressible) {
      rho = gas.density;
      drho = 0.0;
      c = rho * h3 * (slip ? 1.0 + 6.0 * gas.mean_free_path / h : 1.0);
      dc = 0.0;
      return;
    }
    const double s = gas.density / gas.ambient_pressure;
    rho = s * P;
    drho = s;
    // rho F = s (P + 6 lambda_amb p_amb / h) with lambda = lambda_amb p_amb / P.
    const double slip_p = slip ? 6.0 * gas.mean_free_path * gas.ambient_pressure / h : 0.0;
    c = s * (P + slip_p) * h3;
    dc = s * h3;
  }
};

// Residual R_i = int c grad p . grad phi_i + int rho dh/dt phi_i (the mass flow into
// the film at vertex i) and its Jacobian, at the gauge pressures p.
void assemble(const std::vector<Element>& elems, const Law& law, const Eigen::VectorXd& p,
              double p_ref, Eigen::VectorXd& R, Eigen::SparseMatrix<double>* J) {
  R.setZero(p.size());
  std::vector<Eigen::Triplet<double>> trip;
  if (J) trip.reserve(elems.size() * 9 * 2);
  for (const auto& e : elems) {
    const double pv[3] = {p[e.v[0]], p[e.v[1]], p[e.v[2]]};
    double gp[2] = {0, 0};
    for (int i = 0; i < 3; ++i)
      for (int d = 0; d < 2; ++d) gp[d] += pv[i] * e.g[i][d];
    double gg[3][3], gpg[3];
    for (int i = 0; i < 3; ++i) {
      gpg[i] = gp[0] * e.g[i][0] + gp[1] * e.g[i][1];
      for (int j = 0; j < 3; ++j) gg[i][j] = e.g[i][0] * e.g[j][0] + e.g[i][1] * e.g[j][1];
    }
    double jac[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int q = 0; q < 3; ++q) {
      const double w = e.area / 3.0;
      const double P =
          p_ref + kRule[q].L[0] * pv[0] + kRule[q].L[1] * pv[1] + kRule[q].L[2] * pv[2];
      double rho, drho, c, dc;
      law.eval(P, e.h[q], rho, drho, c, dc);
      for (int i = 0; i < 3; ++i) {
        R[e.v[i]] += w * (c * gpg[i] + rho * e.hdot[q] * kRule[q].L[i]);
        if (J)
          for (int j = 0; j < 3; ++j)
            jac[i][j] += w * (c * gg[i][j] + dc * kRule[q].L[j] * gpg[i] +
                              drho * e.hdot[q] * kRule[q].L[j] * kRule[q].L[i]);
      }
    }
    if (J)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) trip.emplace_back(e.v[i], e.v[j], jac[i][j]);
  }
  if (J) {
    J->resize(p.size(), p.size());
    J->setFromTriplets(trip.begin(), trip.end());
  }
}

// Restriction of J to the free vertices.
Eigen::SparseMatrix<double> reduce(const Eigen::SparseMatrix<double>& J,
                                   const std::vector<int>& free_index, int nf) {
  std::vector<Eigen::Triplet<double>> red;
  for (int col = 0; col < J.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(J, col); it; ++it) {
      const int r = free_index[it.row()], c = free_index[it.col()];
      if (r >= 0 && c >= 0) red.emplace_back(r, c, it.value());
    }
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(red.begin(), red.end());
  return A;
}

// Load, centre and moments of the P1 pressure in sol.pressure.
void load_and_moments(const meshes::TriangleMesh& m, const std::vector<Element>& elems,
                      PlanformReynoldsSolution& sol) {
  const auto& p = sol.pressure;
  double w = 0, mx = 0, my = 0;
  for (const auto& e : elems) {  // exact for linear p times linear x
    const meshes::Point2 a = m.vertices[e.v[0]], b = m.vertices[e.v[1]], c = m.vertices[e.v[2]];
    const double pa = p[e.v[0]], pb = p[e.v[1]], pc = p[e.v[2]];
    w += e.area * (pa + pb + pc) / 3.0;
    // int x p over a triangle = area/12 (sum x_i p_i + (sum x)(sum p))
    mx += e.area / 12.0 * (a.y * pa + b.y * pb + c.y * pc + (a.y + b.y + c.y) * (pa + pb + pc));
    my += e.area / 12.0 * (a.x * pa + b.x * pb + c.x * pc + (a.x + b.x + c.x) * (pa + pb + pc));
  }
  sol.load = w;
  sol.moment_x = mx;
  sol.moment_y = -my;
  sol.center_x = w != 0.0 ? my / w : 0.0;
  sol.center_y = w != 0.0 ? mx / w : 0.0;
}

// Triangle geometry (area, barycentric gradients) of every triangle; h, hdot unset.
std::vector<Element> element_geometry(const meshes::TriangleMesh& m) {
  std::vector<Element> elems(m.triangle_count());
  for (int t = 0; t < m.triangle_count(); ++t) {
    Element& el = elems[t];
    el.v = m.triangles[t];
    const meshes::TriangleGeometry g =
        meshes::triangle_geometry(m.vertices[el.v[0]], m.vertices[el.v[1]], m.vertices[el.v[2]]);
    el.area = g.area;
    for (int i = 0; i < 3; ++i) {
      el.g[i][0] = g.dLdx[i];
      el.g[i][1] = g.dLdy[i];
    }
    for (int q = 0; q < 3; ++q) el.h[q] = el.hdot[q] = 0.0;
  }
  return elems;
}

// Gap height and rate at the 3-point quadrature points of every element: from the
// vertex fields if given, else from the callbacks. @throws InputError for h <= 0.
void sample_gap(const PlanformReynoldsProblem& problem, std::vector<Element>& elems) {
  const auto& m = problem.mesh;
  for (int t = 0; t < m.triangle_count(); ++t) {
    Element& el = elems[t];
    const meshes::Point2 a = m.vertices[el.v[0]], b = m.vertices[el.v[1]], c = m.vertices[el.v[2]];
    for (int q = 0; q < 3; ++q) {  // 3-point rule (degree 2)
      const double x = kRule[q].L[0] * a.x + kRule[q].L[1] * b.x + kRule[q].L[2] * c.x;
      const double y = kRule[q].L[0] * a.y + kRule[q].L[1] * b.y + kRule[q].L[2] * c.y;
      const auto& hv = problem.gap_height_at_vertices;
      const auto& rv = problem.gap_rate_at_vertices;
      const double h = hv.empty() ? problem.gap_height(x, y)
                                  : kRule[q].L[0] * hv[el.v[0]] + kRule[q].L[1] * hv[el.v[1]] +
                                        kRule[q].L[2] * hv[el.v[2]];
      if (!(h > 0.0))
        throw InputError("reynolds2d.gap_height", "must be > 0 m, got " + std::to_string(h) +
                                                      " at (" + std::to_string(x) + ", " +
                                                      std::to_string(y) + ")");
      el.h[q] = h;
      el.hdot[q] = !rv.empty() ? kRule[q].L[0] * rv[el.v[0]] + kRule[q].L[1] * rv[el.v[1]] +
                                     kRule[q].L[2] * rv[el.v[2]]
                   : problem.gap_rate ? problem.gap_rate(x, y)
                                      : 0.0;
    }
  }
}

}  // namespace

PlanformReynoldsSolution solve_planform_reynolds(const PlanformReynoldsProblem& problem,
                                                 const physics::Gas& gas,
                                                 const PlanformReynoldsOptions& options) {
  problem.validate();
  gas.validate();
  options.validate();
  const bool compressible = options.gas_model == GasModel::isothermal_compressible;
  if (compressible)
    for (const auto& b : problem.pressure_boundaries)
      MICROCOMP_REQUIRE(b.pressure + gas.ambient_pressure > 0.0, "reynolds2d.pressure_boundaries",
                        "absolute pressure must be > 0 Pa for the compressible model, got " +
                            std::to_string(b.pressure + gas.ambient_pressure));
  const auto& m = problem.mesh;
  const int n = m.vertex_count();
  // Dirichlet vertices: which pressure boundary (index) fixes them.
  std::vector<int> fixed(n, -1);
  for (std::size_t b = 0; b < problem.pressure_boundaries.size(); ++b)
    for (const auto& e : m.edges)
      if (e.boundary && e.tag == problem.pressure_boundaries[b].tag)
        fixed[e.a] = fixed[e.b] = static_cast<int>(b);

  std::vector<Element> elems = element_geometry(m);
  sample_gap(problem, elems);

  std::vector<int> free_index(n, -1);
  int nf = 0;
  for (int i = 0; i < n; ++i)
    if (fixed[i] < 0) free_index[i] = nf++;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(n);  // gauge
  for (int i = 0; i < n; ++i)
    if (fixed[i] >= 0) p[i] = problem.pressure_boundaries[fixed[i]].pressure;
  const double p_amb = gas.ambient_pressure;
  Eigen::VectorXd R;
  Eigen::SparseMatrix<double> J;
  auto free_part = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd r(nf);
    for (int i = 0; i < n; ++i)
      if (free_index[i] >= 0) r[free_index[i]] = v[i];
    return r;
  };

  PlanformReynoldsSolution sol;
  // Linear (incompressible) step: exact for the incompressible model, the initial
  // guess of Newton for the compressible one. One Newton step from p = boundary values.
  const Law linear{gas, false, options.slip};
  if (nf > 0) {
    assemble(elems, linear, p, p_amb, R, &J);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(reduce(J, free_index, nf));
    if (ldlt.info() != Eigen::Success)
      throw SolverError("factorising the 2-D Reynolds system", std::to_string(nf) + " unknowns");
    const Eigen::VectorXd dp = ldlt.solve(-free_part(R));
    for (int i = 0; i < n; ++i)
      if (free_index[i] >= 0) p[i] += dp[free_index[i]];
  }
  const Law law{gas, compressible, options.slip};
  if (compressible && nf > 0) {
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    bool ok = false;
    int it = 0;
    double update = 0.0;
    while (it < options.max_newton) {
      ++it;
      assemble(elems, law, p, p_amb, R, &J);
      lu.compute(reduce(J, free_index, nf));
      if (lu.info() != Eigen::Success)
        throw SolverError(
            "factorising the 2-D compressible Reynolds Jacobian",
            "Newton iteration " + std::to_string(it) + ", " + std::to_string(nf) + " unknowns");
      const Eigen::VectorXd dp = lu.solve(-free_part(R));
      double pmax = 0.0;
      for (int i = 0; i < n; ++i) {
        if (free_index[i] >= 0) p[i] += dp[free_index[i]];
        pmax = std::max(pmax, std::abs(p[i] + p_amb));
      }
      update = dp.size() > 0 ? dp.cwiseAbs().maxCoeff() / pmax : 0.0;
      if (!std::isfinite(update) || (p.array() + p_amb).minCoeff() <= 0.0)
        throw SolverError("Newton iteration of the 2-D compressible Reynolds equation",
                          "iteration " + std::to_string(it) + ": relative update " +
                              format_number(update) +
                              " left a non-positive or non-finite absolute pressure");
      if (update < options.rel_tol) {
        ok = true;
        break;
      }
    }
    sol.newton_iterations = it;
    sol.newton_update = update;
    if (!ok)
      throw SolverError("Newton iteration of the 2-D compressible Reynolds equation",
                        "not converged after iteration " + std::to_string(it) +
                            ": relative update " + format_number(update) + " > rel_tol " +
                            format_number(options.rel_tol));
  }
  // Residual at the converged p: at a Dirichlet vertex, the mass flow into the film there
  // (the weak form tested with the hat function of that vertex).
  assemble(elems, law, p, p_amb, R, nullptr);
  sol.boundary_mass_inflow.assign(problem.pressure_boundaries.size(), 0.0);
  for (int i = 0; i < n; ++i)
    if (fixed[i] >= 0) sol.boundary_mass_inflow[fixed[i]] += R[i];
  sol.boundary_inflow.resize(sol.boundary_mass_inflow.size());
  for (std::size_t b = 0; b < sol.boundary_inflow.size(); ++b)
    sol.boundary_inflow[b] = sol.boundary_mass_inflow[b] / gas.density;
  sol.pressure.assign(p.data(), p.data() + n);
  load_and_moments(m, elems, sol);
  sol.converged = true;
  sol.message = "solved (" + std::to_string(nf) + " unknowns" +
                (compressible ? ", " + std::to_string(sol.newton_iterations) + " Newton iterations"
                              : std::string()) +
                ")";
  return sol;
}

}  // namespace microcomp::cfd

namespace microcomp::cfd {

struct PlanformReynoldsOperator::Impl {
  meshes::TriangleMesh mesh;
  std::vector<Element> elems;
  physics::Gas gas;
  bool slip = false;
  std::vector<int> tags;
  std::vector<int> fixed;       // pressure boundary index of each vertex, -1 = free
  std::vector<int> free_index;  // index among the free vertices, -1 = fixed
  int nf = 0;
  std::vector<double> areas;      // int N_i dA
  Eigen::SparseMatrix<double> M;  // int N_i N_j dA (all vertices)
  Eigen::SparseMatrix<double> K;  // int c grad N_i . grad N_j dA at the current gap
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool analysed = false;
  std::vector<double> gap;
};

PlanformReynoldsOperator::PlanformReynoldsOperator(const meshes::TriangleMesh& mesh,
                                                   std::vector<int> pressure_tags,
                                                   const physics::Gas& gas, bool slip)
    : impl_(std::make_unique<Impl>()) {
  MICROCOMP_REQUIRE(mesh.triangle_count() > 0, "reynolds2d.mesh", "is empty");
  MICROCOMP_REQUIRE(!pressure_tags.empty(), "reynolds2d.pressure_boundaries",
                    "needs at least one (else p is defined up to a constant)");
  gas.validate();
  for (int tag : pressure_tags) {
    bool found = false;
    for (const auto& e : mesh.edges) found = found || (e.boundary && e.tag == tag);
    MICROCOMP_REQUIRE(found, "reynolds2d.pressure_boundaries",
                      "no boundary edge has tag " + std::to_string(tag));
  }
  Impl& d = *impl_;
  d.mesh = mesh;
  d.elems = element_geometry(mesh);
  d.gas = gas;
  d.slip = slip;
  d.tags = std::move(pressure_tags);
  const int n = mesh.vertex_count();
  d.fixed.assign(n, -1);  // same rule as solve_planform_reynolds: the later boundary wins
  for (std::size_t b = 0; b < d.tags.size(); ++b)
    for (const auto& e : mesh.edges)
      if (e.boundary && e.tag == d.tags[b]) d.fixed[e.a] = d.fixed[e.b] = static_cast<int>(b);
  d.free_index.assign(n, -1);
  for (int i = 0; i < n; ++i)
    if (d.fixed[i] < 0) d.free_index[i] = d.nf++;
  d.areas.assign(n, 0.0);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(d.elems.size() * 9);
  for (const auto& e : d.elems) {
    for (int i = 0; i < 3; ++i) {
      d.areas[e.v[i]] += e.area / 3.0;
      // P1 mass matrix: int N_i N_j dA = area (1 + delta_ij) / 12
      for (int j = 0; j < 3; ++j)
        trip.emplace_back(e.v[i], e.v[j], e.area * (i == j ? 2.0 : 1.0) / 12.0);
    }
  }
  d.M.resize(n, n);
  d.M.setFromTriplets(trip.begin(), trip.end());
}

PlanformReynoldsOperator::~PlanformReynoldsOperator() = default;
PlanformReynoldsOperator::PlanformReynoldsOperator(PlanformReynoldsOperator&&) noexcept = default;
PlanformReynoldsOperator& PlanformReynoldsOperator::operator=(PlanformReynoldsOperator&&) noexcept =
    default;

int PlanformReynoldsOperator::vertex_count() const { return impl_->mesh.vertex_count(); }

const std::vector<double>& PlanformReynoldsOperator::vertex_areas() const { return impl_->areas; }

const std::vector<double>& PlanformReynoldsOperator::gap() const { return impl_->gap; }

std::vector<double> PlanformReynoldsOperator::mass_times(
    const std::vector<double>& vertex_values) const {
  const int n = vertex_count();
  MICROCOMP_REQUIRE(
      static_cast<int>(vertex_values.size()) == n, "reynolds2d.vertex_values",
      "size " + std::to_string(vertex_values.size()) + " for " + std::to_string(n) + " vertices");
  const Eigen::VectorXd r = impl_->M * Eigen::Map<const Eigen::VectorXd>(vertex_values.data(), n);
  return {r.data(), r.data() + n};
}

void PlanformReynoldsOperator::set_gap(const std::vector<double>& gap_at_vertices) {
  Impl& d = *impl_;
  const int n = vertex_count();
  MICROCOMP_REQUIRE(static_cast<int>(gap_at_vertices.size()) == n, "reynolds2d.gap_height",
                    "vertex values: " + std::to_string(gap_at_vertices.size()) + " for " +
                        std::to_string(n) + " vertices");
  for (int i = 0; i < n; ++i)
    if (!(gap_at_vertices[i] > 0.0) || !std::isfinite(gap_at_vertices[i]))
      throw InputError("reynolds2d.gap_height",
                       "must be > 0 m, got " + format_number(gap_at_vertices[i]) + " at vertex " +
                           std::to_string(i) + " (" + format_number(d.mesh.vertices[i].x) + ", " +
                           format_number(d.mesh.vertices[i].y) + ")");
  d.gap = gap_at_vertices;
  const Law law{d.gas, false, d.slip};
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(d.elems.size() * 9);
  for (const auto& e : d.elems) {
    // c at the 3 Gauss points from the P1 gap; k_ij = sum_q (A/3) c_q grad N_i . grad N_j
    double csum = 0.0;
    for (int q = 0; q < 3; ++q) {
      const double h = kRule[q].L[0] * d.gap[e.v[0]] + kRule[q].L[1] * d.gap[e.v[1]] +
                       kRule[q].L[2] * d.gap[e.v[2]];
      double rho, drho, c, dc;
      law.eval(0.0, h, rho, drho, c, dc);
      csum += c;
    }
    const double w = e.area / 3.0 * csum;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        trip.emplace_back(e.v[i], e.v[j], w * (e.g[i][0] * e.g[j][0] + e.g[i][1] * e.g[j][1]));
  }
  d.K.resize(n, n);
  d.K.setFromTriplets(trip.begin(), trip.end());
  if (d.nf == 0) return;
  const Eigen::SparseMatrix<double> A = reduce(d.K, d.free_index, d.nf);
  if (!d.analysed) {  // the pattern does not depend on the gap: analyse it once
    d.ldlt.analyzePattern(A);
    d.analysed = true;
  }
  d.ldlt.factorize(A);
  if (d.ldlt.info() != Eigen::Success)
    throw SolverError("factorising the 2-D Reynolds operator",
                      std::to_string(d.nf) + " unknowns, min gap " +
                          format_number(*std::min_element(d.gap.begin(), d.gap.end())) + " m");
}

PlanformReynoldsSolution PlanformReynoldsOperator::solve(
    const std::vector<double>& boundary_pressures,
    const std::vector<double>& gap_rate_at_vertices) const {
  const Impl& d = *impl_;
  const int n = vertex_count();
  if (d.gap.empty())
    throw SolverError("solving the 2-D Reynolds operator", "set_gap was not called");
  MICROCOMP_REQUIRE(boundary_pressures.size() == d.tags.size(), "reynolds2d.pressure_boundaries",
                    std::to_string(boundary_pressures.size()) + " pressures for " +
                        std::to_string(d.tags.size()) + " boundaries");
  MICROCOMP_REQUIRE(
      gap_rate_at_vertices.empty() || static_cast<int>(gap_rate_at_vertices.size()) == n,
      "reynolds2d.gap_rate",
      "vertex values: " + std::to_string(gap_rate_at_vertices.size()) + " for " +
          std::to_string(n) + " vertices");
  Eigen::VectorXd p = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i)
    if (d.fixed[i] >= 0) p[i] = boundary_pressures[d.fixed[i]];
  // Squeeze source: rho int N_i dh/dt dA = rho (M hdot)_i (exact for P1 hdot)
  Eigen::VectorXd src = Eigen::VectorXd::Zero(n);
  if (!gap_rate_at_vertices.empty())
    src = d.gas.density * (d.M * Eigen::Map<const Eigen::VectorXd>(gap_rate_at_vertices.data(), n));
  if (d.nf > 0) {
    const Eigen::VectorXd r0 = d.K * p + src;  // residual with p_free = 0
    Eigen::VectorXd rhs(d.nf);
    for (int i = 0; i < n; ++i)
      if (d.free_index[i] >= 0) rhs[d.free_index[i]] = -r0[i];
    const Eigen::VectorXd pf = d.ldlt.solve(rhs);
    for (int i = 0; i < n; ++i)
      if (d.free_index[i] >= 0) p[i] = pf[d.free_index[i]];
  }
  // Mass flow into the film at the Dirichlet vertices: the residual there.
  const Eigen::VectorXd R = d.K * p + src;
  PlanformReynoldsSolution sol;
  sol.boundary_mass_inflow.assign(d.tags.size(), 0.0);
  for (int i = 0; i < n; ++i)
    if (d.fixed[i] >= 0) sol.boundary_mass_inflow[d.fixed[i]] += R[i];
  sol.boundary_inflow.resize(d.tags.size());
  for (std::size_t b = 0; b < d.tags.size(); ++b)
    sol.boundary_inflow[b] = sol.boundary_mass_inflow[b] / d.gas.density;
  sol.pressure.assign(p.data(), p.data() + n);
  load_and_moments(d.mesh, d.elems, sol);
  sol.converged = true;
  sol.message = "solved (" + std::to_string(d.nf) + " unknowns, factorisation reused)";
  return sol;
}

}  // namespace microcomp::cfd
