// Private to fem/: the CHOLMOD + Spectra glue shared by the plate solvers
// (AxisymmetricPlate, PlanformPlate). Lowest generalised eigenpairs of
// K phi = lambda M phi near a shift sigma by Spectra's SymGEigsShiftSolver in
// shift-invert mode, (K - sigma M)^-1 applied by CHOLMOD.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>

namespace microcomp::fem::detail {

struct ShiftInvertOptions {
  int count = 5;              ///< eigenpairs wanted (1 <= count < n/2; the caller checks)
  double sigma = 0.0;         ///< shift, (rad/s)^2; 0 = use `k_solve` (the caller's factor of K)
  double tolerance = 1e-10;   ///< Spectra relative tolerance on the Ritz values
  int max_iterations = 1000;  ///< Spectra restarts
};

/// Eigenvalues ascending, vectors M-normalised (phi^T M phi = 1), one column each.
struct Eigenpairs {
  Eigen::VectorXd lambda;
  Eigen::MatrixXd vectors;
};

/// @param k_solve  x -> K^-1 x with the caller's factorisation (used when sigma == 0;
///                 for sigma != 0 K - sigma M is factorised here by CHOLMOD LDL^T)
/// @throws SolverError if CHOLMOD fails on K - sigma M, Spectra does not converge, or an
///         eigenvalue is not positive (K singular on the free DOFs)
Eigenpairs shift_invert_eigenpairs(
    const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M,
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& k_solve,
    const ShiftInvertOptions& options);

}  // namespace microcomp::fem::detail
