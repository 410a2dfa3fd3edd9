#include "microcomp/fem/extruded_solid.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "dof_numbering.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/meshes/triangle_kernel.hpp"
#include "shift_invert_modes.hpp"

namespace microcomp::fem {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Factor = Eigen::CholmodDecomposition<SpMat, Eigen::Lower>;
using Triplets = std::vector<Eigen::Triplet<double>>;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

using meshes::P2Values;
using meshes::TriangleGeometry;
using meshes::TrianglePoint;

// 3-point Gauss on [-1, 1]: exact to degree 5.
constexpr std::array<double, 3> kGaussX = {-0.774596669241483377, 0.0, 0.774596669241483377};
constexpr std::array<double, 3> kGaussW = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

std::array<double, 3> line_shape(double z) {
  return {0.5 * z * (z - 1.0), 1.0 - z * z, 0.5 * z * (z + 1.0)};
}
std::array<double, 3> line_slope(double z) { return {z - 0.5, -2.0 * z, z + 0.5}; }

TriangleGeometry triangle_geometry(const meshes::QuadraticTriangleMesh& q, int e) {
  const auto& t = q.triangles[e];
  return meshes::triangle_geometry(q.nodes[t[0]], q.nodes[t[1]], q.nodes[t[2]]);
}

}  // namespace

SolidFaceSupport SolidFaceSupport::clamped(int edge_tag) {
  SolidFaceSupport s;
  s.edge_tag = edge_tag;
  s.displacement = {0.0, 0.0, 0.0};
  return s;
}

void ExtrudedSolidModel::validate() const {
  MICROCOMP_REQUIRE(std::isfinite(thickness) && thickness > 0.0, "solid.thickness",
                    "must be > 0 m");
  MICROCOMP_REQUIRE(layers >= 1 && layers <= 64, "solid.layers", "must be between 1 and 64");
  MICROCOMP_REQUIRE(std::isfinite(material.youngs_modulus) && material.youngs_modulus > 0.0,
                    "solid.material.youngs_modulus", "must be > 0 Pa");
  MICROCOMP_REQUIRE(std::isfinite(material.poisson_ratio) && material.poisson_ratio > -1.0 &&
                        material.poisson_ratio < 0.5,
                    "solid.material.poisson_ratio", "must be in (-1, 0.5)");
  MICROCOMP_REQUIRE(std::isfinite(material.density) && material.density >= 0.0,
                    "solid.material.density", "must be >= 0 kg/m^3");
  MICROCOMP_REQUIRE(planform.triangle_count() >= 1, "solid.planform",
                    "needs at least one triangle");
  for (int e = 0; e < planform.triangle_count(); ++e) {
    const auto& t = planform.triangles[e];
    const auto& p = planform.vertices;
    const double area = meshes::triangle_geometry(p[t[0]], p[t[1]], p[t[2]]).area;
    MICROCOMP_REQUIRE(area > 0.0, "solid.planform",
                      "triangle " + std::to_string(e) + " is clockwise or degenerate");
  }
  MICROCOMP_REQUIRE(!supports.empty(), "solid.supports",
                    "needs at least one support (a free solid moves)");
  for (std::size_t i = 0; i < supports.size(); ++i) {
    const bool found = std::any_of(planform.edges.begin(), planform.edges.end(),
                                   [&](const auto& e) { return e.tag == supports[i].edge_tag; });
    MICROCOMP_REQUIRE(found, "solid.supports[" + std::to_string(i) + "].edge_tag",
                      "no planform edge has tag " + std::to_string(supports[i].edge_tag));
  }
}

struct ExtrudedSolid::Impl {
  ExtrudedSolidModel model;
  meshes::QuadraticTriangleMesh quadratic;
  std::vector<TriangleGeometry> geometry;
  int levels = 0;
  int full_dofs = 0;
  std::vector<int> free_index, full_index;
  Eigen::VectorXd prescribed;         // full DOFs: prescribed values (0 on free DOFs)
  SpMat K, M;                         // free DOFs
  SpMat K_fc;                         // free rows, prescribed columns (compact numbering)
  Eigen::VectorXd prescribed_values;  // the prescribed DOFs' values, compact numbering
  Factor factor;

  int planform_nodes() const { return quadratic.node_count(); }
  int full_dof(int level, int node, int component) const {
    return 3 * (level * planform_nodes() + node) + component;
  }
  double layer_height() const { return model.thickness / model.layers; }

  void number_dofs();
  void assemble();
  // Calls f(triangle, P2 values, weight = w_q A) at every quadrature point of the
  // triangles of `regions`; every region must have a triangle.
  template <class F>
  void each_face_point(const std::vector<int>& regions, F&& f) const;
  SpMat free_pattern() const;
  void element_matrices(int e, Eigen::Matrix<double, 54, 54>& k,
                        Eigen::Matrix<double, 54, 54>& m) const;
  std::array<int, 54> element_dofs(int e, int layer) const;
  Eigen::VectorXd restrict_to_free(const Eigen::VectorXd& full) const {
    Eigen::VectorXd f(static_cast<Eigen::Index>(full_index.size()));
    for (std::size_t i = 0; i < full_index.size(); ++i) f(i) = full(full_index[i]);
    return f;
  }
};

void ExtrudedSolid::Impl::number_dofs() {
  full_dofs = 3 * levels * planform_nodes();
  std::vector<char> fixed(full_dofs, 0);
  prescribed = Eigen::VectorXd::Zero(full_dofs);
  for (const SolidFaceSupport& s : model.supports) {
    for (const auto& edge : quadratic.edges) {
      if (edge.tag != s.edge_tag) continue;
      for (int node : {edge.a, edge.mid, edge.b}) {
        for (int l = 0; l < levels; ++l) {
          for (int c = 0; c < 3; ++c) {
            if (!s.displacement[c]) continue;
            fixed[full_dof(l, node, c)] = 1;
            prescribed(full_dof(l, node, c)) = *s.displacement[c];
          }
        }
      }
    }
  }
  detail::number_free_dofs(fixed, free_index, full_index);
}

std::array<int, 54> ExtrudedSolid::Impl::element_dofs(int e, int layer) const {
  std::array<int, 54> d{};
  const auto& t = quadratic.triangles[e];
  for (int j = 0; j < 3; ++j)
    for (int a = 0; a < 6; ++a)
      for (int c = 0; c < 3; ++c) d[3 * (6 * j + a) + c] = full_dof(2 * layer + j, t[a], c);
  return d;
}

// Element stiffness and mass of one wedge (layer height h): K and M of the header,
// local DOF 3 (6 j + a) + c for triangle node a, layer level j, component c.
void ExtrudedSolid::Impl::element_matrices(int e, Eigen::Matrix<double, 54, 54>& k,
                                           Eigen::Matrix<double, 54, 54>& m) const {
  const SolidMaterial& mat = model.material;
  const double nu = mat.poisson_ratio, E = mat.youngs_modulus;
  const double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), mu = E / (2.0 * (1.0 + nu));
  const TriangleGeometry& g = geometry[e];
  const double h = layer_height();
  k.setZero();
  Eigen::Matrix<double, 18, 18> scalar_mass = Eigen::Matrix<double, 18, 18>::Zero();
  Eigen::Matrix<double, 3, 18> grad;
  Eigen::Matrix<double, 18, 1> N;
  for (const TrianglePoint& tp : meshes::triangle_rule_degree5()) {
    const P2Values t = meshes::p2_shape(tp.L, g);
    for (int qz = 0; qz < 3; ++qz) {
      const std::array<double, 3> Q = line_shape(kGaussX[qz]), dQ = line_slope(kGaussX[qz]);
      const double weight = tp.w * g.area * kGaussW[qz] * 0.5 * h;  // dV = A dL (h / 2) dzeta
      for (int j = 0; j < 3; ++j) {
        for (int a = 0; a < 6; ++a) {
          const int n = 6 * j + a;
          N(n) = t.N[a] * Q[j];
          grad(0, n) = t.dx[a] * Q[j];
          grad(1, n) = t.dy[a] * Q[j];
          grad(2, n) = t.N[a] * dQ[j] * 2.0 / h;
        }
      }
      const Eigen::Matrix<double, 18, 18> dot = grad.transpose() * grad;
      for (int b = 0; b < 18; ++b) {
        for (int a = 0; a < 18; ++a) {
          for (int i = 0; i < 3; ++i) {
            for (int jc = 0; jc < 3; ++jc) {
              double v = lambda * grad(i, a) * grad(jc, b) + mu * grad(jc, a) * grad(i, b);
              if (i == jc) v += mu * dot(a, b);
              k(3 * a + i, 3 * b + jc) += weight * v;
            }
          }
        }
      }
      scalar_mass.noalias() += (weight * mat.density) * (N * N.transpose());
    }
  }
  m.setZero();
  for (int b = 0; b < 18; ++b)
    for (int a = 0; a < 18; ++a)
      for (int c = 0; c < 3; ++c) m(3 * a + c, 3 * b + c) = scalar_mass(a, b);
}

void ExtrudedSolid::Impl::assemble() {
  const Eigen::Index n = static_cast<Eigen::Index>(full_index.size());
  const int prescribed_count = full_dofs - static_cast<int>(n);
  std::vector<int> prescribed_index(full_dofs, -1);
  int next = 0;
  for (int i = 0; i < full_dofs; ++i)
    if (free_index[i] < 0) prescribed_index[i] = next++;
  K = free_pattern();
  M = K;
  Triplets tc;
  const int* outer = K.outerIndexPtr();
  const int* inner = K.innerIndexPtr();
  double* kv = K.valuePtr();
  double* mv = M.valuePtr();
  Eigen::Matrix<double, 54, 54> ke, me;
  for (int e = 0; e < quadratic.triangle_count(); ++e) {
    // Every layer of one triangle has the same element matrices.
    element_matrices(e, ke, me);
    for (int layer = 0; layer < model.layers; ++layer) {
      const std::array<int, 54> dofs = element_dofs(e, layer);
      for (int b = 0; b < 54; ++b) {
        const int cb = free_index[dofs[b]];
        const int* first = cb >= 0 ? inner + outer[cb] : nullptr;
        const int* last = cb >= 0 ? inner + outer[cb + 1] : nullptr;
        for (int a = 0; a < 54; ++a) {
          const int ra = free_index[dofs[a]];
          if (ra < 0) continue;
          if (cb >= 0) {
            const std::ptrdiff_t at = std::lower_bound(first, last, ra) - inner;
            kv[at] += ke(a, b);
            mv[at] += me(a, b);
          } else {
            tc.emplace_back(ra, prescribed_index[dofs[b]], ke(a, b));
          }
        }
      }
    }
  }
  K_fc.resize(n, prescribed_count);
  K_fc.setFromTriplets(tc.begin(), tc.end());
  prescribed_values.resize(prescribed_count);
  for (int i = 0; i < full_dofs; ++i)
    if (prescribed_index[i] >= 0) prescribed_values(prescribed_index[i]) = prescribed(i);
}

// Compressed-column pattern of the free-DOF couplings (values zero), from the node
// adjacency: planform nodes sharing a triangle, levels sharing a layer. Shared by K
// and M; element entries are then added in place, which keeps memory at the
// matrix's own size instead of 54^2 triplets per element.
SpMat ExtrudedSolid::Impl::free_pattern() const {
  const Impl& d = *this;
  const int P = d.planform_nodes();
  std::vector<std::vector<int>> planform_adjacent(P);
  for (const auto& t : d.quadratic.triangles)
    for (int a : t)
      for (int b : t) planform_adjacent[a].push_back(b);
  for (auto& list : planform_adjacent) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  // Levels coupled to level l: those of the layers it belongs to.
  auto level_range = [&](int l) {
    const int lo = l % 2 == 0 ? std::max(0, l - 2) : l - 1;
    const int hi = l % 2 == 0 ? std::min(d.levels - 1, l + 2) : l + 1;
    return std::pair{lo, hi};
  };
  const Eigen::Index n = static_cast<Eigen::Index>(d.full_index.size());
  std::vector<int> outer(n + 1, 0);
  std::vector<int> inner;
  // Rows of a column: free DOFs of the adjacent nodes, ascending (the node id
  // l * P + j grows with l, then j; free numbering is monotone in the full DOF).
  auto rows_of = [&](int level, int node, std::vector<int>& rows) {
    rows.clear();
    const auto [lo, hi] = level_range(level);
    for (int l = lo; l <= hi; ++l)
      for (int j : planform_adjacent[node])
        for (int c = 0; c < 3; ++c) {
          const int f = d.free_index[d.full_dof(l, j, c)];
          if (f >= 0) rows.push_back(f);
        }
  };
  std::vector<int> rows;
  for (Eigen::Index col = 0; col < n; ++col) {
    const int full = d.full_index[col];
    const int node = full / 3;
    if (col == 0 || d.full_index[col - 1] / 3 != node) rows_of(node / P, node % P, rows);
    inner.insert(inner.end(), rows.begin(), rows.end());
    outer[col + 1] = static_cast<int>(inner.size());
  }
  SpMat A(n, n);
  A.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), A.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), A.innerIndexPtr());
  std::fill(A.valuePtr(), A.valuePtr() + inner.size(), 0.0);
  return A;
}

ExtrudedSolid::ExtrudedSolid(const ExtrudedSolidModel& model) : impl_(std::make_unique<Impl>()) {
  model.validate();
  Impl& d = *impl_;
  d.model = model;
  d.quadratic = meshes::make_quadratic(model.planform);
  d.levels = 2 * model.layers + 1;
  for (int e = 0; e < d.quadratic.triangle_count(); ++e)
    d.geometry.push_back(triangle_geometry(d.quadratic, e));
  d.number_dofs();
  MICROCOMP_REQUIRE(!d.full_index.empty(), "solid.supports",
                    "hold every DOF: nothing is left to solve");
  d.assemble();
  d.factor.compute(d.K);
  if (d.factor.info() != Eigen::Success) {
    throw SolverError("CHOLMOD factorisation of the solid stiffness K",
                      std::to_string(d.K.rows()) +
                          " free DOFs: K is not positive definite (a part held by no support?)");
  }
}

ExtrudedSolid::~ExtrudedSolid() = default;
ExtrudedSolid::ExtrudedSolid(ExtrudedSolid&&) noexcept = default;
ExtrudedSolid& ExtrudedSolid::operator=(ExtrudedSolid&&) noexcept = default;

const ExtrudedSolidModel& ExtrudedSolid::model() const { return impl_->model; }
const meshes::QuadraticTriangleMesh& ExtrudedSolid::planform() const { return impl_->quadratic; }
int ExtrudedSolid::levels() const { return impl_->levels; }
int ExtrudedSolid::dof_count() const { return static_cast<int>(impl_->full_index.size()); }

Eigen::Vector3d ExtrudedSolid::node_position(int level, int planform_node) const {
  const meshes::Point2 p = impl_->quadratic.nodes.at(planform_node);
  return {p.x, p.y, impl_->model.thickness * level / (impl_->levels - 1)};
}

template <class F>
void ExtrudedSolid::Impl::each_face_point(const std::vector<int>& regions, F&& f) const {
  std::set<int> seen;
  for (int e = 0; e < quadratic.triangle_count(); ++e) {
    const int region = quadratic.triangle_region[e];
    if (std::find(regions.begin(), regions.end(), region) == regions.end()) continue;
    seen.insert(region);
    const TriangleGeometry& g = geometry[e];
    for (const TrianglePoint& tp : meshes::triangle_rule_degree5())
      f(e, tp, meshes::p2_shape(tp.L, g), tp.w * g.area);
  }
  for (int r : regions)
    MICROCOMP_REQUIRE(seen.count(r) > 0, "load.regions",
                      "region " + std::to_string(r) + " has no triangle");
}

Eigen::VectorXd ExtrudedSolid::face_load(const std::vector<int>& regions, Face face,
                                         const Traction& traction) const {
  const Impl& d = *impl_;
  Eigen::VectorXd full = Eigen::VectorXd::Zero(d.full_dofs);
  const int level = face == Face::bottom ? 0 : d.levels - 1;
  const double z = face == Face::bottom ? 0.0 : d.model.thickness;
  d.each_face_point(regions, [&](int e, const TrianglePoint&, const P2Values& v, double weight) {
    const auto& t = d.quadratic.triangles[e];
    Eigen::Vector3d x(0.0, 0.0, z);
    for (int a = 0; a < 6; ++a) {
      x.x() += v.N[a] * d.quadratic.nodes[t[a]].x;
      x.y() += v.N[a] * d.quadratic.nodes[t[a]].y;
    }
    const Eigen::Vector3d tr = traction(x);
    for (int a = 0; a < 6; ++a)
      for (int c = 0; c < 3; ++c) full(d.full_dof(level, t[a], c)) += weight * v.N[a] * tr(c);
  });
  return d.restrict_to_free(full);
}

Eigen::SparseMatrix<double> ExtrudedSolid::pressure_load_matrix(const std::vector<int>& regions,
                                                                Face face) const {
  const Impl& d = *impl_;
  const int level = face == Face::bottom ? 0 : d.levels - 1;
  Triplets entries;
  // L_(a, i) = int_T N_a (P2) lambda_i (P1) dA, degree 3: exact with the degree-5 rule.
  d.each_face_point(regions, [&](int e, const TrianglePoint& tp, const P2Values& v, double weight) {
    const auto& t = d.quadratic.triangles[e];
    for (int a = 0; a < 6; ++a) {
      const int row = d.free_index[d.full_dof(level, t[a], 2)];
      if (row < 0) continue;
      for (int i = 0; i < 3; ++i) entries.emplace_back(row, t[i], weight * v.N[a] * tp.L[i]);
    }
  });
  SpMat L(dof_count(), d.quadratic.vertex_count);
  L.setFromTriplets(entries.begin(), entries.end());
  return L;
}

Eigen::VectorXd ExtrudedSolid::side_load(int edge_tag, const Traction& traction) const {
  const Impl& d = *impl_;
  Eigen::VectorXd full = Eigen::VectorXd::Zero(d.full_dofs);
  const double h = d.layer_height();
  bool found = false;
  for (const auto& edge : d.quadratic.edges) {
    if (edge.tag != edge_tag) continue;
    found = true;
    const meshes::Point2 a = d.quadratic.nodes[edge.a], b = d.quadratic.nodes[edge.b];
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    const std::array<int, 3> nodes = {edge.a, edge.mid, edge.b};  // s = -1, 0, +1
    for (int layer = 0; layer < d.model.layers; ++layer) {
      for (int qs = 0; qs < 3; ++qs) {
        const double s = kGaussX[qs];
        // Quadratic along the edge: ends at s = -1 and +1, mid-side at 0.
        const std::array<double, 3> S = {0.5 * s * (s - 1.0), 1.0 - s * s, 0.5 * s * (s + 1.0)};
        const double xs = a.x + 0.5 * (s + 1.0) * (b.x - a.x);
        const double ys = a.y + 0.5 * (s + 1.0) * (b.y - a.y);
        for (int qz = 0; qz < 3; ++qz) {
          const std::array<double, 3> Q = line_shape(kGaussX[qz]);
          const double zq = h * (layer + 0.5 * (kGaussX[qz] + 1.0));
          const Eigen::Vector3d tr = traction({xs, ys, zq});
          const double weight = kGaussW[qs] * kGaussW[qz] * 0.25 * length * h;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
              for (int c = 0; c < 3; ++c)
                full(d.full_dof(2 * layer + j, nodes[i], c)) += weight * S[i] * Q[j] * tr(c);
        }
      }
    }
  }
  MICROCOMP_REQUIRE(found, "load.edge_tag", "no planform edge has tag " + std::to_string(edge_tag));
  return d.restrict_to_free(full);
}

SolidStaticSolution ExtrudedSolid::expand(const Eigen::VectorXd& dofs) const {
  const Impl& d = *impl_;
  SolidStaticSolution x;
  x.dofs = dofs;
  x.node = Eigen::MatrixX3d::Zero(d.levels * d.planform_nodes(), 3);
  for (std::size_t i = 0; i < d.full_index.size(); ++i)
    x.node(d.full_index[i] / 3, d.full_index[i] % 3) = dofs(static_cast<Eigen::Index>(i));
  return x;
}

SolidStaticSolution ExtrudedSolid::solve_static(const Eigen::VectorXd& load) const {
  const Impl& d = *impl_;
  MICROCOMP_REQUIRE(load.size() == dof_count(), "load", "has the wrong size");
  const Eigen::VectorXd rhs = load - d.K_fc * d.prescribed_values;
  const Eigen::VectorXd dofs = d.factor.solve(rhs);
  if (d.factor.info() != Eigen::Success || !dofs.allFinite()) {
    throw SolverError("CHOLMOD solve of K x = f (solid)",
                      "the solution is not finite (" + std::to_string(dofs.size()) + " DOFs)");
  }
  SolidStaticSolution x = expand(dofs);
  for (int i = 0; i < d.full_dofs; ++i)
    if (d.free_index[i] < 0) x.node(i / 3, i % 3) = d.prescribed(i);
  return x;
}

std::vector<double> ExtrudedSolid::vertex_w(const SolidStaticSolution& x, int level) const {
  const Impl& d = *impl_;
  MICROCOMP_REQUIRE(level >= 0 && level < d.levels, "level", "out of range");
  std::vector<double> w(d.quadratic.vertex_count);
  for (int v = 0; v < d.quadratic.vertex_count; ++v)
    w[v] = x.node(level * d.planform_nodes() + v, 2);
  return w;
}

double ExtrudedSolid::area(const std::vector<int>& regions) const {
  const Impl& d = *impl_;
  double a = 0.0;
  for (int e = 0; e < d.quadratic.triangle_count(); ++e)
    if (std::find(regions.begin(), regions.end(), d.quadratic.triangle_region[e]) != regions.end())
      a += d.geometry[e].area;
  return a;
}

double ExtrudedSolid::mean_face_deflection(const SolidStaticSolution& x,
                                           const std::vector<int>& regions, Face face) const {
  const Impl& d = *impl_;
  const int level = face == Face::bottom ? 0 : d.levels - 1;
  double integral = 0.0, a = 0.0;
  for (int e = 0; e < d.quadratic.triangle_count(); ++e) {
    if (std::find(regions.begin(), regions.end(), d.quadratic.triangle_region[e]) == regions.end())
      continue;
    // int_T N_a dA = 0 at the corners, A / 3 at the mid-sides (P2).
    const auto& t = d.quadratic.triangles[e];
    const double A = d.geometry[e].area;
    for (int m = 3; m < 6; ++m) integral += A / 3.0 * x.node(level * d.planform_nodes() + t[m], 2);
    a += A;
  }
  MICROCOMP_REQUIRE(a > 0.0, "regions", "no triangle in these regions");
  return integral / a;
}

double ExtrudedSolid::out_of_plane_fraction(const Eigen::VectorXd& dofs) const {
  const Impl& d = *impl_;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(dofs.size());
  for (std::size_t i = 0; i < d.full_index.size(); ++i)
    if (d.full_index[i] % 3 == 2)
      z(static_cast<Eigen::Index>(i)) = dofs(static_cast<Eigen::Index>(i));
  // M couples only equal components, so phi^T M phi splits exactly by component.
  const double total = dofs.dot(d.M * dofs);
  return total > 0.0 ? z.dot(d.M * z) / total : 0.0;
}

SolidModes ExtrudedSolid::solve_modes(int count) const {
  const Impl& d = *impl_;
  const int n = dof_count();
  MICROCOMP_REQUIRE(
      count >= 1 && count < n / 2, "modes.count",
      "must be between 1 and " + std::to_string(n / 2 - 1) + ", got " + std::to_string(count));
  MICROCOMP_REQUIRE(d.model.material.density > 0.0, "solid.material.density",
                    "must be > 0 for modes");
  detail::ShiftInvertOptions so;
  so.count = count;
  const detail::Eigenpairs eig = detail::shift_invert_eigenpairs(
      d.K, d.M, [&d](const Eigen::VectorXd& v) { return Eigen::VectorXd(d.factor.solve(v)); }, so);
  SolidModes m;
  m.shapes.resize(n, count);
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd phi = eig.vectors.col(k);
    // Sign: the largest out-of-plane DOF (else the largest DOF) is positive.
    Eigen::Index best = 0;
    double best_z = -1.0, best_any = -1.0;
    Eigen::Index best_any_index = 0;
    for (Eigen::Index i = 0; i < phi.size(); ++i) {
      const double a = std::abs(phi(i));
      if (d.full_index[i] % 3 == 2 && a > best_z) best_z = a, best = i;
      if (a > best_any) best_any = a, best_any_index = i;
    }
    if (best_z <= 1e-9 * best_any) best = best_any_index;
    if (phi(best) < 0.0) phi = -phi;
    m.shapes.col(k) = phi;
    m.omega_squared.push_back(eig.lambda(k));
    m.frequency.push_back(std::sqrt(eig.lambda(k)) / kTwoPi);
  }
  return m;
}

}  // namespace microcomp::fem
