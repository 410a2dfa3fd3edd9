// A black-box least-squares fit: any model that maps a parameter vector to a
// residual vector (e.g. "run the lumped compressor and subtract the measured
// curve"), differentiated numerically (central differences), with bounds and
// the covariance of the estimate. Used by the pipeline for lumped calibration.
//
//   minimise  sum_i rho( r_i(x) )   subject to  lower <= x <= upper
//
// The parameters are solved in scaled form u = x / scale so that step sizes and
// trust regions are O(1) whatever the units (beta ~ 1e-10 kg/(s Pa), C_f ~ 1).
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "microcomp/fit/fit_result.hpp"

namespace microcomp::fit {

struct BlackBoxParameter {
  std::string name;
  std::string unit;      // SI spelling, for the report
  double initial = 0.0;  // first guess, SI
  double scale = 1.0;    // typical magnitude (> 0); also sets the difference step
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

struct BlackBoxProblem {
  std::vector<BlackBoxParameter> parameters;
  std::size_t residual_count = 0;  // N, fixed for every evaluation
  /// residuals(x, r): fill r (size residual_count) for parameters x (SI).
  /// Return false if the model cannot be evaluated at x (Ceres then shrinks its
  /// step); an exception aborts the fit and propagates.
  std::function<bool(const std::vector<double>& x, std::vector<double>& r)> residuals;
  /// true if r is already divided by each point's sigma (chi units): the
  /// covariance is then not rescaled by s^2.
  bool residuals_are_weighted = false;
  std::string residual_unit = "-";
  /// Relative step of the central differences, applied to u = x / scale. The
  /// model is never called outside [lower, upper]: a difference point beyond a
  /// bound is clamped onto it.
  double relative_step = 1e-6;
};

/// Fits problem.parameters. Throws InputError for an ill-posed problem (no
/// parameters, residual_count < number of parameters, scale <= 0, initial guess
/// outside its bounds or not finite) and if the model returns a non-finite
/// residual at the initial guess.
FitResult fit_black_box(const BlackBoxProblem& problem, const FitOptions& options = {});

}  // namespace microcomp::fit
