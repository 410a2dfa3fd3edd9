// Private: the one Ceres driver behind every fit (solve, robust re-solve,
// covariance, result). Not installed; Ceres never reaches a public header.
#pragma once

#include <ceres/ceres.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/fit/fit_result.hpp"

namespace microcomp::fit::detail {

/// One unknown, solved as u = x / scale.
struct ParameterSpec {
  std::string name;
  std::string unit;
  double initial = 0.0;                                     // SI
  double scale = 1.0;                                       // > 0
  double lower = -std::numeric_limits<double>::infinity();  // SI
  double upper = std::numeric_limits<double>::infinity();   // SI
};

struct ProblemSpec {
  std::vector<ParameterSpec> parameters;
  std::size_t points = 0;
  /// Per-point sigma of the data (weighted fit) or empty (unweighted).
  std::vector<double> sigmas;
  /// Typical magnitude of the data, normalises unweighted residuals (> 0).
  double data_scale = 1.0;
  std::string residual_unit;
  /// Adds the residual blocks on the scaled block u (size p): residual i is
  /// (model_i(x) - data_i) * inverse_scale[i], with `loss` (nullptr = none;
  /// one loss object may be shared, the problem owns it).
  std::function<void(ceres::Problem& problem, double* u, const std::vector<double>& inverse_scale,
                     ceres::LossFunction* loss)>
      add_residuals;
  /// model_i(x) - data_i in the data unit, for every point, at x (SI).
  std::function<std::vector<double>(const std::vector<double>& x)> raw_residuals;
};

/// Solves, re-solves with the robust loss if asked, computes the covariance and
/// fills a FitResult (parameters, correlation, residual statistics).
FitResult solve(const ProblemSpec& spec, const FitOptions& options);

/// A derived quantity q = f(x) with sigma^2 = g^T C g, g = df/dx at the solution.
Estimate propagate(const FitResult& result, std::string name, std::string unit, double value,
                   const std::vector<double>& gradient);

/// Throws InputError(field, "must be finite, got ...") unless v is finite.
inline void require_finite(double v, const std::string& field) {
  if (!std::isfinite(v))
    throw InputError(field, "must be a finite number, got " + std::to_string(v));
}

/// Checks the per-point sigmas: all zero (unweighted) or all > 0 and finite.
/// Returns true if weighted.
bool check_sigmas(const std::vector<double>& sigmas, const std::string& field_prefix,
                  const std::string& field_name);

/// Throws InputError unless points >= parameters.
void require_enough_points(std::size_t points, std::size_t parameters, const std::string& field);

}  // namespace microcomp::fit::detail
