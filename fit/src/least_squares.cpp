#include "microcomp/fit/least_squares.hpp"

#include <ceres/dynamic_numeric_diff_cost_function.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <utility>

#include "solve.hpp"

namespace microcomp::fit {
namespace {

// Evaluations of the user model, remembered for the last few parameter vectors
// so that one residual block per point (needed for a per-point robust loss)
// does not re-run the model once per point. Owned by one fit call, used from
// one thread (Solver num_threads = 1).
class ModelCache {
 public:
  ModelCache(const BlackBoxProblem& problem, std::size_t capacity)
      : problem_(problem), capacity_(capacity) {}

  /// r(x) for SI parameters x; false if the model declined or is not finite.
  bool evaluate(const std::vector<double>& x, const std::vector<double>*& r) {
    for (const auto& e : entries_)
      if (e.x == x) {
        r = e.ok ? &e.r : nullptr;
        return e.ok;
      }
    Entry e{x, std::vector<double>(problem_.residual_count, 0.0), false};
    e.ok = problem_.residuals(x, e.r) && e.r.size() == problem_.residual_count;
    if (e.ok)
      for (double v : e.r) e.ok = e.ok && std::isfinite(v);
    entries_.push_front(std::move(e));
    if (entries_.size() > capacity_) entries_.pop_back();
    r = entries_.front().ok ? &entries_.front().r : nullptr;
    return entries_.front().ok;
  }

 private:
  struct Entry {
    std::vector<double> x, r;
    bool ok;
  };
  const BlackBoxProblem& problem_;
  std::size_t capacity_;
  std::deque<Entry> entries_;
};

// Residuals [first, first + count) of the model, times their inverse scale, on u.
struct BlackBoxResidual {
  ModelCache* cache;
  const std::vector<BlackBoxParameter>* parameters;
  std::size_t first, count;
  std::vector<double> inverse_scale;  // per residual in [first, first + count)

  bool operator()(double const* const* u, double* residual) const {
    std::vector<double> x(parameters->size());
    // Central differences step across a bound the solver respects; the model is
    // only ever called inside [lower, upper] (there the step is one-sided).
    for (std::size_t j = 0; j < x.size(); ++j)
      x[j] = std::clamp(u[0][j] * (*parameters)[j].scale, (*parameters)[j].lower,
                        (*parameters)[j].upper);
    const std::vector<double>* r = nullptr;
    if (!cache->evaluate(x, r)) return false;
    for (std::size_t i = 0; i < count; ++i) residual[i] = (*r)[first + i] * inverse_scale[i];
    return true;
  }
};

}  // namespace

FitResult fit_black_box(const BlackBoxProblem& problem, const FitOptions& options) {
  validate(options);
  const std::size_t p = problem.parameters.size();
  MICROCOMP_REQUIRE(p >= 1, "problem.parameters", "needs at least one parameter");
  MICROCOMP_REQUIRE(static_cast<bool>(problem.residuals), "problem.residuals",
                    "no model function given");
  detail::require_enough_points(problem.residual_count, p, "problem.residual_count");
  MICROCOMP_REQUIRE(problem.relative_step > 0.0 && problem.relative_step < 0.1,
                    "problem.relative_step",
                    "must be in (0, 0.1), got " + std::to_string(problem.relative_step));

  auto cache = std::make_shared<ModelCache>(problem, 2 * p + 4);
  detail::ProblemSpec spec;
  for (const auto& bp : problem.parameters)
    spec.parameters.push_back({bp.name, bp.unit, bp.initial, bp.scale, bp.lower, bp.upper});
  spec.points = problem.residual_count;
  spec.residual_unit = problem.residual_unit;
  // Unweighted residuals are normalised by their RMS at the first guess, so the
  // solver's absolute gradient tolerance means the same whatever their unit.
  spec.data_scale = 1.0;
  {
    std::vector<double> x0(p);
    for (std::size_t j = 0; j < p; ++j) x0[j] = problem.parameters[j].initial;
    const std::vector<double>* r0 = nullptr;
    if (cache->evaluate(x0, r0)) {
      double ss = 0.0;
      for (double v : *r0) ss += v * v;
      const double rms = std::sqrt(ss / static_cast<double>(r0->size()));
      if (rms > 0.0 && !problem.residuals_are_weighted) spec.data_scale = rms;
    }
  }
  if (problem.residuals_are_weighted) spec.sigmas.assign(problem.residual_count, 1.0);

  spec.raw_residuals = [&problem, cache](const std::vector<double>& x) {
    const std::vector<double>* r = nullptr;
    if (!cache->evaluate(x, r)) return std::vector<double>(problem.residual_count, std::nan(""));
    return *r;
  };
  // With the plain loss one block carries all residuals (one model run per
  // evaluation); a robust loss acts per residual, so then one block per point.
  const bool per_point = options.loss != RobustLoss::none;
  spec.add_residuals = [&problem, cache, per_point](ceres::Problem& cp, double* u,
                                                    const std::vector<double>& inverse_scale,
                                                    ceres::LossFunction* loss) {
    ceres::NumericDiffOptions nd;
    nd.relative_step_size = problem.relative_step;
    const std::size_t n = problem.residual_count;
    const std::size_t blocks = per_point ? n : 1;
    const std::size_t per = per_point ? 1 : n;
    for (std::size_t b = 0; b < blocks; ++b) {
      auto* functor = new BlackBoxResidual{
          cache.get(), &problem.parameters, b * per, per,
          std::vector<double>(inverse_scale.begin() + static_cast<std::ptrdiff_t>(b * per),
                              inverse_scale.begin() + static_cast<std::ptrdiff_t>(b * per + per))};
      auto* cost = new ceres::DynamicNumericDiffCostFunction<BlackBoxResidual, ceres::CENTRAL>(
          functor, ceres::TAKE_OWNERSHIP, nd);
      cost->AddParameterBlock(static_cast<int>(problem.parameters.size()));
      cost->SetNumResiduals(static_cast<int>(per));
      cp.AddResidualBlock(cost, per_point ? loss : nullptr, u);
    }
    if (!per_point) delete loss;  // unused (none was asked for)
  };
  return detail::solve(spec, options);
}

}  // namespace microcomp::fit
