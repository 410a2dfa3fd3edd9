// A sparse LU of a square matrix (UMFPACK) that solves with the matrix and with
// its transpose. Eigen's UmfPackLU solves with the matrix only; the error
// estimate of a Navier-Stokes flux needs the adjoint A^T z = g, and the LU of a
// nearby Jacobian that Newton already holds serves for it.
#pragma once

#include <umfpack.h>

#include <Eigen/SparseCore>

namespace microcomp::cfd {

class SparseLu {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  /// Symmetric strategy (AMD on A + A^T): the FE patterns here are structurally
  /// symmetric. No iterative refinement inside UMFPACK: Newton corrects its own
  /// steps, and the adjoint is refined by its caller.
  SparseLu() {
    umfpack_di_defaults(control_);
    control_[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC;
    control_[UMFPACK_IRSTEP] = 0;
  }
  ~SparseLu() {
    release_factors();
    if (symbolic_ != nullptr) umfpack_di_free_symbolic(&symbolic_);
  }
  SparseLu(const SparseLu&) = delete;
  SparseLu& operator=(const SparseLu&) = delete;

  /// Factorises the compressed matrix a. The pattern is analysed on the first
  /// call and kept, so every later matrix must have a's pattern. False (and no
  /// factors) if a is singular or UMFPACK fails.
  bool factorize(const Matrix& a) {
    if (symbolic_ == nullptr &&
        umfpack_di_symbolic(int(a.rows()), int(a.cols()), a.outerIndexPtr(), a.innerIndexPtr(),
                            a.valuePtr(), &symbolic_, control_, nullptr) != UMFPACK_OK) {
      symbolic_ = nullptr;
      return false;
    }
    release_factors();
    if (umfpack_di_numeric(a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), symbolic_, &numeric_,
                           control_, nullptr) != UMFPACK_OK) {
      release_factors();
      return false;
    }
    return true;
  }

  bool has_factors() const { return numeric_ != nullptr; }

  /// x with A x = b (transposed: A^T x = b) for the factorised A.
  Eigen::VectorXd solve(const Eigen::VectorXd& b, bool transposed = false) const {
    Eigen::VectorXd x(b.size());
    umfpack_di_solve(transposed ? UMFPACK_At : UMFPACK_A, nullptr, nullptr, nullptr, x.data(),
                     b.data(), numeric_, control_, nullptr);
    return x;
  }

 private:
  void release_factors() {
    if (numeric_ != nullptr) umfpack_di_free_numeric(&numeric_);
    numeric_ = nullptr;
  }

  double control_[UMFPACK_CONTROL];
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
};

}  // namespace microcomp::cfd
