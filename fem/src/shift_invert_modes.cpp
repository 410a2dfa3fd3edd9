#include "shift_invert_modes.hpp"

#include <Spectra/SymGEigsShiftSolver.h>

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "microcomp/core/errors.hpp"

namespace microcomp::fem::detail {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Factor = Eigen::CholmodDecomposition<SpMat, Eigen::Lower>;
using StaticSolve = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

// Eigen operator (K - sigma M)^{-1} for Spectra, on CHOLMOD factors. For
// sigma = 0 it applies the caller's static solve (its factor of K, possibly in
// transformed DOFs); otherwise it factorises K - sigma M.
class CholmodShiftInvert {
 public:
  using Scalar = double;
  CholmodShiftInvert(const SpMat& K, const SpMat& M, const StaticSolve& k_solve)
      : K_(K), M_(M), k_solve_(k_solve) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double sigma) {
    if (sigma == 0.0) {
      active_ = nullptr;
      return;
    }
    // K - sigma M may be indefinite above the first mode: LDL^T.
    shifted_ = std::make_unique<Factor>();
    shifted_->setMode(Eigen::CholmodLDLt);
    const SpMat A = K_ - sigma * M_;
    shifted_->compute(A);
    if (shifted_->info() != Eigen::Success) {
      std::ostringstream s;
      s << "sigma = " << sigma << " (rad/s)^2, " << K_.rows() << " DOFs";
      throw SolverError("CHOLMOD factorisation of K - sigma M", s.str());
    }
    active_ = shifted_.get();
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    if (active_ == nullptr) {
      y = k_solve_(x);
    } else {
      y = active_->solve(x);
    }
  }

 private:
  const SpMat& K_;
  const SpMat& M_;
  const StaticSolve& k_solve_;
  std::unique_ptr<Factor> shifted_;
  const Factor* active_ = nullptr;
};

// y = M x for Spectra's B-inner products, M symmetric and stored whole (both
// triangles, as the assemblers build it). Taken as M^T x (the same vector) each
// y_i is one column's dot product with x, read in place: no copy of M, and every
// y_i summed in one order whatever the thread count. Spectra calls this once or
// twice per Arnoldi step, about as often as the factor solve.
class SymmetricMassProduct {
 public:
  using Scalar = double;
  explicit SymmetricMassProduct(const SpMat& M) : M_(M) {}
  Eigen::Index rows() const { return M_.rows(); }
  Eigen::Index cols() const { return M_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, cols());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    y.noalias() = M_.transpose() * x;
  }

 private:
  const SpMat& M_;
};

}  // namespace

Eigenpairs shift_invert_eigenpairs(const SpMat& K, const SpMat& M, const StaticSolve& k_solve,
                                   const ShiftInvertOptions& options) {
  const int n = static_cast<int>(K.rows());
  const int nev = options.count;
  CholmodShiftInvert op(K, M, k_solve);
  SymmetricMassProduct bop(M);
  const int ncv = std::min(n, std::max(2 * nev + 1, 20));
  Spectra::SymGEigsShiftSolver<CholmodShiftInvert, SymmetricMassProduct,
                               Spectra::GEigsMode::ShiftInvert>
      eig(op, bop, nev, ncv, options.sigma);
  eig.init();
  const Eigen::Index nconv = eig.compute(Spectra::SortRule::LargestMagn, options.max_iterations,
                                         options.tolerance, Spectra::SortRule::SmallestAlge);
  if (eig.info() != Spectra::CompInfo::Successful || nconv < nev) {
    std::ostringstream s;
    s << nconv << " of " << nev << " modes converged after " << eig.num_iterations()
      << " restarts (tol " << options.tolerance << ", " << n << " DOFs)";
    throw SolverError("Spectra shift-invert eigen solve", s.str());
  }
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const Eigen::MatrixXd vecs = eig.eigenvectors();
  std::vector<int> order(nev);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lambda(a) < lambda(b); });
  Eigenpairs out;
  out.lambda.resize(nev);
  out.vectors.resize(n, nev);
  for (int k = 0; k < nev; ++k) {
    const double lam = lambda(order[k]);
    if (!(lam > 0.0)) {
      throw SolverError(
          "Spectra shift-invert eigen solve",
          "non-positive eigenvalue " + std::to_string(lam) + " (mode " + std::to_string(k) + ")");
    }
    Eigen::VectorXd phi = vecs.col(order[k]);
    phi /= std::sqrt(phi.dot(M * phi));  // phi^T M phi = 1
    out.lambda(k) = lam;
    out.vectors.col(k) = phi;
  }
  return out;
}

}  // namespace microcomp::fem::detail
