#include "microcomp/fem/axisymmetric_plate.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>

#include "dof_numbering.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/fem/clpt.hpp"
#include "shift_invert_modes.hpp"

namespace microcomp::fem {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Factor = Eigen::CholmodDecomposition<SpMat, Eigen::Lower>;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// 6-point Gauss-Legendre on [0, 1].
constexpr std::array<double, 6> kGaussX = {
    0.5 * (1 - 0.9324695142031521), 0.5 * (1 - 0.6612093864662645), 0.5 * (1 - 0.2386191860831969),
    0.5 * (1 + 0.2386191860831969), 0.5 * (1 + 0.6612093864662645), 0.5 * (1 + 0.9324695142031521)};
constexpr std::array<double, 6> kGaussW = {0.5 * 0.1713244923791704, 0.5 * 0.3607615730481386,
                                           0.5 * 0.4679139345726910, 0.5 * 0.4679139345726910,
                                           0.5 * 0.3607615730481386, 0.5 * 0.1713244923791704};

constexpr int kMaxElementDofs = 7;
using ElemVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxElementDofs, 1>;
using ElemMat =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxElementDofs, kMaxElementDofs>;

// Local DOF layout of one element and its shape functions at xi in [0, 1].
struct ElementShape {
  int ndof = 7;
  std::array<int, 3> u_dof{};  // local indices of the u DOFs (2 or 3 used)
  int nu = 3;
  std::array<int, 4> w_dof{};  // w_a, theta_a, w_b, theta_b
};

ElementShape element_shape(MembraneInterpolation order) {
  ElementShape s;
  if (order == MembraneInterpolation::quadratic) {
    // [u_a, w_a, th_a, u_m, u_b, w_b, th_b]
    s.ndof = 7;
    s.nu = 3;
    s.u_dof = {0, 3, 4};
    s.w_dof = {1, 2, 5, 6};
  } else {
    // [u_a, w_a, th_a, u_b, w_b, th_b]
    s.ndof = 6;
    s.nu = 2;
    s.u_dof = {0, 3, 0};
    s.w_dof = {1, 2, 4, 5};
  }
  return s;
}

// Interpolation rows at one point: u, u', w, w', w''.
struct ShapeRows {
  ElemVec u, du, w, dw, ddw;
};

ShapeRows shape_rows(const ElementShape& s, double xi, double h) {
  ShapeRows p;
  for (ElemVec* v : {&p.u, &p.du, &p.w, &p.dw, &p.ddw}) v->setZero(s.ndof);
  if (s.nu == 3) {
    const double N[3] = {(1 - xi) * (1 - 2 * xi), 4 * xi * (1 - xi), xi * (2 * xi - 1)};
    const double dN[3] = {(4 * xi - 3) / h, (4 - 8 * xi) / h, (4 * xi - 1) / h};
    for (int i = 0; i < 3; ++i) {
      p.u(s.u_dof[i]) = N[i];
      p.du(s.u_dof[i]) = dN[i];
    }
  } else {
    p.u(s.u_dof[0]) = 1 - xi;
    p.u(s.u_dof[1]) = xi;
    p.du(s.u_dof[0]) = -1 / h;
    p.du(s.u_dof[1]) = 1 / h;
  }
  // Hermite cubics in xi; theta DOFs scale with h.
  const double x2 = xi * xi, x3 = x2 * xi;
  const double H[4] = {1 - 3 * x2 + 2 * x3, h * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, h * (x3 - x2)};
  const double dH[4] = {(-6 * xi + 6 * x2) / h, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / h,
                        3 * x2 - 2 * xi};
  const double ddH[4] = {(-6 + 12 * xi) / (h * h), (-4 + 6 * xi) / h, (6 - 12 * xi) / (h * h),
                         (6 * xi - 2) / h};
  for (int i = 0; i < 4; ++i) {
    p.w(s.w_dof[i]) = H[i];
    p.dw(s.w_dof[i]) = dH[i];
    p.ddw(s.w_dof[i]) = ddH[i];
  }
  return p;
}

// Constitutive matrix [N_r N_t M_r M_t] = C [u', u/r, -w'', -w'/r].
Eigen::Matrix4d abd(const LaminateRegion& R) {
  Eigen::Matrix4d C;
  C << R.A11, R.A12, R.B11, R.B12,  //
      R.A12, R.A11, R.B12, R.B11,   //
      R.B11, R.B12, R.D11, R.D12,   //
      R.B12, R.B11, R.D12, R.D11;
  return C;
}

}  // namespace

struct AxisymmetricPlate::Impl {
  Laminate laminate;
  PlateFeOptions options;
  std::vector<LaminateRegion> regions;
  meshes::RadialMesh mesh;
  ElementShape shape;
  int dofs_per_element_step = 4;  // global offset between consecutive elements
  int full_dofs = 0;
  std::vector<int> free_index;  // full DOF -> free DOF or -1
  std::vector<int> full_index;  // free DOF -> full DOF
  SpMat K, M;
  Eigen::VectorXd volume_vector;  // g, V = g . x
  int center_w = -1;              // free index of w(0)
  // Factorised stiffness in slope-increment DOFs: the w slot of node i < ne holds
  // d_i = w(i+1) - w(i) instead of w(i) (w(Ro) = 0 for both edge supports, so
  // w(i) = -sum_{e >= i} d_e). Strains depend on w only through d, so the element
  // matrices carry no rigid translation whose rounding would act as a spurious
  // foundation: cond grows like (Ro/h)^2 instead of (Ro/h)^4. K_d = T^T K T.
  SpMat Kd;
  Factor factor;
  std::vector<int> w_slot;  // free index of the w slot of node i (i < ne), or -1

  // x = T y: slope-increment DOFs to nodal DOFs.
  Eigen::VectorXd to_nodal(const Eigen::VectorXd& y) const {
    Eigen::VectorXd x = y;
    double acc = 0.0;
    for (int i = static_cast<int>(w_slot.size()) - 1; i >= 0; --i) {
      acc -= y(w_slot[i]);
      x(w_slot[i]) = acc;
    }
    return x;
  }
  // T^T f: a nodal load to slope-increment DOFs, (T^T f)_d_e = -sum_{i <= e} f_w(i).
  Eigen::VectorXd to_increment_load(const Eigen::VectorXd& f) const {
    Eigen::VectorXd g = f;
    double acc = 0.0;
    for (std::size_t i = 0; i < w_slot.size(); ++i) {
      acc -= f(w_slot[i]);
      g(w_slot[i]) = acc;
    }
    return g;
  }
  // K^-1 f = T K_d^-1 T^T f.
  Eigen::VectorXd solve_nodal(const Eigen::VectorXd& f) const {
    return to_nodal(factor.solve(to_increment_load(f)));
  }

  int global_dof(int e, int local) const { return dofs_per_element_step * e + local; }
  // Full DOF index of u, w, theta at node i.
  int node_dof(int i, int which) const {
    return dofs_per_element_step * i + (which == 0 ? 0 : which == 1 ? 1 : 2);
  }

  void build();
  ElemVec element_load(int e, const PiezoResultants& p, double q) const;
};

void AxisymmetricPlate::Impl::build() {
  regions = laminate_regions(laminate);  // validates
  const std::vector<double> bp = region_breakpoints(laminate);
  mesh = meshes::make_radial_mesh(bp, options.mesh);
  shape = element_shape(options.membrane);
  dofs_per_element_step = options.membrane == MembraneInterpolation::quadratic ? 4 : 3;
  const int ne = mesh.element_count();
  full_dofs = dofs_per_element_step * ne + 3;

  // Constraints: axis u(0) = 0, w'(0) = 0; edge per support type.
  std::vector<char> fixed(full_dofs, 0);
  fixed[node_dof(0, 0)] = 1;
  fixed[node_dof(0, 2)] = 1;
  fixed[node_dof(ne, 1)] = 1;
  if (laminate.edge != EdgeCondition::simply_supported) fixed[node_dof(ne, 0)] = 1;  // u(Ro) = 0
  if (laminate.edge == EdgeCondition::clamped) fixed[node_dof(ne, 2)] = 1;           // w'(Ro) = 0
  detail::number_free_dofs(fixed, free_index, full_index);
  const int n = static_cast<int>(full_index.size());
  center_w = free_index[node_dof(0, 1)];

  // Sparsity pattern, built directly in compressed-column form. Element e owns the
  // contiguous full DOFs [step*e, step*e + ndof), and its matrix is dense, so column
  // j holds every free row whose full index lies in the union of the ranges of the
  // (one or two) elements containing j; free numbering is monotone, so that is a
  // contiguous run of free rows [first_row[j], last_row[j]].
  const int step = dofs_per_element_step, nd = shape.ndof;
  std::vector<int> first_row(n), last_row(n);
  for (int j = 0; j < n; ++j) {
    const int g = full_index[j];
    const int e_lo = std::max(0, (g - nd + step) / step), e_hi = std::min(ne - 1, g / step);
    int lo = step * e_lo, hi = step * e_hi + nd - 1;
    while (free_index[lo] < 0) ++lo;
    while (free_index[hi] < 0) --hi;
    first_row[j] = free_index[lo];
    last_row[j] = free_index[hi];
  }
  K.resize(n, n);
  Eigen::Index nnz = 0;
  for (int j = 0; j < n; ++j) nnz += last_row[j] - first_row[j] + 1;
  K.resizeNonZeros(nnz);
  {
    int* outer = K.outerIndexPtr();
    int* inner = K.innerIndexPtr();
    outer[0] = 0;
    for (int j = 0; j < n; ++j) {
      outer[j + 1] = outer[j] + (last_row[j] - first_row[j] + 1);
      for (int i = first_row[j]; i <= last_row[j]; ++i) inner[outer[j] + i - first_row[j]] = i;
    }
    std::fill(K.valuePtr(), K.valuePtr() + nnz, 0.0);
  }
  M = K;   // same pattern
  Kd = K;  // same pattern (the w_b column of each element is empty in increments)
  const int* outer = K.outerIndexPtr();
  w_slot.assign(ne, -1);
  for (int i = 0; i < ne; ++i) w_slot[i] = free_index[node_dof(i, 1)];

  volume_vector = Eigen::VectorXd::Zero(n);
  for (int e = 0; e < ne; ++e) {
    const LaminateRegion& R = regions[mesh.element_region[e]];
    const Eigen::Matrix4d C = abd(R);
    const double ra = mesh.nodes[e], h = mesh.element_size(e);
    ElemMat ke = ElemMat::Zero(nd, nd), me = ke, kd = ke;
    ElemVec ge = ElemVec::Zero(nd);
    for (std::size_t g = 0; g < kGaussX.size(); ++g) {
      const double r = ra + kGaussX[g] * h;
      const double wr = kTwoPi * kGaussW[g] * h * r;  // 2 pi r dr
      const ShapeRows p = shape_rows(shape, kGaussX[g], h);
      Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxElementDofs> B(4, nd);
      B.row(0) = p.du.transpose();                 // eps_r   = u'
      B.row(1) = p.u.transpose() / r;              // eps_t   = u / r
      B.row(2) = -p.ddw.transpose();               // kappa_r = -w''
      B.row(3) = -p.dw.transpose() / r;            // kappa_t = -w'/r
      ke.noalias() += wr * B.transpose() * C * B;  // k += B^T C B 2 pi r dr (strain energy)
      // Same energy in increments: w' and w'' see d = w_b - w_a through H3 alone
      // (H1 + H3 = 1), so the w_a column takes H3's rows and the w_b column is empty.
      Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxElementDofs> Bd = B;
      Bd.col(shape.w_dof[0]) = B.col(shape.w_dof[2]);
      Bd.col(shape.w_dof[2]).setZero();
      kd.noalias() += wr * Bd.transpose() * C * Bd;
      // m += [I0 (N N + H H) - I1 (N H' + H' N) + I2 H' H'] 2 pi r dr (kinetic energy)
      me.noalias() += wr * (R.I0 * (p.u * p.u.transpose() + p.w * p.w.transpose()) -
                            R.I1 * (p.u * p.dw.transpose() + p.dw * p.u.transpose()) +
                            R.I2 * p.dw * p.dw.transpose());
      ge += wr * p.w;  // V = int w 2 pi r dr
    }
    for (int b = 0; b < nd; ++b) {
      const int ib = free_index[global_dof(e, b)];
      if (ib < 0) continue;
      volume_vector(ib) += ge(b);
      for (int a = 0; a < nd; ++a) {
        const int ia = free_index[global_dof(e, a)];
        if (ia < 0) continue;
        const int pos = outer[ib] + ia - first_row[ib];
        K.valuePtr()[pos] += ke(a, b);
        Kd.valuePtr()[pos] += kd(a, b);
        M.valuePtr()[pos] += me(a, b);
      }
    }
  }
  if (laminate.edge == EdgeCondition::elastic) {
    // the mount's strain energy 1/2 k_theta w'(Ro)^2 2 pi Ro: on the edge slope's
    // diagonal (the slope DOF is the same in nodal and increment form)
    const int s = free_index[node_dof(ne, 2)];
    const double k = kTwoPi * laminate.outer_radius * laminate.edge_rotational_stiffness;
    K.coeffRef(s, s) += k;
    Kd.coeffRef(s, s) += k;
  }
  factor.compute(Kd);
  if (factor.info() != Eigen::Success) {
    throw SolverError("CHOLMOD factorisation of the plate stiffness K (slope increments)",
                      std::to_string(n) + " DOFs, " + std::to_string(ne) + " elements");
  }
}

ElemVec AxisymmetricPlate::Impl::element_load(int e, const PiezoResultants& pz, double q) const {
  const double ra = mesh.nodes[e], h = mesh.element_size(e);
  ElemVec fe = ElemVec::Zero(shape.ndof);
  for (std::size_t g = 0; g < kGaussX.size(); ++g) {
    const double r = ra + kGaussX[g] * h;
    const double wr = kTwoPi * kGaussW[g] * h * r;
    const ShapeRows p = shape_rows(shape, kGaussX[g], h);
    // f += B^T [N_p, N_p, M_p, M_p] 2 pi r dr   (piezo free resultants)
    fe += wr * (pz.N * (p.du + p.u / r) - pz.M * (p.ddw + p.dw / r));
    fe += wr * q * p.w;  // f += H q 2 pi r dr   (pressure)
  }
  return fe;
}

AxisymmetricPlate::AxisymmetricPlate(const Laminate& laminate, const PlateFeOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->laminate = laminate;
  impl_->options = options;
  impl_->build();
}
AxisymmetricPlate::~AxisymmetricPlate() = default;
AxisymmetricPlate::AxisymmetricPlate(AxisymmetricPlate&&) noexcept = default;
AxisymmetricPlate& AxisymmetricPlate::operator=(AxisymmetricPlate&&) noexcept = default;

const Laminate& AxisymmetricPlate::laminate() const { return impl_->laminate; }
const meshes::RadialMesh& AxisymmetricPlate::mesh() const { return impl_->mesh; }
int AxisymmetricPlate::dof_count() const { return static_cast<int>(impl_->K.rows()); }
const Eigen::SparseMatrix<double>& AxisymmetricPlate::stiffness() const { return impl_->K; }
const Eigen::SparseMatrix<double>& AxisymmetricPlate::mass() const { return impl_->M; }

Eigen::VectorXd AxisymmetricPlate::load_vector(const PlateLoad& load) const {
  const Impl& d = *impl_;
  validate(d.laminate, load);
  const double q = transverse_load(load);
  std::vector<PiezoResultants> pz(d.regions.size());
  for (std::size_t j = 0; j < d.regions.size(); ++j) {
    pz[j] = piezo_resultants(d.laminate, d.regions[j], load);
  }
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dof_count());
  for (int e = 0; e < d.mesh.element_count(); ++e) {
    const ElemVec fe = d.element_load(e, pz[d.mesh.element_region[e]], q);
    for (int a = 0; a < d.shape.ndof; ++a) {
      const int ia = d.free_index[d.global_dof(e, a)];
      if (ia >= 0) f(ia) += fe(a);
    }
  }
  return f;
}

double AxisymmetricPlate::center_deflection(const Eigen::VectorXd& x) const {
  return x(impl_->center_w);
}

double AxisymmetricPlate::displaced_volume(const Eigen::VectorXd& x) const {
  return impl_->volume_vector.dot(x);
}

double AxisymmetricPlate::condition_estimate() const {
  const Impl& d = *impl_;
  const Eigen::VectorXd dinv = d.Kd.diagonal().cwiseSqrt().cwiseInverse();  // S = D^-1/2 Kd D^-1/2
  const int n = dof_count(), iterations = 30;
  Eigen::VectorXd x = Eigen::VectorXd::Ones(n);
  double lmax = 0.0;
  for (int it = 0; it < iterations; ++it) {  // power iteration on S
    x.normalize();
    const Eigen::VectorXd y = dinv.asDiagonal() * (d.Kd * (dinv.asDiagonal() * x));
    lmax = x.dot(y);
    x = y;
  }
  x = Eigen::VectorXd::Ones(n);
  double lmin_inv = 0.0;
  for (int it = 0; it < iterations; ++it) {  // inverse iteration: S^-1 = D^1/2 K^-1 D^1/2
    x.normalize();
    const Eigen::VectorXd kx = x.cwiseQuotient(dinv);
    const Eigen::VectorXd y = d.factor.solve(kx).cwiseQuotient(dinv);
    lmin_inv = x.dot(y);
    x = y;
  }
  return lmax * lmin_inv;
}

double AxisymmetricPlate::static_capacitance() const {
  const Impl& d = *impl_;
  const Eigen::VectorXd f = load_vector(voltage_load(d.laminate, 1.0));
  const Eigen::VectorXd x = d.solve_nodal(f);
  if (d.factor.info() != Eigen::Success || !x.allFinite())
    throw SolverError("CHOLMOD solve of K x = f (capacitance)",
                      std::to_string(dof_count()) + " DOFs");
  return clamped_capacitance(d.laminate) + f.dot(x);  // Q = C0 U + f^T x, x = K^-1 f U
}

AxisymmetricStaticSolution AxisymmetricPlate::solve_static(const PlateLoad& load) const {
  const Impl& d = *impl_;
  const Eigen::VectorXd f = load_vector(load);
  const Eigen::VectorXd x = d.solve_nodal(f);
  if (d.factor.info() != Eigen::Success || !x.allFinite()) {
    throw SolverError("CHOLMOD solve of K x = f", std::to_string(dof_count()) + " DOFs");
  }
  AxisymmetricStaticSolution s;
  const int nn = d.mesh.node_count();
  s.r = d.mesh.nodes;
  s.w.assign(nn, 0.0);
  s.slope.assign(nn, 0.0);
  s.u.assign(nn, 0.0);
  for (int i = 0; i < nn; ++i) {
    auto value = [&](int which) {
      const int k = d.free_index[d.node_dof(i, which)];
      return k >= 0 ? x(k) : 0.0;
    };
    s.u[i] = value(0);
    s.w[i] = value(1);
    s.slope[i] = value(2);
  }
  s.center_deflection = center_deflection(x);
  s.displaced_volume = displaced_volume(x);
  return s;
}

StrokeCoefficients AxisymmetricPlate::stroke_coefficients(Face pressure_face) const {
  return stroke_coefficients(voltage_load(impl_->laminate, 1.0), pressure_face);
}

StrokeCoefficients AxisymmetricPlate::stroke_coefficients(const PlateLoad& per_volt_drive,
                                                          Face pressure_face) const {
  PlateLoad drive = per_volt_drive;
  drive.pressure = 0.0;
  const AxisymmetricStaticSolution sv = solve_static(drive);
  const AxisymmetricStaticSolution sp = solve_static(pressure_load(1.0, pressure_face));
  StrokeCoefficients c;
  c.pressure_face = pressure_face;
  c.center_deflection_per_volt = sv.center_deflection;
  c.stroke_volume_per_volt = sv.displaced_volume;
  c.center_deflection_per_pascal = sp.center_deflection;
  c.stroke_volume_per_pascal = sp.displaced_volume;
  return c;
}

AxisymmetricModes AxisymmetricPlate::solve_modes(const ModalOptions& options) const {
  const Impl& d = *impl_;
  const int n = dof_count();
  MICROCOMP_REQUIRE(options.count >= 1 && options.count < n / 2, "modes.count",
                    "must be between 1 and " + std::to_string(n / 2 - 1) + ", got " +
                        std::to_string(options.count));
  MICROCOMP_REQUIRE(std::isfinite(options.shift_hz) && options.shift_hz >= 0.0, "modes.shift_hz",
                    "must be >= 0 Hz");
  MICROCOMP_REQUIRE(options.tolerance > 0.0, "modes.tolerance", "must be > 0");
  MICROCOMP_REQUIRE(options.max_iterations >= 1, "modes.max_iterations", "must be >= 1");
  MICROCOMP_REQUIRE(d.M.nonZeros() > 0 && d.M.diagonal().minCoeff() > 0.0, "laminate.layers",
                    "modes need a positive density in every region");

  detail::ShiftInvertOptions so;
  so.count = options.count;
  so.sigma = std::pow(kTwoPi * options.shift_hz, 2);
  so.tolerance = options.tolerance;
  so.max_iterations = options.max_iterations;
  const detail::Eigenpairs eig = detail::shift_invert_eigenpairs(
      d.K, d.M, [&d](const Eigen::VectorXd& v) { return d.solve_nodal(v); }, so);
  const int nev = options.count;

  AxisymmetricModes m;
  m.shapes.resize(n, nev);
  const int nn = d.mesh.node_count();
  for (int k = 0; k < nev; ++k) {
    Eigen::VectorXd phi = eig.vectors.col(k);        // phi^T M phi = 1
    if (d.volume_vector.dot(phi) < 0.0) phi = -phi;  // sign: positive volume
    const double lam = eig.lambda(k);
    m.shapes.col(k) = phi;
    m.omega_squared.push_back(lam);
    m.frequency.push_back(std::sqrt(lam) / kTwoPi);
    std::vector<double> w(nn, 0.0);
    for (int i = 0; i < nn; ++i) {
      const int idx = d.free_index[d.node_dof(i, 1)];
      w[i] = idx >= 0 ? phi(idx) : 0.0;
    }
    m.w.push_back(std::move(w));
    m.center_deflection.push_back(phi(d.center_w));
    m.volume.push_back(d.volume_vector.dot(phi));
  }
  return m;
}

PlateReceptances AxisymmetricPlate::receptances(const AxisymmetricModes& modes,
                                                const PlateLoad& drive,
                                                const HarmonicOptions& options) const {
  const Impl& d = *impl_;
  MICROCOMP_REQUIRE(options.damping_ratio >= 0.0 && options.damping_ratio < 1.0,
                    "harmonic.damping_ratio",
                    "must satisfy 0 <= zeta < 1, got " + std::to_string(options.damping_ratio));
  MICROCOMP_REQUIRE(modes.shapes.rows() == dof_count() && !modes.omega_squared.empty(), "modes",
                    "modal solution does not belong to this plate");
  const int nm = static_cast<int>(modes.omega_squared.size());
  const Eigen::VectorXd f = load_vector(drive);
  PlateReceptances r;
  r.center_deflection.damping_ratio = r.stroke_volume.damping_ratio = options.damping_ratio;
  r.center_deflection.omega_squared = r.stroke_volume.omega_squared = modes.omega_squared;
  for (int k = 0; k < nm; ++k) {
    const double part = modes.shapes.col(k).dot(f);  // phi_k^T f
    r.center_deflection.modal_weight.push_back(modes.center_deflection[k] * part);
    r.stroke_volume.modal_weight.push_back(modes.volume[k] * part);
  }
  // Residual flexibility: static response minus the static part of the kept modes.
  if (options.residual_flexibility) {
    const Eigen::VectorXd xs = d.solve_nodal(f);
    r.center_deflection.residual = center_deflection(xs) - r.center_deflection.static_value();
    r.stroke_volume.residual = displaced_volume(xs) - r.stroke_volume.static_value();
  }
  return r;
}

FrequencyResponse AxisymmetricPlate::harmonic_response(const AxisymmetricModes& modes,
                                                       const PlateLoad& drive,
                                                       std::span<const double> frequencies_hz,
                                                       const HarmonicOptions& options) const {
  for (std::size_t i = 0; i < frequencies_hz.size(); ++i) {
    MICROCOMP_REQUIRE(std::isfinite(frequencies_hz[i]) && frequencies_hz[i] > 0.0,
                      "frequencies[" + std::to_string(i) + "]",
                      "sweep frequencies must be > 0 Hz, got " + std::to_string(frequencies_hz[i]));
  }
  const PlateReceptances r = receptances(modes, drive, options);
  FrequencyResponse out;
  out.frequency.assign(frequencies_hz.begin(), frequencies_hz.end());
  for (double fhz : frequencies_hz) {
    out.center_deflection.push_back(r.center_deflection.at(fhz));
    out.stroke_volume.push_back(r.stroke_volume.at(fhz));
  }
  if (options.preload) {
    const AxisymmetricStaticSolution pre = solve_static(*options.preload);
    out.preload_center_deflection = pre.center_deflection;
    out.preload_stroke_volume = pre.displaced_volume;
  }
  return out;
}

namespace {
/// Electrodes to have a capacitance: at least one piezo layer, each with eps33^T
/// (a passive plate has none).
bool has_electrodes_with_permittivity(const Laminate& laminate) {
  bool piezo = false;
  for (const AnnularLayer& l : laminate.layers) {
    if (l.piezoelectric && !l.permittivity) return false;
    piezo = piezo || l.piezoelectric;
  }
  return piezo;
}
}  // namespace

DiaphragmCharacterization characterize_diaphragm(const Laminate& laminate,
                                                 const DiaphragmOptions& options) {
  MICROCOMP_REQUIRE(options.frequency_points >= 2, "diaphragm.frequency_points", "must be >= 2");
  MICROCOMP_REQUIRE(options.f_min >= 0.0 && options.f_max >= 0.0, "diaphragm.f_min",
                    "sweep limits must be >= 0 Hz (0 = automatic)");
  const AxisymmetricPlate plate(laminate, options.fe);
  DiaphragmCharacterization c;
  c.elements = plate.mesh().element_count();
  c.dofs = plate.dof_count();
  c.fe = plate.stroke_coefficients(options.pressure_face);
  c.clpt = clpt_stroke_coefficients(laminate, options.pressure_face);
  ModalOptions mo;
  mo.count = options.mode_count;
  c.modes = plate.solve_modes(mo);
  const PlateLoad unit_drive = voltage_load(laminate, 1.0);
  const Eigen::VectorXd per_volt_force = plate.load_vector(unit_drive);
  for (Eigen::Index k = 0; k < c.modes.shapes.cols(); ++k)
    c.modal_force_per_volt.push_back(c.modes.shapes.col(k).dot(per_volt_force));
  c.per_volt = plate.solve_static(unit_drive);
  c.per_pascal = plate.solve_static(pressure_load(1.0, options.pressure_face));
  if (has_electrodes_with_permittivity(laminate)) {
    c.clamped_capacitance = clamped_capacitance(laminate);
    c.free_capacitance = free_capacitance(laminate);
    c.static_capacitance = plate.static_capacitance();
  }
  const double f1 = c.modes.frequency.front();
  const double fmin = options.f_min > 0.0 ? options.f_min : 0.2 * f1;
  const double fmax = options.f_max > 0.0 ? options.f_max : 2.0 * f1;
  MICROCOMP_REQUIRE(fmax > fmin, "diaphragm.f_max", "must exceed f_min");
  std::vector<double> freqs(options.frequency_points);
  for (int i = 0; i < options.frequency_points; ++i) {
    freqs[i] = fmin + (fmax - fmin) * i / (options.frequency_points - 1);
  }
  HarmonicOptions ho;
  ho.damping_ratio = options.damping_ratio;
  c.per_volt_receptance = plate.receptances(c.modes, unit_drive, ho);
  if (options.pressure != 0.0) ho.preload = pressure_load(options.pressure, options.pressure_face);
  c.response =
      plate.harmonic_response(c.modes, voltage_load(laminate, options.drive_voltage), freqs, ho);
  c.blocking_pressure_at_drive = blocking_pressure(c.fe, options.drive_voltage);
  c.stroke_cancelling_pressure_at_drive = stroke_cancelling_pressure(c.fe, options.drive_voltage);
  c.stroke_volume_at_drive = stroke_volume(c.fe, options.drive_voltage, options.pressure);
  return c;
}

}  // namespace microcomp::fem
