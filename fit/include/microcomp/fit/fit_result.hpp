// What every fit in microcomp::fit returns, and the options every fit takes.
//
// A fit is a weighted nonlinear least-squares problem solved with Ceres
// (Levenberg-Marquardt). Its parameters carry a 1-sigma uncertainty from the
// covariance of the estimate, C = (J^T J)^-1 at the solution (Ceres
// Covariance, dense SVD). When the data have no stated uncertainties (the
// usual case) C is scaled by the residual variance s^2 = SSR / (N - p), so the
// sigma reflects the scatter the data actually show. A result defaults to
// failure: `converged` is true only when Ceres reports convergence, and a fit
// that stopped early says so in `message` (it never returns its initial guess
// as a success).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace microcomp::fit {

/// Robust loss on the residuals r (in units of the noise level, see FitOptions).
enum class RobustLoss {
  none,    // plain least squares, rho(r) = r^2
  huber,   // quadratic inside loss_scale, linear outside
  cauchy,  // rho(r) = c^2 log(1 + r^2/c^2): outliers barely count
};

struct FitOptions {
  RobustLoss loss = RobustLoss::none;
  /// Loss scale in units of the noise level: the given data sigmas when the
  /// fit has them, else the robust (MAD) residual scale of a first plain fit.
  /// 1.345 (Huber) and 2.385 (Cauchy) keep 95% efficiency on Gaussian noise.
  double loss_scale = 1.345;
  int max_iterations = 200;
  double function_tolerance = 1e-12;   // relative change of the cost
  double gradient_tolerance = 1e-14;   // max-norm of the projected gradient
  double parameter_tolerance = 1e-12;  // relative change of the parameters
};

/// Throws InputError unless loss_scale > 0, max_iterations >= 1, tolerances >= 0.
void validate(const FitOptions& options);

/// A named value with its one-sigma uncertainty, SI unit.
struct Estimate {
  std::string name;
  std::string unit;  // SI spelling, "-" for dimensionless
  double value = 0.0;
  double sigma = 0.0;  // one standard deviation; 0 if covariance_ok is false
};

struct FitResult {
  bool converged = false;
  std::string termination = "not solved";  // Ceres termination type
  std::string message = "not solved";      // Ceres message, or why the fit failed
  int iterations = 0;
  /// The fitted parameters (the problem's unknowns), in order.
  std::vector<Estimate> parameters;
  /// Quantities computed from the parameters (e.g. a1 from xi1), with the
  /// propagated sigma (linear propagation through the full covariance).
  std::vector<Estimate> derived;
  /// Correlation matrix of `parameters`, rho_ij = C_ij / (sigma_i sigma_j).
  std::vector<std::vector<double>> correlation;
  bool covariance_ok = false;  // false when J^T J is singular (unidentifiable)
  /// Parameters that ended on a bound (e.g. beta = 0): the fit is then the best
  /// the bounds allow, and their sigma is only indicative. Also named in message.
  std::vector<std::string> at_bound;
  bool weighted = false;        // true when the data gave their own sigmas
  std::size_t points = 0;       // N, the number of residuals
  double residual_rms = 0.0;    // sqrt(SSR/N) of the unweighted residuals, in the data unit
  std::string residual_unit;    // SI unit of the residuals ("Pa", "m", "kg/s")
  double residual_sigma = 0.0;  // s = sqrt(SSR/(N - p)) of the unweighted residuals

  /// The parameter or derived estimate with this name; throws std::out_of_range.
  const Estimate& estimate(std::string_view name) const;
};

}  // namespace microcomp::fit
