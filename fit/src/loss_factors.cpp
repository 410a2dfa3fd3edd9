#include "microcomp/fit/loss_factors.hpp"

#include <ceres/autodiff_cost_function.h>

#include <cmath>

#include "microcomp/physics/radial_gap.hpp"
#include "solve.hpp"
#include "validate_inputs.hpp"

namespace microcomp::fit {
namespace {

// One pressure-flow point at gap height h; u = (xi1, xi2), both O(1).
struct LossFactorResidual {
  double q, p, h, inverse_scale;
  physics::RadialGapGeometry geometry;
  physics::Gas gas;
  template <typename T>
  bool operator()(const T* u, T* r) const {
    r[0] = (physics::loss_factor_pressure_drop(geometry, gas, T(h), u[0], u[1], T(q)) - p) *
           inverse_scale;
    return true;
  }
};

void check_points(const std::vector<PressureFlowPoint>& points, const std::string& prefix) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string f = prefix + "[" + std::to_string(i) + "].";
    detail::require_finite(points[i].volume_flow, f + "volume_flow");
    detail::require_finite(points[i].pressure_drop, f + "pressure_drop");
    MICROCOMP_REQUIRE(points[i].volume_flow >= 0.0, f + "volume_flow",
                      "must be >= 0, got " + std::to_string(points[i].volume_flow));
  }
}

}  // namespace

LossFactorFit fit_loss_factors(const std::vector<PressureFlowPoint>& points,
                               const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                               double gap_height, const FitOptions& options) {
  detail::validate_geometry(geometry);
  gas.validate();
  detail::require_finite(gap_height, "gap_height");
  MICROCOMP_REQUIRE(gap_height > 0.0, "gap_height",
                    "must be > 0, got " + std::to_string(gap_height));
  detail::require_enough_points(points.size(), 2, "points");
  check_points(points, "points");
  std::vector<double> sigmas(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) sigmas[i] = points[i].sigma;
  const bool weighted = detail::check_sigmas(sigmas, "points", "sigma");

  const double c1 = physics::viscous_coefficient(geometry, gas.viscosity, gap_height);
  const double c2 = physics::inertial_coefficient(geometry, gas.density, gap_height);
  double p_max = 0.0;
  for (const auto& pt : points) p_max = std::max(p_max, std::abs(pt.pressure_drop));

  detail::ProblemSpec spec;
  // xi1 > 0 (a viscous loss is a loss); xi2 free (its sign is what the data say).
  spec.parameters = {{"xi1", "-", 1.0, 1.0, 0.0}, {"xi2", "-", 0.0, 1.0}};
  spec.points = points.size();
  if (weighted) spec.sigmas = sigmas;
  spec.data_scale = p_max > 0.0 ? p_max : 1.0;
  spec.residual_unit = "Pa";
  spec.add_residuals = [&](ceres::Problem& problem, double* u, const std::vector<double>& inv,
                           ceres::LossFunction* loss) {
    for (std::size_t i = 0; i < points.size(); ++i)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<LossFactorResidual, 1, 2>(new LossFactorResidual{
              points[i].volume_flow, points[i].pressure_drop, gap_height, inv[i], geometry, gas}),
          loss, u);
  };
  spec.raw_residuals = [&](const std::vector<double>& x) {
    std::vector<double> r(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      r[i] = physics::loss_factor_pressure_drop(geometry, gas, gap_height, x[0], x[1],
                                                points[i].volume_flow) -
             points[i].pressure_drop;
    return r;
  };

  LossFactorFit out;
  out.gap_height = gap_height;
  out.fit = detail::solve(spec, options);
  out.xi1 = out.fit.parameters[0];
  out.xi2 = out.fit.parameters[1];
  // a1 = xi1 c1, a2 = xi2 c2 (Eq. 3-23, 3-24 inverted)
  out.a1 = detail::propagate(out.fit, "a1", "Pa s/m^3", out.xi1.value * c1, {c1, 0.0});
  out.a2 = detail::propagate(out.fit, "a2", "kg/m^7", out.xi2.value * c2, {0.0, c2});
  out.fit.derived = {out.a1, out.a2};
  return out;
}

std::vector<LossFactorFit> fit_loss_factor_table(const std::vector<GapPressureFlow>& curves,
                                                 const physics::RadialGapGeometry& geometry,
                                                 const physics::Gas& gas,
                                                 const FitOptions& options) {
  MICROCOMP_REQUIRE(!curves.empty(), "curves", "no gap heights given");
  std::vector<LossFactorFit> table;
  table.reserve(curves.size());
  for (std::size_t k = 0; k < curves.size(); ++k) {
    try {
      table.push_back(
          fit_loss_factors(curves[k].points, geometry, gas, curves[k].gap_height, options));
    } catch (const InputError& e) {
      throw e.located(e.location(), "curves[" + std::to_string(k) + "]");
    }
  }
  return table;
}

}  // namespace microcomp::fit
