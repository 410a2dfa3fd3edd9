#include "solve.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace microcomp::fit {

void validate(const FitOptions& options) {
  MICROCOMP_REQUIRE(options.loss_scale > 0.0 && std::isfinite(options.loss_scale),
                    "options.loss_scale", "must be > 0, got " + std::to_string(options.loss_scale));
  MICROCOMP_REQUIRE(options.max_iterations >= 1, "options.max_iterations",
                    "must be >= 1, got " + std::to_string(options.max_iterations));
  MICROCOMP_REQUIRE(options.function_tolerance >= 0.0 && options.gradient_tolerance >= 0.0 &&
                        options.parameter_tolerance >= 0.0,
                    "options.tolerances", "must be >= 0");
}

const Estimate& FitResult::estimate(std::string_view name) const {
  for (const auto& e : parameters)
    if (e.name == name) return e;
  for (const auto& e : derived)
    if (e.name == name) return e;
  throw std::out_of_range("fit result has no estimate named '" + std::string(name) + "'");
}

}  // namespace microcomp::fit

namespace microcomp::fit::detail {
namespace {

struct Stage {
  ceres::Solver::Summary summary;
  std::vector<double> u;
  std::vector<double> inverse_scale;
  bool robust = false;
};

ceres::LossFunction* make_loss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::huber:
      return new ceres::HuberLoss(scale);
    case RobustLoss::cauchy:
      return new ceres::CauchyLoss(scale);
    case RobustLoss::none:
      break;
  }
  return nullptr;
}

std::vector<double> to_si(const ProblemSpec& spec, const std::vector<double>& u) {
  std::vector<double> x(u.size());
  for (std::size_t j = 0; j < u.size(); ++j) x[j] = u[j] * spec.parameters[j].scale;
  return x;
}

// Builds a problem on u (owned by the caller), with bounds, and solves it.
void run_stage(const ProblemSpec& spec, const FitOptions& options, Stage& stage,
               std::unique_ptr<ceres::Problem>& problem_out, ceres::LossFunction* loss) {
  auto problem = std::make_unique<ceres::Problem>();
  spec.add_residuals(*problem, stage.u.data(), stage.inverse_scale, loss);
  for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
    const auto& p = spec.parameters[j];
    if (std::isfinite(p.lower))
      problem->SetParameterLowerBound(stage.u.data(), static_cast<int>(j), p.lower / p.scale);
    if (std::isfinite(p.upper))
      problem->SetParameterUpperBound(stage.u.data(), static_cast<int>(j), p.upper / p.scale);
  }
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solve(so, problem.get(), &stage.summary);
  problem_out = std::move(problem);
}

bool stage_converged(const ceres::Solver::Summary& s) {
  return s.termination_type == ceres::CONVERGENCE && s.IsSolutionUsable();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}

}  // namespace

bool check_sigmas(const std::vector<double>& sigmas, const std::string& field_prefix,
                  const std::string& field_name) {
  std::size_t positive = 0;
  for (std::size_t i = 0; i < sigmas.size(); ++i) {
    const std::string field = field_prefix + "[" + std::to_string(i) + "]." + field_name;
    require_finite(sigmas[i], field);
    MICROCOMP_REQUIRE(sigmas[i] >= 0.0, field,
                      "must be >= 0 (0 = unknown), got " + std::to_string(sigmas[i]));
    if (sigmas[i] > 0.0) ++positive;
  }
  if (positive == 0) return false;
  MICROCOMP_REQUIRE(positive == sigmas.size(), field_prefix + "." + field_name,
                    "give a sigma for every point or for none (" + std::to_string(positive) +
                        " of " + std::to_string(sigmas.size()) + " given)");
  return true;
}

void require_enough_points(std::size_t points, std::size_t parameters, const std::string& field) {
  MICROCOMP_REQUIRE(points >= parameters, field,
                    "needs at least " + std::to_string(parameters) + " points for " +
                        std::to_string(parameters) + " parameters, got " + std::to_string(points));
}

namespace {

// The scaled unknowns u = x / scale at the first guess and the residual scales
// (1 / sigma, or 1 / data_scale); checks the guess and that the model is finite there.
Stage initial_stage(const ProblemSpec& spec) {
  const std::size_t p = spec.parameters.size(), n = spec.points;
  const bool weighted = !spec.sigmas.empty();
  Stage stage;
  stage.u.resize(p);
  for (std::size_t j = 0; j < p; ++j) {
    const auto& s = spec.parameters[j];
    MICROCOMP_REQUIRE(s.scale > 0.0 && std::isfinite(s.scale), "parameters." + s.name + ".scale",
                      "must be > 0, got " + std::to_string(s.scale));
    MICROCOMP_REQUIRE(
        std::isfinite(s.initial) && s.initial >= s.lower && s.initial <= s.upper,
        "parameters." + s.name + ".initial",
        "initial guess " + std::to_string(s.initial) + " is not finite or outside its bounds");
    stage.u[j] = s.initial / s.scale;
  }
  stage.inverse_scale.assign(n, 1.0 / spec.data_scale);
  if (weighted)
    for (std::size_t i = 0; i < n; ++i) stage.inverse_scale[i] = 1.0 / spec.sigmas[i];

  // A model that cannot be evaluated at the first guess is an input problem.
  {
    const auto r0 = spec.raw_residuals(to_si(spec, stage.u));
    for (std::size_t i = 0; i < r0.size(); ++i)
      MICROCOMP_REQUIRE(
          std::isfinite(r0[i]), "initial_guess",
          "the model is not finite at the first guess (residual " + std::to_string(i) + ")");
  }
  return stage;
}

// Covariance of u, then of x: sigmas and correlations into result (or a message
// saying why there are none).
void add_covariance(const ProblemSpec& spec, Stage& stage, ceres::Problem& problem,
                    const std::vector<double>& raw, FitResult& result) {
  const std::size_t p = spec.parameters.size(), n = spec.points;
  const bool weighted = !spec.sigmas.empty();
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = 0;  // a singular J^T J fails: the parameters are not identifiable
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks{{stage.u.data(), stage.u.data()}};
  Eigen::MatrixXd cu(p, p);
  // Weighted data fix the noise level themselves, so N = p still has a covariance;
  // unweighted data need N > p to estimate s^2.
  const bool enough = weighted ? n >= p : n > p;
  bool cov_ok = enough && covariance.Compute(blocks, &problem) &&
                covariance.GetCovarianceBlock(stage.u.data(), stage.u.data(), cu.data());
  if (!cov_ok) {
    result.message += enough ? "; covariance singular: parameters not identifiable from these data"
                             : "; no degrees of freedom (N = p): no covariance";
    return;
  }
  // Ceres stores the block row-major; cu is symmetric so the layout does not matter.
  double factor = 1.0;  // weighted: residuals are already in sigma units
  if (!weighted) {
    double ssr_problem = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = raw[i] * stage.inverse_scale[i];
      ssr_problem += r * r;
    }
    factor = ssr_problem / static_cast<double>(n - p);  // s^2 = SSR / (N - p)
  }
  std::vector<double> sigma(p);
  for (std::size_t j = 0; j < p; ++j) {
    const double var = cu(j, j) * factor * spec.parameters[j].scale * spec.parameters[j].scale;
    sigma[j] = std::sqrt(std::max(var, 0.0));
    result.parameters[j].sigma = sigma[j];
  }
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = 0; b < p; ++b) {
      const double d = std::sqrt(cu(a, a) * cu(b, b));
      result.correlation[a][b] = d > 0.0 ? cu(a, b) / d : (a == b ? 1.0 : 0.0);
    }
  result.covariance_ok =
      std::all_of(sigma.begin(), sigma.end(), [](double s) { return std::isfinite(s); });
  if (!result.covariance_ok) result.message += "; covariance not finite";
}

}  // namespace

FitResult solve(const ProblemSpec& spec, const FitOptions& options) {
  validate(options);
  const std::size_t p = spec.parameters.size();
  const std::size_t n = spec.points;
  const bool weighted = !spec.sigmas.empty();
  FitResult result;
  result.points = n;
  result.weighted = weighted;
  result.residual_unit = spec.residual_unit;

  Stage stage = initial_stage(spec);

  // Stage 1: plain least squares.
  std::unique_ptr<ceres::Problem> problem;
  run_stage(spec, options, stage, problem, nullptr);
  bool ok = stage_converged(stage.summary);

  // Stage 2: robust loss, residuals in units of the noise level.
  if (ok && options.loss != RobustLoss::none) {
    if (!weighted) {
      const auto r = spec.raw_residuals(to_si(spec, stage.u));
      std::vector<double> a(r.size());
      for (std::size_t i = 0; i < r.size(); ++i) a[i] = std::abs(r[i]);
      const double s0 = 1.4826 * median(a);  // MAD scale: robust to the outliers
      if (s0 > 0.0) stage.inverse_scale.assign(n, 1.0 / s0);
    }
    run_stage(spec, options, stage, problem, make_loss(options.loss, options.loss_scale));
    ok = stage_converged(stage.summary);
  }

  const auto& summary = stage.summary;
  result.termination = ceres::TerminationTypeToString(summary.termination_type);
  result.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  const std::vector<double> x = to_si(spec, stage.u);

  // Residual statistics in the data unit.
  const auto raw = spec.raw_residuals(x);
  double ssr = 0.0;
  for (double r : raw) ssr += r * r;
  result.residual_rms = n > 0 ? std::sqrt(ssr / static_cast<double>(n)) : 0.0;
  result.residual_sigma = n > p ? std::sqrt(ssr / static_cast<double>(n - p)) : 0.0;

  result.parameters.resize(p);
  for (std::size_t j = 0; j < p; ++j) {
    result.parameters[j].name = spec.parameters[j].name;
    result.parameters[j].unit = spec.parameters[j].unit;
    result.parameters[j].value = x[j];
  }
  result.correlation.assign(p, std::vector<double>(p, 0.0));
  for (std::size_t j = 0; j < p; ++j) result.correlation[j][j] = 1.0;

  if (!ok) {
    std::ostringstream m;
    if (summary.termination_type == ceres::NO_CONVERGENCE)
      m << "did not converge in " << result.iterations
        << " iterations (max_iterations = " << options.max_iterations << "): " << summary.message;
    else
      m << "solver failed (" << result.termination << "): " << summary.message;
    result.message = m.str();
    result.converged = false;
    return result;
  }
  for (double r : raw)
    if (!std::isfinite(r)) {
      result.message = "the model is not finite at the solution";
      return result;
    }
  result.converged = true;
  result.message = summary.message;
  // A solution on a bound is the best the bounds allow, not an interior minimum:
  // say so (its sigma, from the unconstrained curvature, is then only indicative).
  for (std::size_t j = 0; j < p; ++j) {
    const auto& s = spec.parameters[j];
    const double tol = 1e-9 * s.scale;
    if (std::isfinite(s.lower) && x[j] <= s.lower + tol) {
      result.at_bound.push_back(s.name);
      result.message += "; " + s.name + " at its lower bound";
    } else if (std::isfinite(s.upper) && x[j] >= s.upper - tol) {
      result.at_bound.push_back(s.name);
      result.message += "; " + s.name + " at its upper bound";
    }
  }

  add_covariance(spec, stage, *problem, raw, result);
  return result;
}

Estimate propagate(const FitResult& result, std::string name, std::string unit, double value,
                   const std::vector<double>& gradient) {
  Estimate e{std::move(name), std::move(unit), value, 0.0};
  if (!result.covariance_ok) return e;
  const std::size_t p = result.parameters.size();
  double var = 0.0;
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = 0; b < p; ++b)
      var += gradient[a] * gradient[b] * result.correlation[a][b] * result.parameters[a].sigma *
             result.parameters[b].sigma;
  e.sigma = std::sqrt(std::max(var, 0.0));
  return e;
}

}  // namespace microcomp::fit::detail
