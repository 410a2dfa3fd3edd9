#include "microcomp/fit/valve_curve.hpp"

#include <ceres/autodiff_cost_function.h>

#include <algorithm>
#include <cmath>

#include "microcomp/physics/radial_gap.hpp"
#include "solve.hpp"
#include "validate_inputs.hpp"

namespace microcomp::fit {
namespace {

// Constants of one geometry: the lubrication resistance of a unit gap height,
// a1(h) h^3 = 6 mu ln(r2/r1) / pi (Eq. 3-21), and the film load area S of W = S p
// (Eq. 3-19).
struct GapConstants {
  physics::RadialGapGeometry geometry;
  double viscosity;        // mu, Pa s
  double unit_resistance;  // a1(h) h^3, Pa s
  double s;                // S, m^2
};

GapConstants constants(const physics::RadialGapGeometry& g, const physics::Gas& gas) {
  return {g, gas.viscosity, physics::viscous_coefficient(g, gas.viscosity, 1.0),
          physics::film_load_area(g)};
}

// Q = pi h^3 p / (6 xi1 mu L)   (Eq. 3-21, and Eq. 3-27 with xi1 = 1)
template <typename T>
T gap_flow(const T& h, const T& xi1, double pressure, const GapConstants& c) {
  return physics::lubrication_flow(c.geometry, c.viscosity, h, T(pressure), xi1);
}

// h(p) = h0 + S max(0, p - p_lift) / (xi k_v)   (corrected Eq. 3-26 from the lift point)
template <typename T>
T deflected_gap(const T& h0, const T& p_lift, const T& xi_kv, double pressure,
                const GapConstants& c) {
  const T dp = pressure - p_lift;
  return h0 + (dp > T(0.0) ? c.s * dp / xi_kv : T(0.0));
}

// Fixed plate, u0 = h / scale (xi1 given) or u0 = xi1 / scale (h given).
struct FixedPlateResidual {
  double p, q, scale, xi1, h, inverse_scale;
  bool fit_gap;
  GapConstants c;
  template <typename T>
  bool operator()(const T* u, T* r) const {
    const T v = u[0] * scale;
    const T model = fit_gap ? gap_flow(v, T(xi1), p, c) : gap_flow(T(h), v, p, c);
    r[0] = (model - q) * inverse_scale;
    return true;
  }
};

// Flexible plate, u = (xi or k_v / k_scale [, h0 / h_scale]).
template <int P>
struct FlexiblePlateResidual {
  double p, q, known, k_scale, h_scale, h0_fixed, inverse_scale;
  bool fit_xi;
  GapConstants c;
  template <typename T>
  bool operator()(const T* u, T* r) const {
    const T xi_kv = fit_xi ? u[0] * known : u[0] * k_scale * known;
    T h0 = T(h0_fixed);
    if constexpr (P == 2) h0 = u[1] * h_scale;
    const T h = deflected_gap(h0, T(0.0), xi_kv, p, c);
    r[0] = (gap_flow(h, T(1.0), p, c) - q) * inverse_scale;
    return true;
  }
};

// Two-regime curve, u = (h0 / h_scale, p_lift / p_scale, xi).
struct TwoRegimeResidual {
  double p, q, h_scale, p_scale, k_v, xi1, inverse_scale;
  GapConstants c;
  template <typename T>
  bool operator()(const T* u, T* r) const {
    const T h = deflected_gap(u[0] * h_scale, u[1] * p_scale, u[2] * k_v, p, c);
    r[0] = (gap_flow(h, T(xi1), p, c) - q) * inverse_scale;
    return true;
  }
};

// m = C_f pi D z sqrt(2 rho |dp|) sign(dp)   (Eq. 4-12 to 4-17)
template <typename T>
T orifice_model(const T& cf, double d, double rho, double z, double dp) {
  return physics::curtain_mass_flow(cf, d, z, rho, std::copysign(std::sqrt(std::abs(dp)), dp));
}

// u0 = C_f / scale
struct OrificeResidual {
  double d, rho, z, dp, m, scale, inverse_scale;
  template <typename T>
  bool operator()(const T* u, T* r) const {
    r[0] = (orifice_model(u[0] * scale, d, rho, z, dp) - m) * inverse_scale;
    return true;
  }
};

// Common checks of a forward curve; returns weighted? and fills q_max.
bool check_curve(const std::vector<ValveCurvePoint>& points, std::size_t parameters,
                 double& q_max) {
  detail::require_enough_points(points.size(), parameters, "points");
  std::vector<double> sigmas(points.size());
  q_max = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string f = "points[" + std::to_string(i) + "].";
    detail::require_finite(points[i].pressure, f + "pressure");
    detail::require_finite(points[i].volume_flow, f + "volume_flow");
    MICROCOMP_REQUIRE(
        points[i].pressure >= 0.0, f + "pressure",
        "a forward curve needs pressure >= 0, got " + std::to_string(points[i].pressure));
    sigmas[i] = points[i].sigma;
    q_max = std::max(q_max, std::abs(points[i].volume_flow));
  }
  MICROCOMP_REQUIRE(q_max > 0.0, "points.volume_flow", "every flow is zero: nothing to fit");
  return detail::check_sigmas(sigmas, "points", "sigma");
}

std::vector<double> curve_sigmas(const std::vector<ValveCurvePoint>& points, bool weighted) {
  std::vector<double> s;
  if (weighted)
    for (const auto& p : points) s.push_back(p.sigma);
  return s;
}

// Median of the per-point estimates est(point) over points with p, Q > 0.
template <typename F>
double median_estimate(const std::vector<ValveCurvePoint>& points, F est) {
  std::vector<double> v;
  for (const auto& pt : points)
    if (pt.pressure > 0.0 && pt.volume_flow > 0.0) {
      const double e = est(pt);
      if (std::isfinite(e) && e > 0.0) v.push_back(e);
    }
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

double fixed_plate_flow(const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                        double gap_height, double xi1, double pressure) {
  return gap_flow(gap_height, xi1, pressure, constants(geometry, gas));
}

double flexible_plate_flow(const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                           double stiffness, double xi, double initial_gap, double pressure) {
  const auto c = constants(geometry, gas);
  return gap_flow(deflected_gap(initial_gap, 0.0, xi * stiffness, pressure, c), 1.0, pressure, c);
}

double two_regime_flow(const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                       double initial_gap, double xi1, double lift_pressure, double stiffness,
                       double xi, double pressure) {
  const auto c = constants(geometry, gas);
  return gap_flow(deflected_gap(initial_gap, lift_pressure, xi * stiffness, pressure, c), xi1,
                  pressure, c);
}

ValveCurveFit fit_fixed_plate(const std::vector<ValveCurvePoint>& points,
                              const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                              const FixedPlateOptions& options) {
  detail::validate_geometry(geometry);
  gas.validate();
  double q_max = 0.0;
  const bool weighted = check_curve(points, 1, q_max);
  const auto c = constants(geometry, gas);
  if (options.fit_gap)
    MICROCOMP_REQUIRE(std::isfinite(options.loss_factor) && options.loss_factor > 0.0,
                      "options.loss_factor",
                      "must be > 0, got " + std::to_string(options.loss_factor));
  else
    MICROCOMP_REQUIRE(std::isfinite(options.gap_height) && options.gap_height > 0.0,
                      "options.gap_height",
                      "must be > 0, got " + std::to_string(options.gap_height));

  // First guess from the conductance G = sum(Q p) / sum(p^2) of the straight line.
  double sqp = 0.0, spp = 0.0;
  for (const auto& pt : points) {
    sqp += pt.volume_flow * pt.pressure;
    spp += pt.pressure * pt.pressure;
  }
  const double g = spp > 0.0 ? sqp / spp : 0.0;
  double h_guess = options.gap_guess;
  double xi1_guess = 1.0;
  if (g > 0.0) {
    h_guess = std::cbrt(g * options.loss_factor * c.unit_resistance);
    xi1_guess = std::pow(options.gap_height, 3) / (g * c.unit_resistance);
  }
  detail::ProblemSpec spec;
  if (options.fit_gap)
    spec.parameters = {{"h", "m", h_guess, h_guess, 0.0}};  // h >= 0
  else
    spec.parameters = {{"xi1", "-", xi1_guess, xi1_guess, 0.0}};  // xi1 >= 0
  spec.points = points.size();
  spec.sigmas = curve_sigmas(points, weighted);
  spec.data_scale = q_max;
  spec.residual_unit = "m^3/s";
  const double h_scale = h_guess, xi1_scale = xi1_guess;
  spec.add_residuals = [&](ceres::Problem& problem, double* u, const std::vector<double>& inv,
                           ceres::LossFunction* loss) {
    for (std::size_t i = 0; i < points.size(); ++i)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<FixedPlateResidual, 1, 1>(new FixedPlateResidual{
              points[i].pressure, points[i].volume_flow, options.fit_gap ? h_scale : xi1_scale,
              options.loss_factor, options.gap_height, inv[i], options.fit_gap, c}),
          loss, u);
  };
  spec.raw_residuals = [&](const std::vector<double>& x) {
    std::vector<double> r(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double h = options.fit_gap ? x[0] : options.gap_height;
      const double xi1 = options.fit_gap ? options.loss_factor : x[0];
      r[i] = gap_flow(h, xi1, points[i].pressure, c) - points[i].volume_flow;
    }
    return r;
  };
  ValveCurveFit out;
  out.fit = detail::solve(spec, options.fit);
  const double v = out.fit.parameters[0].value;
  if (options.fit_gap) {
    const double xi1 = options.loss_factor;
    const double gc = v * v * v / (xi1 * c.unit_resistance);
    out.fit.derived.push_back(
        detail::propagate(out.fit, "conductance", "m^3/(s Pa)", gc, {3.0 * gc / v}));
  } else {
    const double gc = std::pow(options.gap_height, 3) / (v * c.unit_resistance);
    out.fit.derived.push_back(
        detail::propagate(out.fit, "conductance", "m^3/(s Pa)", gc, {-gc / v}));
  }
  return out;
}

ValveCurveFit fit_flexible_plate(const std::vector<ValveCurvePoint>& points,
                                 const physics::RadialGapGeometry& geometry,
                                 const physics::Gas& gas, const FlexiblePlateOptions& options) {
  detail::validate_geometry(geometry);
  gas.validate();
  double q_max = 0.0;
  const std::size_t np = options.fit_initial_gap ? 2 : 1;
  const bool weighted = check_curve(points, np, q_max);
  const auto c = constants(geometry, gas);
  const double known = options.fit_xi ? options.stiffness : options.xi;
  MICROCOMP_REQUIRE(std::isfinite(known) && known > 0.0,
                    options.fit_xi ? "options.stiffness" : "options.xi",
                    "must be > 0, got " + std::to_string(known));
  MICROCOMP_REQUIRE(std::isfinite(options.initial_gap) && options.initial_gap >= 0.0,
                    "options.initial_gap",
                    "must be >= 0, got " + std::to_string(options.initial_gap));

  // First guess of K = xi k_v from each point with h0 neglected:
  // Q = pi (S p / K)^3 p / (6 mu L)  =>  K = S p cbrt(pi p / (6 mu L Q)).
  double k_guess = median_estimate(points, [&](const ValveCurvePoint& pt) {
    const double h = std::cbrt(pt.volume_flow * c.unit_resistance / pt.pressure);
    return c.s * pt.pressure / std::max(h - options.initial_gap, 0.1 * h);
  });
  if (!(k_guess > 0.0)) k_guess = options.fit_xi ? options.stiffness : options.xi * 475.0;
  double p_max = 0.0;
  for (const auto& pt : points) p_max = std::max(p_max, pt.pressure);
  const double h_scale = std::max(c.s * p_max / k_guess, 1e-7);
  const double h0_guess =
      options.fit_initial_gap && options.initial_gap <= 0.0 ? 0.1 * h_scale : options.initial_gap;

  detail::ProblemSpec spec;
  const double k_scale = options.fit_xi ? 1.0 : k_guess / options.xi;
  if (options.fit_xi)
    spec.parameters = {{"xi", "-", k_guess / options.stiffness, k_guess / options.stiffness, 0.0}};
  else
    spec.parameters = {{"k_v", "N/m", k_scale, k_scale, 0.0}};
  if (options.fit_initial_gap) spec.parameters.push_back({"h0", "m", h0_guess, h_scale, 0.0});
  spec.points = points.size();
  spec.sigmas = curve_sigmas(points, weighted);
  spec.data_scale = q_max;
  spec.residual_unit = "m^3/s";
  const double u0_scale = spec.parameters[0].scale;
  spec.add_residuals = [&](ceres::Problem& problem, double* u, const std::vector<double>& inv,
                           ceres::LossFunction* loss) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      // Residual functor u0 is xi (or k_v / k_scale); here u0 = value / u0_scale.
      const double p = points[i].pressure, q = points[i].volume_flow;
      if (options.fit_initial_gap)
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<FlexiblePlateResidual<2>, 1, 2>(
                new FlexiblePlateResidual<2>{p, q, known * (options.fit_xi ? u0_scale : 1.0),
                                             options.fit_xi ? 1.0 : u0_scale, h_scale,
                                             options.initial_gap, inv[i], options.fit_xi, c}),
            loss, u);
      else
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<FlexiblePlateResidual<1>, 1, 1>(
                new FlexiblePlateResidual<1>{p, q, known * (options.fit_xi ? u0_scale : 1.0),
                                             options.fit_xi ? 1.0 : u0_scale, h_scale,
                                             options.initial_gap, inv[i], options.fit_xi, c}),
            loss, u);
    }
  };
  spec.raw_residuals = [&](const std::vector<double>& x) {
    std::vector<double> r(points.size());
    const double xi_kv = x[0] * known;
    const double h0 = options.fit_initial_gap ? x[1] : options.initial_gap;
    for (std::size_t i = 0; i < points.size(); ++i)
      r[i] = gap_flow(deflected_gap(h0, 0.0, xi_kv, points[i].pressure, c), 1.0, points[i].pressure,
                      c) -
             points[i].volume_flow;
    return r;
  };
  ValveCurveFit out;
  out.fit = detail::solve(spec, options.fit);
  const double v = out.fit.parameters[0].value;
  std::vector<double> grad(np, 0.0);
  grad[0] = known;
  out.fit.derived.push_back(detail::propagate(out.fit, "xi_k_v", "N/m", v * known, grad));
  return out;
}

ValveCurveFit fit_two_regime(const std::vector<ValveCurvePoint>& points,
                             const physics::RadialGapGeometry& geometry, const physics::Gas& gas,
                             const TwoRegimeOptions& options) {
  detail::validate_geometry(geometry);
  gas.validate();
  double q_max = 0.0;
  const bool weighted = check_curve(points, 3, q_max);
  const auto c = constants(geometry, gas);
  MICROCOMP_REQUIRE(std::isfinite(options.stiffness) && options.stiffness > 0.0,
                    "options.stiffness", "must be > 0, got " + std::to_string(options.stiffness));
  MICROCOMP_REQUIRE(std::isfinite(options.loss_factor) && options.loss_factor > 0.0,
                    "options.loss_factor",
                    "must be > 0, got " + std::to_string(options.loss_factor));

  std::vector<ValveCurvePoint> sorted = points;
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.pressure < b.pressure; });
  const double p_max = sorted.back().pressure;
  const double xi1 = options.loss_factor;
  auto gap_of = [&](const ValveCurvePoint& pt) {  // the uniform gap that passes Q at p
    return std::cbrt(pt.volume_flow * xi1 * c.unit_resistance / pt.pressure);
  };
  // h0: the gap of the lowest third of the curve (constant-gap regime).
  double h0 = options.initial_gap_guess;
  if (!(h0 > 0.0)) {
    std::vector<ValveCurvePoint> low(
        sorted.begin(),
        sorted.begin() + static_cast<std::ptrdiff_t>(std::max<std::size_t>(2, sorted.size() / 3)));
    h0 = median_estimate(low, gap_of);
  }
  MICROCOMP_REQUIRE(h0 > 0.0, "points", "no point with p > 0 and Q > 0 in the low-pressure regime");
  // p_lift: the last pressure whose apparent gap is still within 10% of h0.
  double p_lift = options.lift_pressure_guess;
  if (!(p_lift > 0.0)) {
    p_lift = 0.0;
    for (const auto& pt : sorted)
      if (pt.pressure > 0.0 && pt.volume_flow > 0.0 && gap_of(pt) < 1.1 * h0) p_lift = pt.pressure;
    if (p_lift >= p_max) p_lift = 0.5 * p_max;
  }
  // xi from the top point: h_top = h0 + S (p - p_lift) / (xi k_v).
  const double h_top = gap_of(sorted.back());
  double xi = h_top > h0 ? c.s * (p_max - p_lift) / ((h_top - h0) * options.stiffness) : 1.0;
  if (!(std::isfinite(xi) && xi > 0.0)) xi = 1.0;

  const double h_scale = h0, p_scale = p_max;
  detail::ProblemSpec spec;
  spec.parameters = {{"h0", "m", h0, h_scale, 0.0},
                     {"p_lift", "Pa", p_lift, p_scale, 0.0},
                     {"xi", "-", xi, 1.0, 1e-6 * xi}};
  spec.points = points.size();
  spec.sigmas = curve_sigmas(points, weighted);
  spec.data_scale = q_max;
  spec.residual_unit = "m^3/s";
  spec.add_residuals = [&](ceres::Problem& problem, double* u, const std::vector<double>& inv,
                           ceres::LossFunction* loss) {
    for (std::size_t i = 0; i < points.size(); ++i)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<TwoRegimeResidual, 1, 3>(
              new TwoRegimeResidual{points[i].pressure, points[i].volume_flow, h_scale, p_scale,
                                    options.stiffness, xi1, inv[i], c}),
          loss, u);
  };
  spec.raw_residuals = [&](const std::vector<double>& x) {
    std::vector<double> r(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      r[i] = gap_flow(deflected_gap(x[0], x[1], x[2] * options.stiffness, points[i].pressure, c),
                      xi1, points[i].pressure, c) -
             points[i].volume_flow;
    return r;
  };
  ValveCurveFit out;
  out.fit = detail::solve(spec, options.fit);
  out.fit.derived.push_back(detail::propagate(out.fit, "preload", "N",
                                              c.s * out.fit.parameters[1].value,
                                              {0.0, c.s, 0.0}));  // F0 = S p_lift
  return out;
}

double orifice_mass_flow(double flow_coefficient, double orifice_diameter, double density,
                         double opening, double pressure_drop) {
  return orifice_model(flow_coefficient, orifice_diameter, density, opening, pressure_drop);
}

ValveCurveFit fit_flow_coefficient(const std::vector<OrificeFlowPoint>& points,
                                   double orifice_diameter, double density,
                                   const FitOptions& options) {
  MICROCOMP_REQUIRE(std::isfinite(orifice_diameter) && orifice_diameter > 0.0, "orifice_diameter",
                    "must be > 0, got " + std::to_string(orifice_diameter));
  MICROCOMP_REQUIRE(std::isfinite(density) && density > 0.0, "density",
                    "must be > 0, got " + std::to_string(density));
  detail::require_enough_points(points.size(), 1, "points");
  std::vector<double> sigmas(points.size());
  double m_max = 0.0, smg = 0.0, sgg = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string f = "points[" + std::to_string(i) + "].";
    detail::require_finite(points[i].pressure_drop, f + "pressure_drop");
    detail::require_finite(points[i].opening, f + "opening");
    detail::require_finite(points[i].mass_flow, f + "mass_flow");
    MICROCOMP_REQUIRE(points[i].opening > 0.0, f + "opening",
                      "must be > 0, got " + std::to_string(points[i].opening));
    sigmas[i] = points[i].sigma;
    m_max = std::max(m_max, std::abs(points[i].mass_flow));
    const double g =
        orifice_model(1.0, orifice_diameter, density, points[i].opening, points[i].pressure_drop);
    smg += points[i].mass_flow * g;
    sgg += g * g;
  }
  const bool weighted = detail::check_sigmas(sigmas, "points", "sigma");
  MICROCOMP_REQUIRE(sgg > 0.0 && m_max > 0.0, "points",
                    "every pressure drop or flow is zero: nothing to fit");
  const double cf0 = smg > 0.0 ? smg / sgg : 0.7;
  detail::ProblemSpec spec;
  spec.parameters = {{"C_f", "-", cf0, cf0, 0.0}};  // C_f >= 0
  spec.points = points.size();
  if (weighted) spec.sigmas = sigmas;
  spec.data_scale = m_max;
  spec.residual_unit = "kg/s";
  spec.add_residuals = [&](ceres::Problem& problem, double* u, const std::vector<double>& inv,
                           ceres::LossFunction* loss) {
    for (std::size_t i = 0; i < points.size(); ++i)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<OrificeResidual, 1, 1>(
              new OrificeResidual{orifice_diameter, density, points[i].opening,
                                  points[i].pressure_drop, points[i].mass_flow, cf0, inv[i]}),
          loss, u);
  };
  spec.raw_residuals = [&](const std::vector<double>& x) {
    std::vector<double> r(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      r[i] = orifice_model(x[0], orifice_diameter, density, points[i].opening,
                           points[i].pressure_drop) -
             points[i].mass_flow;
    return r;
  };
  ValveCurveFit out;
  out.fit = detail::solve(spec, options);
  return out;
}

}  // namespace microcomp::fit
