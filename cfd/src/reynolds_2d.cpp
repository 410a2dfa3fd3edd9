// P1 finite elements for the 2-D Reynolds equation (see reynolds_2d.hpp).
#include "microcomp/cfd/reynolds_2d.hpp"

#include <Eigen/Sparse>
#include <cmath>
#include <string>
#include <vector>

#include "microcomp/core/errors.hpp"

namespace microcomp::cfd {

void PlanformReynoldsProblem::validate() const {
  require(mesh.triangle_count() > 0, "reynolds2d.mesh", "is empty");
  require(static_cast<bool>(gap_height), "reynolds2d.gap_height", "is not set");
  require(!pressure_boundaries.empty(), "reynolds2d.pressure_boundaries",
          "needs at least one (else p is defined up to a constant)");
  for (const auto& b : pressure_boundaries) {
    bool found = false;
    for (const auto& e : mesh.edges) found = found || (e.boundary && e.tag == b.tag);
    require(found, "reynolds2d.pressure_boundaries",
            "no boundary edge has tag " + std::to_string(b.tag));
  }
}

PlanformReynoldsSolution solve_planform_reynolds(const PlanformReynoldsProblem& problem,
                                                 const GasProperties& gas) {
  problem.validate();
  validate(gas);
  const auto& m = problem.mesh;
  const int n = m.vertex_count();
  // Dirichlet vertices: which pressure boundary (index) fixes them.
  std::vector<int> fixed(n, -1);
  for (std::size_t b = 0; b < problem.pressure_boundaries.size(); ++b)
    for (const auto& e : m.edges)
      if (e.boundary && e.tag == problem.pressure_boundaries[b].tag)
        fixed[e.a] = fixed[e.b] = static_cast<int>(b);

  // Full (unconstrained) stiffness K and load f: K p = f with
  // K_ij = int k grad phi_i . grad phi_j, f_i = - int dh/dt phi_i, k = h^3 / (12 mu).
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  const double l3[3][3] = {
      {2.0 / 3, 1.0 / 6, 1.0 / 6}, {1.0 / 6, 2.0 / 3, 1.0 / 6}, {1.0 / 6, 1.0 / 6, 2.0 / 3}};
  for (int t = 0; t < m.triangle_count(); ++t) {
    const auto& v = m.triangles[t];
    const meshes::Point2 a = m.vertices[v[0]], b = m.vertices[v[1]], c = m.vertices[v[2]];
    const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    const double area = 0.5 * det;
    const double g[3][2] = {{(b.y - c.y) / det, (c.x - b.x) / det},
                            {(c.y - a.y) / det, (a.x - c.x) / det},
                            {(a.y - b.y) / det, (b.x - a.x) / det}};
    double k = 0.0, rate[3] = {0, 0, 0};
    for (int q = 0; q < 3; ++q) {  // 3-point rule (degree 2)
      const double x = l3[q][0] * a.x + l3[q][1] * b.x + l3[q][2] * c.x;
      const double y = l3[q][0] * a.y + l3[q][1] * b.y + l3[q][2] * c.y;
      const double h = problem.gap_height(x, y);
      if (!(h > 0.0))
        throw InputError("reynolds2d.gap_height", "must be > 0 m, got " + std::to_string(h) +
                                                      " at (" + std::to_string(x) + ", " +
                                                      std::to_string(y) + ")");
      k += h * h * h / (12.0 * gas.viscosity) / 3.0;
      const double hdot = problem.gap_rate ? problem.gap_rate(x, y) : 0.0;
      for (int i = 0; i < 3; ++i) rate[i] += hdot * l3[q][i] / 3.0;
    }
    for (int i = 0; i < 3; ++i) {
      f[v[i]] -= area * rate[i];  // - int dh/dt phi_i
      for (int j = 0; j < 3; ++j)
        trip.emplace_back(v[i], v[j], area * k * (g[i][0] * g[j][0] + g[i][1] * g[j][1]));
    }
  }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(trip.begin(), trip.end());

  // Reduced system on the free vertices.
  std::vector<int> free_index(n, -1);
  int nf = 0;
  for (int i = 0; i < n; ++i)
    if (fixed[i] < 0) free_index[i] = nf++;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i)
    if (fixed[i] >= 0) p[i] = problem.pressure_boundaries[fixed[i]].pressure;
  std::vector<Eigen::Triplet<double>> red;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf);
  for (int i = 0; i < n; ++i)
    if (free_index[i] >= 0) rhs[free_index[i]] = f[i];
  for (int col = 0; col < K.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it) {
      const int r = static_cast<int>(it.row()), c = static_cast<int>(it.col());
      if (free_index[r] < 0) continue;
      if (free_index[c] >= 0)
        red.emplace_back(free_index[r], free_index[c], it.value());
      else
        rhs[free_index[r]] -= it.value() * p[c];
    }
  PlanformReynoldsSolution sol;
  if (nf > 0) {
    Eigen::SparseMatrix<double> A(nf, nf);
    A.setFromTriplets(red.begin(), red.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    if (ldlt.info() != Eigen::Success)
      throw SolverError("factorising the 2-D Reynolds system", std::to_string(nf) + " unknowns");
    const Eigen::VectorXd x = ldlt.solve(rhs);
    for (int i = 0; i < n; ++i)
      if (free_index[i] >= 0) p[i] = x[free_index[i]];
  }
  // Nodal reactions r = K p - f: at a Dirichlet vertex, the volume flow into the film there.
  const Eigen::VectorXd reaction = K * p - f;
  sol.boundary_inflow.assign(problem.pressure_boundaries.size(), 0.0);
  for (int i = 0; i < n; ++i)
    if (fixed[i] >= 0) sol.boundary_inflow[fixed[i]] += reaction[i];
  double w = 0, mx = 0, my = 0;
  for (int t = 0; t < m.triangle_count(); ++t) {  // exact for linear p times linear x
    const auto& v = m.triangles[t];
    const meshes::Point2 a = m.vertices[v[0]], b = m.vertices[v[1]], c = m.vertices[v[2]];
    const double area = 0.5 * ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
    const double pa = p[v[0]], pb = p[v[1]], pc = p[v[2]];
    w += area * (pa + pb + pc) / 3.0;
    // int x p over a triangle = area/12 (sum x_i p_i + (sum x)(sum p))
    mx += area / 12.0 * (a.y * pa + b.y * pb + c.y * pc + (a.y + b.y + c.y) * (pa + pb + pc));
    my += area / 12.0 * (a.x * pa + b.x * pb + c.x * pc + (a.x + b.x + c.x) * (pa + pb + pc));
  }
  sol.pressure.assign(p.data(), p.data() + n);
  sol.load = w;
  sol.moment_x = mx;
  sol.moment_y = -my;
  sol.center_x = w != 0.0 ? my / w : 0.0;
  sol.center_y = w != 0.0 ? mx / w : 0.0;
  sol.converged = true;
  sol.message = "solved (" + std::to_string(nf) + " unknowns)";
  return sol;
}

}  // namespace microcomp::cfd
