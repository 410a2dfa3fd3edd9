#include "microcomp/fem/planform_plate.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>
#include <span>
#include <string>

#include "dof_numbering.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "microcomp/fem/laminate.hpp"
#include "microcomp/meshes/triangle_kernel.hpp"
#include "shift_invert_modes.hpp"

namespace microcomp::fem {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Factor = Eigen::CholmodDecomposition<SpMat, Eigen::Lower>;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kMaxDofs = 21;  // 9 DKT + 12 LST
using ElemVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDofs, 1>;
using ElemMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDofs, kMaxDofs>;
using Row9 = Eigen::Matrix<double, 1, 9>;

// Quadrature: degree 2 (3 points) is exact for the quadratic B^T C B of
// DKT + LST; degree 6 (12 points) for the cubic x cubic w mass.
using meshes::TrianglePoint;

// Stiffness and mass moments of one section about z = 0 (isotropic layers:
// X66 = (X11 - X12) / 2 for X = A, B, D).
struct SectionData {
  Laminate laminate;  // the stack as a one-region Laminate (reuses laminate.hpp)
  LaminateRegion region;
  Eigen::Matrix<double, 6, 6> C;  // [N; M] = C [eps; kappa]
};

SectionData make_section(const PlanformSection& s, int index) {
  SectionData d;
  d.laminate.outer_radius = 1.0;
  d.laminate.edge = EdgeCondition::clamped;
  for (const Layer& p : s.layers) {
    d.laminate.layers.push_back(AnnularLayer{p, 0.0, 1.0});  // the whole one-region disc
  }
  const std::string prefix = "model.sections[" + std::to_string(index) + "]";
  try {
    const std::vector<LaminateRegion> r = laminate_regions(d.laminate);
    d.region = r.front();
  } catch (const InputError& e) {
    std::string f = e.field();
    if (f.rfind("laminate", 0) == 0) f = prefix + f.substr(8);
    throw InputError(f, e.message());
  }
  const LaminateRegion& R = d.region;
  auto block = [](double x11, double x12) {
    Eigen::Matrix3d Q;
    Q << x11, x12, 0, x12, x11, 0, 0, 0, 0.5 * (x11 - x12);
    return Q;
  };
  d.C.topLeftCorner<3, 3>() = block(R.A11, R.A12);
  d.C.topRightCorner<3, 3>() = block(R.B11, R.B12);
  d.C.bottomLeftCorner<3, 3>() = block(R.B11, R.B12);
  d.C.bottomRightCorner<3, 3>() = block(R.D11, R.D12);
  return d;
}

// The section stiffness with a strip's twisting stiffness scaled (StripTorsion).
// Engineering strains in axes rotated by phi: e' = T e, with the same T for
// [eps_ss, eps_nn, gamma_sn] and [kappa_ss, kappa_nn, kappa_sn]; the twist row is
// t = [-2 c s, 2 c s, c^2 - s^2]. C is isotropic in the plane, so only the
// twisting terms change: C' = C - delta (t_kappa t_kappa^T) with
// delta = (1 - ratio) (D66 - B66^2 / A66), a rank-one update in the global axes.
Eigen::Matrix<double, 6, 6> strip_torsion_stiffness(const Eigen::Matrix<double, 6, 6>& C,
                                                    const StripTorsion& st) {
  const double c = std::cos(st.direction), s = std::sin(st.direction);
  Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();
  twist.tail<3>() << -2.0 * c * s, 2.0 * c * s, c * c - s * s;
  const double A66 = C(2, 2), B66 = C(2, 5), D66 = C(5, 5);
  const double midplane = A66 > 0.0 ? D66 - B66 * B66 / A66 : D66;
  return C - (1.0 - st.torsion_ratio) * midplane * (twist * twist.transpose());
}

// Geometry and interpolation of one triangle.
struct Element {
  std::array<double, 3> x{}, y{};
  double area = 0.0;
  std::array<double, 3> b{}, c{};  // dL_i/dx = b_i / (2A), dL_i/dy = c_i / (2A)
  // DKT: beta_x, beta_y at the 6 P2 nodes (rows 2a, 2a+1; corners, then mid-sides
  // 01, 12, 20) from the 9 bending DOFs [w, theta_x, theta_y] x 3 corners.
  Eigen::Matrix<double, 12, 9> T;
  // Reduced Hermite cubic w: monomial coefficients (in xi = (x - xc)/h, eta) per DOF.
  Eigen::Matrix<double, 10, 9> Cw;
  double xc = 0.0, yc = 0.0, h = 1.0;
};

Eigen::Matrix<double, 1, 10> monomials(double s, double t) {
  Eigen::Matrix<double, 1, 10> m;
  m << 1, s, t, s * s, s * t, t * t, s * s * s, s * s * t, s * t * t, t * t * t;
  return m;
}

Element make_element(const meshes::TriangleMesh& mesh, int e) {
  Element E;
  const auto& tri = mesh.triangles[e];
  for (int i = 0; i < 3; ++i) {
    E.x[i] = mesh.vertices[tri[i]].x;
    E.y[i] = mesh.vertices[tri[i]].y;
  }
  const meshes::TriangleGeometry g = meshes::triangle_geometry(
      mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
  E.area = g.area;
  E.b = g.dLdx;
  E.c = g.dLdy;
  // grad w at corner i in terms of the DOFs: w_x = -theta_y, w_y = theta_x.
  auto gx = [](int i) {
    Row9 r = Row9::Zero();
    r(3 * i + 2) = -1.0;
    return r;
  };
  auto gy = [](int i) {
    Row9 r = Row9::Zero();
    r(3 * i + 1) = 1.0;
    return r;
  };
  E.T.setZero();
  for (int a = 0; a < 3; ++a) {
    E.T(2 * a, 3 * a + 2) = 1.0;       // beta_x = -w_x = theta_y
    E.T(2 * a + 1, 3 * a + 1) = -1.0;  // beta_y = -w_y = -theta_x
  }
  for (int m = 0; m < 3; ++m) {
    const int i = m, j = (m + 1) % 3;
    const double dx = E.x[j] - E.x[i], dy = E.y[j] - E.y[i], L = std::hypot(dx, dy);
    const double sx = dx / L, sy = dy / L, nx = -sy, ny = sx;
    const Row9 gs = (gx(i) + gx(j)) * sx + (gy(i) + gy(j)) * sy;
    const Row9 gn = (gx(i) + gx(j)) * nx + (gy(i) + gy(j)) * ny;
    Row9 dw = Row9::Zero();
    dw(3 * j) = 1.0;
    dw(3 * i) = -1.0;
    // Hermite cubic along the edge: w_s(mid) = 3/(2L) (w_j - w_i) - (w_s,i + w_s,j)/4.
    const Row9 ws = 1.5 / L * dw - 0.25 * gs;
    // DKT: beta_s(mid) = -w_s(mid); beta_n(mid) = mean of the corner beta_n.
    E.T.row(2 * (3 + m)) = -ws * sx - 0.5 * gn * nx;
    E.T.row(2 * (3 + m) + 1) = -ws * sy - 0.5 * gn * ny;
  }
  // Reduced Hermite cubic: solve the 10 DOF functionals for the monomial
  // coefficients, then eliminate the centroid value (exact for quadratics).
  E.xc = (E.x[0] + E.x[1] + E.x[2]) / 3.0;
  E.yc = (E.y[0] + E.y[1] + E.y[2]) / 3.0;
  E.h = std::sqrt(std::abs(E.area));
  Eigen::Matrix<double, 10, 10> G;
  for (int i = 0; i < 3; ++i) {
    const double s = (E.x[i] - E.xc) / E.h, t = (E.y[i] - E.yc) / E.h;
    G.row(3 * i) = monomials(s, t);
    Eigen::Matrix<double, 1, 10> ds, dt;
    ds << 0, 1, 0, 2 * s, t, 0, 3 * s * s, 2 * s * t, t * t, 0;
    dt << 0, 0, 1, 0, s, 2 * t, 0, s * s, 2 * s * t, 3 * t * t;
    G.row(3 * i + 1) = ds / E.h;  // w_x
    G.row(3 * i + 2) = dt / E.h;  // w_y
  }
  G.row(9) = monomials(0.0, 0.0);
  const Eigen::Matrix<double, 10, 10> P = G.partialPivLu().inverse();
  Eigen::Matrix<double, 10, 9> Pg = P.leftCols<9>();  // DOFs [w, w_x, w_y] x 3
  for (int i = 0; i < 3; ++i) {
    // w_c = sum_i [w_i / 3 + grad w_i . (c - x_i) / 6]
    Pg.col(3 * i) += P.col(9) / 3.0;
    Pg.col(3 * i + 1) += P.col(9) * (E.xc - E.x[i]) / 6.0;
    Pg.col(3 * i + 2) += P.col(9) * (E.yc - E.y[i]) / 6.0;
  }
  for (int i = 0; i < 3; ++i) {
    E.Cw.col(3 * i) = Pg.col(3 * i);
    E.Cw.col(3 * i + 1) = Pg.col(3 * i + 2);   // theta_x = w_y
    E.Cw.col(3 * i + 2) = -Pg.col(3 * i + 1);  // theta_y = -w_x
  }
  return E;
}

using meshes::P2Values;
P2Values p2(const Element& E, const std::array<double, 3>& L) {
  return meshes::p2_shape(L, E.b, E.c);
}

// Interpolation rows of one element at one point (local DOFs: 9 bending, then u, v
// per membrane node).
struct Rows {
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDofs> B;  // [eps; kappa]
  ElemVec w, u, v, bx, by;
};

Rows rows_at(const Element& E, const std::array<double, 3>& L, int membrane_nodes, bool need_mass) {
  const int nd = 9 + 2 * membrane_nodes;
  Rows r;
  r.B.setZero(6, nd);
  const P2Values q = p2(E, L);
  // Membrane: eps = [u,x, v,y, u,y + v,x].
  for (int a = 0; a < membrane_nodes; ++a) {
    double N, dx, dy;
    if (membrane_nodes == 6) {
      N = q.N[a], dx = q.dx[a], dy = q.dy[a];
    } else {
      N = L[a], dx = E.b[a], dy = E.c[a];
    }
    (void)N;
    r.B(0, 9 + 2 * a) = dx;
    r.B(1, 9 + 2 * a + 1) = dy;
    r.B(2, 9 + 2 * a) = dy;
    r.B(2, 9 + 2 * a + 1) = dx;
  }
  // DKT: kappa = [beta_x,x, beta_y,y, beta_x,y + beta_y,x], beta = sum_a N_a (T q)_a.
  Row9 kxx = Row9::Zero(), kyy = Row9::Zero(), kxy = Row9::Zero();
  for (int a = 0; a < 6; ++a) {
    kxx += q.dx[a] * E.T.row(2 * a);
    kyy += q.dy[a] * E.T.row(2 * a + 1);
    kxy += q.dy[a] * E.T.row(2 * a) + q.dx[a] * E.T.row(2 * a + 1);
  }
  r.B.block<1, 9>(3, 0) = kxx;
  r.B.block<1, 9>(4, 0) = kyy;
  r.B.block<1, 9>(5, 0) = kxy;
  if (!need_mass) return r;
  for (ElemVec* p : {&r.w, &r.u, &r.v, &r.bx, &r.by}) p->setZero(nd);
  const double s = (L[0] * E.x[0] + L[1] * E.x[1] + L[2] * E.x[2] - E.xc) / E.h;
  const double t = (L[0] * E.y[0] + L[1] * E.y[1] + L[2] * E.y[2] - E.yc) / E.h;
  r.w.head<9>() = (monomials(s, t) * E.Cw).transpose();
  Row9 bx = Row9::Zero(), by = Row9::Zero();
  for (int a = 0; a < 6; ++a) {
    bx += q.N[a] * E.T.row(2 * a);
    by += q.N[a] * E.T.row(2 * a + 1);
  }
  r.bx.head<9>() = bx.transpose();
  r.by.head<9>() = by.transpose();
  for (int a = 0; a < membrane_nodes; ++a) {
    const double N = membrane_nodes == 6 ? q.N[a] : L[a];
    r.u(9 + 2 * a) = N;
    r.v(9 + 2 * a + 1) = N;
  }
  return r;
}

// Mesh, sections, DOF numbering and assembly of one model (shared by
// PlanformPlate and assemble_planform_matrices).
struct Core {
  PlanformPlateModel model;
  meshes::QuadraticTriangleMesh quadratic;
  std::vector<SectionData> sections;
  std::vector<int> element_section;  // section index of each triangle
  // Per triangle: the section stiffness with its strip torsion (empty = the section's).
  std::vector<std::optional<Eigen::Matrix<double, 6, 6>>> element_stiffness;
  std::vector<Element> elements;
  int membrane_nodes = 6;
  int full_dofs = 0;
  std::vector<int> free_index;  // full DOF -> free DOF or -1
  std::vector<int> full_index;  // free DOF -> full DOF
  SpMat K, M;
  Factor factor;
  double length_scale = 1.0;  // bounding-box diagonal, m

  int element_dofs() const { return 9 + 2 * membrane_nodes; }
  // Full DOF of local DOF a of triangle e.
  int full_dof(int e, int a) const {
    const auto& t = quadratic.triangles[e];
    if (a < 9) return 5 * t[a / 3] + a % 3;
    const int node = (a - 9) / 2, comp = (a - 9) % 2;
    const int n = t[node];
    const int V = quadratic.vertex_count;
    return n < V ? 5 * n + 3 + comp : 5 * V + 2 * (n - V) + comp;
  }
  int free_dof(int e, int a) const { return free_index[full_dof(e, a)]; }

  void setup(bool with_supports);
  SpMat pattern(bool constrained) const;
  SpMat assemble(bool stiffness, bool constrained, const SpMat& pattern) const;
  std::vector<char> region_mask(const std::vector<int>& regions, const std::string& field) const;
  Eigen::VectorXd region_w_integral(const std::vector<int>& regions) const;
};

void validate_model(const PlanformPlateModel& m, bool need_supports) {
  const meshes::TriangleMesh& mesh = m.mesh;
  MICROCOMP_REQUIRE(mesh.vertex_count() >= 3 && mesh.triangle_count() >= 1, "model.mesh",
                    "needs at least one triangle");
  MICROCOMP_REQUIRE(mesh.triangle_region.size() == mesh.triangles.size(),
                    "model.mesh.triangle_region", "needs one region tag per triangle");
  for (int e = 0; e < mesh.triangle_count(); ++e) {
    const auto& t = mesh.triangles[e];
    for (int v : t) {
      MICROCOMP_REQUIRE(v >= 0 && v < mesh.vertex_count(), "model.mesh.triangles",
                        "triangle " + std::to_string(e) + " has vertex index " + std::to_string(v) +
                            " out of range");
    }
    const auto& p = mesh.vertices;
    const double area = meshes::triangle_geometry(p[t[0]], p[t[1]], p[t[2]]).area;
    MICROCOMP_REQUIRE(std::isfinite(area) && area > 0.0, "model.mesh.triangles",
                      "triangle " + std::to_string(e) +
                          " is degenerate or clockwise (A = " + format_number(area) + " m^2)");
  }
  MICROCOMP_REQUIRE(!m.sections.empty(), "model.sections", "needs at least one section");
  std::set<int> covered;
  for (std::size_t i = 0; i < m.sections.size(); ++i) {
    const std::string f = "model.sections[" + std::to_string(i) + "]";
    MICROCOMP_REQUIRE(!m.sections[i].regions.empty(), f + ".regions",
                      "needs at least one region tag");
    for (int r : m.sections[i].regions) {
      MICROCOMP_REQUIRE(covered.insert(r).second, f + ".regions",
                        "region " + std::to_string(r) + " is already in another section");
    }
    make_section(m.sections[i], static_cast<int>(i));  // validates the layers
  }
  for (int e = 0; e < mesh.triangle_count(); ++e) {
    MICROCOMP_REQUIRE(covered.count(mesh.triangle_region[e]) > 0, "model.mesh.triangle_region",
                      "region " + std::to_string(mesh.triangle_region[e]) + " (triangle " +
                          std::to_string(e) + ") is in no section");
  }
  if (need_supports) {
    MICROCOMP_REQUIRE(!m.supports.empty(), "model.supports",
                      "needs at least one edge support (a free plate has 6 rigid-body modes)");
  }
  for (std::size_t i = 0; i < m.supports.size(); ++i) {
    const int tag = m.supports[i].tag;
    const bool found = std::any_of(mesh.edges.begin(), mesh.edges.end(),
                                   [tag](const meshes::TaggedEdge& e) { return e.tag == tag; });
    MICROCOMP_REQUIRE(found, "model.supports[" + std::to_string(i) + "].tag",
                      "no mesh edge has tag " + std::to_string(tag));
    MICROCOMP_REQUIRE(m.supports[i].condition != EdgeCondition::elastic,
                      "model.supports[" + std::to_string(i) + "].condition",
                      "an elastic (rotational spring) edge is not modelled on a planform plate; "
                      "use clamped or simply_supported");
  }
  std::vector<char> twisted(mesh.triangle_count(), 0);
  for (std::size_t i = 0; i < m.strip_torsion.size(); ++i) {
    const StripTorsion& st = m.strip_torsion[i];
    const std::string f = "model.strip_torsion[" + std::to_string(i) + "]";
    MICROCOMP_REQUIRE(st.triangle >= 0 && st.triangle < mesh.triangle_count(), f + ".triangle",
                      "out of range");
    MICROCOMP_REQUIRE(!twisted[st.triangle], f + ".triangle", "has a strip torsion already");
    twisted[st.triangle] = 1;
    MICROCOMP_REQUIRE(std::isfinite(st.direction), f + ".direction", "must be finite");
    MICROCOMP_REQUIRE(st.torsion_ratio > 0.0 && st.torsion_ratio <= 1.0, f + ".torsion_ratio",
                      "must be in (0, 1]");
  }
}

}  // namespace

struct PlanformPlate::Impl : Core {};

void PlanformPlateModel::validate() const { validate_model(*this, true); }

void Core::setup(bool with_supports) {
  validate_model(model, with_supports);
  const meshes::TriangleMesh& mesh = model.mesh;
  quadratic = meshes::make_quadratic(mesh);
  membrane_nodes = model.membrane == MembraneInterpolation::quadratic ? 6 : 3;
  const int V = mesh.vertex_count();
  full_dofs = 5 * V + (membrane_nodes == 6 ? 2 * (quadratic.node_count() - V) : 0);
  sections.clear();
  for (std::size_t i = 0; i < model.sections.size(); ++i) {
    sections.push_back(make_section(model.sections[i], static_cast<int>(i)));
  }
  element_section.assign(mesh.triangle_count(), -1);
  for (int e = 0; e < mesh.triangle_count(); ++e) {
    for (std::size_t s = 0; s < model.sections.size(); ++s) {
      const auto& r = model.sections[s].regions;
      if (std::find(r.begin(), r.end(), mesh.triangle_region[e]) != r.end()) {
        element_section[e] = static_cast<int>(s);
      }
    }
  }
  elements.resize(mesh.triangle_count());
  for (int e = 0; e < mesh.triangle_count(); ++e) elements[e] = make_element(mesh, e);
  element_stiffness.assign(mesh.triangle_count(), std::nullopt);
  for (const StripTorsion& st : model.strip_torsion) {
    element_stiffness[st.triangle] =
        strip_torsion_stiffness(sections[element_section[st.triangle]].C, st);
  }
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const auto& p : mesh.vertices) {
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  }
  length_scale = std::hypot(xmax - xmin, ymax - ymin);

  // Supports: clamped w = theta_x = theta_y = u = v = 0; simply supported w = u = v = 0.
  std::vector<char> fixed(full_dofs, 0);
  if (with_supports) {
    for (const EdgeSupport& s : model.supports) {
      const bool clamped = s.condition == EdgeCondition::clamped;
      for (const auto& qe : quadratic.edges) {
        if (qe.tag != s.tag) continue;
        for (int v : {qe.a, qe.b}) {
          fixed[5 * v] = 1;
          if (clamped) fixed[5 * v + 1] = fixed[5 * v + 2] = 1;
          fixed[5 * v + 3] = fixed[5 * v + 4] = 1;
        }
        if (membrane_nodes == 6) {
          fixed[5 * V + 2 * (qe.mid - V)] = fixed[5 * V + 2 * (qe.mid - V) + 1] = 1;
        }
      }
    }
  }
  detail::number_free_dofs(fixed, free_index, full_index);
}

// Compressed-column pattern of the element couplings (values zero), built once and
// shared by K and M: avoids the memory traffic of ~nd^2 triplets per element.
SpMat Core::pattern(bool constrained) const {
  const int n = constrained ? static_cast<int>(full_index.size()) : full_dofs;
  const int V = quadratic.vertex_count;
  const int nodes = membrane_nodes == 6 ? quadratic.node_count() : V;
  // Node adjacency (nodes sharing a triangle), sorted; DOF numbering is monotone in
  // the node index (vertices 5 v + k first, then mid-sides), so rows come out sorted.
  std::vector<std::vector<int>> adj(nodes);
  for (const auto& t : quadratic.triangles) {
    for (int a = 0; a < membrane_nodes; ++a) {
      for (int b = 0; b < membrane_nodes; ++b) adj[t[a]].push_back(t[b]);
    }
  }
  auto node_dofs = [&](int node, std::array<int, 5>& out) {
    const int first = node < V ? 5 * node : 5 * V + 2 * (node - V);
    const int count = node < V ? 5 : 2;
    int k = 0;
    for (int c = 0; c < count; ++c) {
      const int g = constrained ? free_index[first + c] : first + c;
      if (g >= 0) out[k++] = g;
    }
    return k;
  };
  Eigen::Index nnz = 0;
  std::array<int, 5> d{};
  std::vector<int> column_count(nodes, 0);  // rows per column of this node
  for (int i = 0; i < nodes; ++i) {
    std::sort(adj[i].begin(), adj[i].end());
    adj[i].erase(std::unique(adj[i].begin(), adj[i].end()), adj[i].end());
    for (int m : adj[i]) column_count[i] += node_dofs(m, d);
    nnz += static_cast<Eigen::Index>(column_count[i]) * node_dofs(i, d);
  }
  SpMat A(n, n);
  A.resizeNonZeros(nnz);
  int* outer = A.outerIndexPtr();
  int* inner = A.innerIndexPtr();
  // Columns in DOF order: walk the nodes in order, each of their DOFs is a column.
  int pos = 0, col = 0;
  outer[0] = 0;
  for (int i = 0; i < nodes; ++i) {
    const int k = node_dofs(i, d);
    for (int c = 0; c < k; ++c) {
      for (int m : adj[i]) {
        std::array<int, 5> r{};
        const int kr = node_dofs(m, r);
        for (int q = 0; q < kr; ++q) inner[pos++] = r[q];
      }
      outer[++col] = pos;
    }
  }
  std::fill(A.valuePtr(), A.valuePtr() + nnz, 0.0);
  return A;
}

SpMat Core::assemble(bool stiffness, bool constrained, const SpMat& pattern) const {
  const int nd = element_dofs();
  SpMat A = pattern;
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  double* value = A.valuePtr();
  const std::span<const TrianglePoint> rule =
      stiffness ? std::span<const TrianglePoint>(meshes::triangle_rule_degree2())
                : std::span<const TrianglePoint>(meshes::triangle_rule_degree6());
  std::array<int, kMaxDofs> idx{};
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const Element& E = elements[e];
    const SectionData& S = sections[element_section[e]];
    const LaminateRegion& R = S.region;
    ElemMat me = ElemMat::Zero(nd, nd);
    for (const TrianglePoint& g : rule) {
      const Rows r = rows_at(E, g.L, membrane_nodes, !stiffness);
      const double wa = g.w * E.area;
      if (stiffness) {
        const auto& C = element_stiffness[e] ? *element_stiffness[e] : S.C;
        me.noalias() += wa * r.B.transpose() * C * r.B;  // k += B^T C B dA (strain energy)
      } else {
        // m += [I0 (uu + vv + ww) + I1 (u bx + v by + sym.) + I2 (bx bx + by by)] dA
        me.noalias() += (wa * R.I0) * (r.u * r.u.transpose());
        me.noalias() += (wa * R.I0) * (r.v * r.v.transpose());
        me.noalias() += (wa * R.I0) * (r.w * r.w.transpose());
        me.noalias() += (wa * R.I1) * (r.u * r.bx.transpose() + r.bx * r.u.transpose());
        me.noalias() += (wa * R.I1) * (r.v * r.by.transpose() + r.by * r.v.transpose());
        me.noalias() += (wa * R.I2) * (r.bx * r.bx.transpose() + r.by * r.by.transpose());
      }
    }
    for (int a = 0; a < nd; ++a) {
      idx[a] = constrained ? free_dof(static_cast<int>(e), a) : full_dof(static_cast<int>(e), a);
    }
    for (int b = 0; b < nd; ++b) {
      if (idx[b] < 0) continue;
      const int* first = inner + outer[idx[b]];
      const int* last = inner + outer[idx[b] + 1];
      for (int a = 0; a < nd; ++a) {
        if (idx[a] < 0) continue;
        const int* pos = std::lower_bound(first, last, idx[a]);
        value[pos - inner] += me(a, b);
      }
    }
  }
  return A;
}

std::vector<char> Core::region_mask(const std::vector<int>& regions,
                                    const std::string& field) const {
  std::vector<char> in(model.mesh.triangle_count(), 0);
  for (std::size_t i = 0; i < regions.size(); ++i) {
    bool any = false;
    for (int e = 0; e < model.mesh.triangle_count(); ++e) {
      if (model.mesh.triangle_region[e] == regions[i]) in[e] = 1, any = true;
    }
    MICROCOMP_REQUIRE(any, field + "[" + std::to_string(i) + "]",
                      "no triangle has region tag " + std::to_string(regions[i]));
  }
  return in;
}

// g with g . x = int_regions w dA (cubic w; exact with the degree-6 rule).
Eigen::VectorXd Core::region_w_integral(const std::vector<int>& regions) const {
  const std::vector<char> in = region_mask(regions, "regions");
  Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(full_index.size()));
  for (std::size_t e = 0; e < elements.size(); ++e) {
    if (!in[e]) continue;
    const Element& E = elements[e];
    for (const TrianglePoint& q : meshes::triangle_rule_degree6()) {
      const Rows r = rows_at(E, q.L, membrane_nodes, true);
      for (int a = 0; a < 9; ++a) {
        const int i = free_dof(static_cast<int>(e), a);
        if (i >= 0) g(i) += q.w * E.area * r.w(a);
      }
    }
  }
  return g;
}

PlanformMatrices assemble_planform_matrices(const PlanformPlateModel& model) {
  Core d;
  d.model = model;
  d.setup(false);
  PlanformMatrices m;
  const SpMat p = d.pattern(false);
  m.stiffness = d.assemble(true, false, p);
  m.mass = d.assemble(false, false, p);
  return m;
}

PlanformPlateModel concentric_laminate_model(const Laminate& laminate,
                                             const meshes::PlanformMeshOptions& mesh) {
  const std::vector<LaminateRegion> regions = laminate_regions(laminate);  // validates
  const std::vector<double> bottoms = layer_bottoms(laminate);
  std::vector<double> radii;
  for (const LaminateRegion& R : regions) radii.push_back(R.r_outer);
  PlanformPlateModel model;
  model.mesh = meshes::mesh_concentric_discs(radii, mesh);
  for (std::size_t k = 0; k < regions.size(); ++k) {
    PlanformSection s;
    s.regions = {static_cast<int>(k)};
    for (int j : regions[k].layers) {
      Layer p = laminate.layers[j];
      p.z_bottom = bottoms[j];  // absolute: a layer absent below leaves a void
      s.layers.push_back(p);
    }
    model.sections.push_back(s);
  }
  // An elastic edge is refused by PlanformPlateModel::validate (no rotational spring here).
  model.supports = {{static_cast<int>(regions.size()) - 1, laminate.edge}};
  return model;
}

PlanformPlate::PlanformPlate(const PlanformPlateModel& model) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.model = model;
  d.setup(true);
  {
    const SpMat p = d.pattern(true);
    d.K = d.assemble(true, true, p);
    d.M = d.assemble(false, true, p);
  }
  d.factor.compute(d.K);
  if (d.factor.info() != Eigen::Success) {
    throw SolverError("CHOLMOD factorisation of the planform plate stiffness K",
                      std::to_string(d.K.rows()) + " free DOFs, " +
                          std::to_string(model.mesh.triangle_count()) +
                          " triangles: K is not positive definite (a region not held by any "
                          "support?)");
  }
}
PlanformPlate::~PlanformPlate() = default;
PlanformPlate::PlanformPlate(PlanformPlate&&) noexcept = default;
PlanformPlate& PlanformPlate::operator=(PlanformPlate&&) noexcept = default;

const meshes::TriangleMesh& PlanformPlate::mesh() const { return impl_->model.mesh; }
const PlanformPlateModel& PlanformPlate::model() const { return impl_->model; }
int PlanformPlate::dof_count() const { return static_cast<int>(impl_->K.rows()); }
const Eigen::SparseMatrix<double>& PlanformPlate::stiffness() const { return impl_->K; }
const Eigen::SparseMatrix<double>& PlanformPlate::mass() const { return impl_->M; }

Eigen::VectorXd PlanformPlate::load_vector(const PlanformLoad& load) const {
  const Impl& d = *impl_;
  const meshes::TriangleMesh& mesh = d.model.mesh;
  const int nd = d.element_dofs();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dof_count());

  // Pressure per triangle, q in Pa.
  std::vector<double> q(mesh.triangle_count(), 0.0);
  for (std::size_t i = 0; i < load.region_pressure.size(); ++i) {
    const auto& [tag, p] = load.region_pressure[i];
    const std::string field = "load.region_pressure[" + std::to_string(i) + "]";
    MICROCOMP_REQUIRE(std::isfinite(p), field, "pressure must be finite");
    bool any = false;
    for (int e = 0; e < mesh.triangle_count(); ++e) {
      if (mesh.triangle_region[e] == tag) q[e] += p, any = true;
    }
    MICROCOMP_REQUIRE(any, field, "no triangle has region tag " + std::to_string(tag));
  }
  // Piezo free resultants per section (laminate.hpp: N_p, M_p).
  std::vector<PiezoResultants> pz(d.sections.size());
  std::vector<char> used(load.layer_voltage.size(), 0);
  bool any_voltage = false;
  for (std::size_t s = 0; s < d.sections.size(); ++s) {
    const Laminate& lam = d.sections[s].laminate;
    PlateLoad pl;
    pl.layer_voltage.assign(lam.layers.size(), 0.0);
    for (std::size_t i = 0; i < load.layer_voltage.size(); ++i) {
      const auto& [name, volts] = load.layer_voltage[i];
      MICROCOMP_REQUIRE(std::isfinite(volts), "load.layer_voltage[" + std::to_string(i) + "]",
                        "voltage must be finite");
      for (std::size_t k = 0; k < lam.layers.size(); ++k) {
        if (lam.layers[k].piezoelectric && lam.layers[k].name == name) {
          pl.layer_voltage[k] += volts;
          used[i] = 1;
          any_voltage = true;
        }
      }
    }
    pz[s] = piezo_resultants(lam, d.sections[s].region, pl);
  }
  for (std::size_t i = 0; i < used.size(); ++i) {
    MICROCOMP_REQUIRE(used[i], "load.layer_voltage[" + std::to_string(i) + "]",
                      "no piezoelectric layer is named '" + load.layer_voltage[i].first + "'");
  }
  for (int e = 0; e < mesh.triangle_count(); ++e) {
    const PiezoResultants& p = pz[d.element_section[e]];
    const bool piezo = any_voltage && (p.N != 0.0 || p.M != 0.0);
    if (q[e] == 0.0 && !piezo) continue;
    const Element& E = d.elements[e];
    ElemVec fe = ElemVec::Zero(nd);
    Eigen::Matrix<double, 6, 1> sp;
    sp << p.N, p.N, 0.0, p.M, p.M, 0.0;
    for (const TrianglePoint& g : meshes::triangle_rule_degree6()) {
      const Rows r = rows_at(E, g.L, d.membrane_nodes, true);
      const double wa = g.w * E.area;
      fe += wa * q[e] * r.w;                       // f += N_w^T q dA (pressure)
      if (piezo) fe += wa * r.B.transpose() * sp;  // f += B^T [N_p; M_p] dA (eigenstrain)
    }
    for (int a = 0; a < nd; ++a) {
      const int i = d.free_dof(e, a);
      if (i >= 0) f(i) += fe(a);
    }
  }
  // Point forces at vertices.
  for (std::size_t i = 0; i < load.point_forces.size(); ++i) {
    const PointForce& pf = load.point_forces[i];
    const std::string field = "load.point_forces[" + std::to_string(i) + "]";
    MICROCOMP_REQUIRE(std::isfinite(pf.force), field + ".force", "must be finite");
    int best = -1;
    double dist = 1e300;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      const double r = std::hypot(mesh.vertices[v].x - pf.point.x, mesh.vertices[v].y - pf.point.y);
      if (r < dist) dist = r, best = v;
    }
    MICROCOMP_REQUIRE(dist <= 1e-9 * d.length_scale, field + ".point",
                      "(" + std::to_string(pf.point.x) + ", " + std::to_string(pf.point.y) +
                          ") m is not a mesh vertex (nearest is " + std::to_string(dist) +
                          " m away)");
    const int k = d.free_index[5 * best];
    if (k >= 0) f(k) += pf.force;  // a force on a supported vertex goes to the support
  }
  return f;
}

Eigen::SparseMatrix<double> PlanformPlate::pressure_load_matrix(
    const std::vector<int>& regions) const {
  const Impl& d = *impl_;
  const std::vector<char> in = d.region_mask(regions, "regions");
  std::vector<Eigen::Triplet<double>> trip;
  for (int e = 0; e < d.model.mesh.triangle_count(); ++e) {
    if (!in[e]) continue;
    const Element& E = d.elements[e];
    Eigen::Matrix<double, 9, 3> le = Eigen::Matrix<double, 9, 3>::Zero();
    for (const TrianglePoint& g : meshes::triangle_rule_degree6()) {
      const Rows r = rows_at(E, g.L, d.membrane_nodes, true);
      for (int j = 0; j < 3; ++j)
        le.col(j) += g.w * E.area * g.L[j] * r.w.head<9>();  // N_w^T L_j dA
    }
    const auto& t = d.model.mesh.triangles[e];
    for (int a = 0; a < 9; ++a) {
      const int i = d.free_dof(e, a);
      if (i < 0) continue;
      for (int j = 0; j < 3; ++j) trip.emplace_back(i, t[j], le(a, j));
    }
  }
  SpMat L(dof_count(), d.model.mesh.vertex_count());
  L.setFromTriplets(trip.begin(), trip.end());
  return L;
}

PlanformStaticSolution PlanformPlate::solve_static(const PlanformLoad& load) const {
  return solve_static(load_vector(load));
}

PlanformStaticSolution PlanformPlate::solve_static(const Eigen::VectorXd& f) const {
  const Impl& d = *impl_;
  MICROCOMP_REQUIRE(f.size() == dof_count(), "load_vector",
                    "has " + std::to_string(f.size()) + " entries, the plate has " +
                        std::to_string(dof_count()) + " free DOFs");
  PlanformStaticSolution s;
  s.dofs = d.factor.solve(f);
  if (d.factor.info() != Eigen::Success || !s.dofs.allFinite()) {
    throw SolverError("CHOLMOD solve of K x = f (planform plate)",
                      std::to_string(dof_count()) + " DOFs: non-finite solution");
  }
  const int V = d.model.mesh.vertex_count();
  for (std::vector<double>* p : {&s.w, &s.rotation_x, &s.rotation_y, &s.u, &s.v}) p->assign(V, 0.0);
  for (int v = 0; v < V; ++v) {
    auto value = [&](int k) {
      const int i = d.free_index[5 * v + k];
      return i >= 0 ? s.dofs(i) : 0.0;
    };
    s.w[v] = value(0);
    s.rotation_x[v] = value(1);
    s.rotation_y[v] = value(2);
    s.u[v] = value(3);
    s.v[v] = value(4);
  }
  return s;
}

std::vector<double> PlanformPlate::vertex_deflection(const Eigen::VectorXd& x) const {
  const Impl& d = *impl_;
  MICROCOMP_REQUIRE(x.size() == dof_count(), "dofs", "size does not match the plate's free DOFs");
  std::vector<double> w(d.model.mesh.vertex_count(), 0.0);
  for (int v = 0; v < d.model.mesh.vertex_count(); ++v) {
    const int i = d.free_index[5 * v];
    if (i >= 0) w[v] = x(i);
  }
  return w;
}

double PlanformPlate::mean_deflection(const Eigen::VectorXd& x,
                                      const std::vector<int>& regions) const {
  MICROCOMP_REQUIRE(x.size() == dof_count(), "dofs", "size does not match the plate's free DOFs");
  return impl_->region_w_integral(regions).dot(x) / area(regions);
}

double PlanformPlate::out_of_plane_fraction(const Eigen::VectorXd& x) const {
  MICROCOMP_REQUIRE(x.size() == dof_count(), "dofs", "size does not match the plate's free DOFs");
  const Impl& d = *impl_;
  // phi^T M phi = int [I0 (u_m^2 + v_m^2) + I0 w^2 + (I2 - I1^2 / I0) |beta|^2] dA with
  // u_m = u + (I1 / I0) beta_x the motion of the section's mass centre: the first term
  // is the in-plane share, the rest (translation along z, rotation) out of plane.
  double in_plane = 0.0;
  for (std::size_t e = 0; e < d.elements.size(); ++e) {
    const Element& E = d.elements[e];
    const LaminateRegion& R = d.sections[d.element_section[e]].region;
    if (R.I0 <= 0.0) continue;
    ElemVec xe = ElemVec::Zero(d.element_dofs());
    for (int a = 0; a < d.element_dofs(); ++a) {
      const int i = d.free_dof(static_cast<int>(e), a);
      if (i >= 0) xe(a) = x(i);
    }
    for (const TrianglePoint& q : meshes::triangle_rule_degree6()) {
      const Rows r = rows_at(E, q.L, d.membrane_nodes, true);
      const double um = r.u.dot(xe) + R.I1 / R.I0 * r.bx.dot(xe);
      const double vm = r.v.dot(xe) + R.I1 / R.I0 * r.by.dot(xe);
      in_plane += q.w * E.area * R.I0 * (um * um + vm * vm);
    }
  }
  const double total = x.dot(d.M * x);
  return total > 0.0 ? std::clamp(1.0 - in_plane / total, 0.0, 1.0) : 0.0;
}

double PlanformPlate::area(const std::vector<int>& regions) const {
  const Impl& d = *impl_;
  const std::vector<char> in = d.region_mask(regions, "regions");
  double a = 0.0;
  for (std::size_t e = 0; e < d.elements.size(); ++e) {
    if (in[e]) a += d.elements[e].area;
  }
  return a;
}

PlanformModes PlanformPlate::solve_modes(int count, double shift_hz) const {
  const Impl& d = *impl_;
  const int n = dof_count();
  MICROCOMP_REQUIRE(
      count >= 1 && count < n / 2, "modes.count",
      "must be between 1 and " + std::to_string(n / 2 - 1) + ", got " + std::to_string(count));
  MICROCOMP_REQUIRE(std::isfinite(shift_hz) && shift_hz >= 0.0, "modes.shift_hz",
                    "must be >= 0 Hz");
  MICROCOMP_REQUIRE(d.M.diagonal().minCoeff() > 0.0, "model.sections",
                    "modes need a positive density in every section");
  detail::ShiftInvertOptions so;
  so.count = count;
  so.sigma = std::pow(kTwoPi * shift_hz, 2);
  const detail::Eigenpairs eig = detail::shift_invert_eigenpairs(
      d.K, d.M, [&d](const Eigen::VectorXd& v) { return Eigen::VectorXd(d.factor.solve(v)); }, so);
  PlanformModes m;
  m.shapes.resize(n, count);
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd phi = eig.vectors.col(k);
    std::vector<double> w = vertex_deflection(phi);
    // Sign: the vertex of largest |w| deflects towards +z.
    const auto it = std::max_element(w.begin(), w.end(),
                                     [](double a, double b) { return std::abs(a) < std::abs(b); });
    if (*it < 0.0) {
      phi = -phi;
      for (double& x : w) x = -x;
    }
    m.shapes.col(k) = phi;
    m.omega_squared.push_back(eig.lambda(k));
    m.frequency.push_back(std::sqrt(eig.lambda(k)) / kTwoPi);
    m.w.push_back(std::move(w));
  }
  return m;
}

}  // namespace microcomp::fem
