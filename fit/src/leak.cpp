#include "microcomp/fit/leak.hpp"

#include <ceres/autodiff_cost_function.h>

#include <algorithm>
#include <cmath>

#include "solve.hpp"

namespace microcomp::fit {
namespace {

// M_l = beta dP + M_0   (Eq. 3-28, 5-1; M_0 = 0 without the offset)
// u = (beta / beta_scale [, M_0 / flow_scale]).
template <int P>
struct LeakResidual {
  double dp, m, beta_scale, flow_scale, inverse_scale;
  template <typename T>
  bool operator()(const T* u, T* r) const {
    T model = u[0] * beta_scale * dp;
    if constexpr (P == 2) model += u[1] * flow_scale;
    r[0] = (model - m) * inverse_scale;
    return true;
  }
};

}  // namespace

LeakFit fit_leak(const std::vector<LeakPoint>& points, const LeakOptions& options) {
  const std::size_t p = options.offset ? 2 : 1;
  detail::require_enough_points(points.size(), p, "points");
  std::vector<double> sigmas(points.size());
  double dp_max = 0.0, m_max = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string f = "points[" + std::to_string(i) + "].";
    detail::require_finite(points[i].back_pressure, f + "back_pressure");
    detail::require_finite(points[i].mass_flow, f + "mass_flow");
    sigmas[i] = points[i].sigma;
    dp_max = std::max(dp_max, std::abs(points[i].back_pressure));
    m_max = std::max(m_max, std::abs(points[i].mass_flow));
  }
  const bool weighted = detail::check_sigmas(sigmas, "points", "sigma");
  const auto [lo, hi] = std::minmax_element(
      points.begin(), points.end(),
      [](const LeakPoint& a, const LeakPoint& b) { return a.back_pressure < b.back_pressure; });
  MICROCOMP_REQUIRE(hi->back_pressure > lo->back_pressure, "points.back_pressure",
                    "all back pressures are equal: the slope beta is undetermined");

  const double flow_scale = m_max > 0.0 ? m_max : 1.0;
  const double beta_scale = flow_scale / dp_max;
  detail::ProblemSpec spec;
  spec.parameters = {{"beta", "kg/(s Pa)", beta_scale, beta_scale, 0.0}};  // beta >= 0
  if (options.offset) spec.parameters.push_back({"M_0", "kg/s", 0.0, flow_scale});
  spec.points = points.size();
  if (weighted) spec.sigmas = sigmas;
  spec.data_scale = flow_scale;
  spec.residual_unit = "kg/s";
  spec.add_residuals = [&](ceres::Problem& problem, double* u, const std::vector<double>& inv,
                           ceres::LossFunction* loss) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double dp = points[i].back_pressure, m = points[i].mass_flow;
      if (options.offset)
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LeakResidual<2>, 1, 2>(
                                     new LeakResidual<2>{dp, m, beta_scale, flow_scale, inv[i]}),
                                 loss, u);
      else
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LeakResidual<1>, 1, 1>(
                                     new LeakResidual<1>{dp, m, beta_scale, flow_scale, inv[i]}),
                                 loss, u);
    }
  };
  spec.raw_residuals = [&](const std::vector<double>& x) {
    std::vector<double> r(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      r[i] = x[0] * points[i].back_pressure + (options.offset ? x[1] : 0.0) - points[i].mass_flow;
    return r;
  };

  LeakFit out;
  out.fit = detail::solve(spec, options.fit);
  out.beta = out.fit.parameters[0];
  out.offset = options.offset ? out.fit.parameters[1] : Estimate{"M_0", "kg/s", 0.0, 0.0};
  return out;
}

}  // namespace microcomp::fit
