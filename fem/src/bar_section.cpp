#include "microcomp/fem/bar_section.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "microcomp/core/errors.hpp"

namespace microcomp::fem {

double saint_venant_torsion_constant(double width, double thickness) {
  MICROCOMP_REQUIRE(std::isfinite(width) && width > 0.0, "width", "must be > 0 m");
  MICROCOMP_REQUIRE(std::isfinite(thickness) && thickness > 0.0, "thickness", "must be > 0 m");
  const double a = std::max(width, thickness), b = std::min(width, thickness);
  const double pi = std::numbers::pi;
  // The terms fall as 1/n^5: 200 odd terms leave < 1e-14 of the sum.
  double sum = 0.0;
  for (int n = 1; n < 400; n += 2) sum += std::tanh(n * pi * a / (2.0 * b)) / std::pow(n, 5);
  return a * b * b * b * (1.0 / 3.0 - 64.0 / std::pow(pi, 5) * (b / a) * sum);
}

double strip_torsion_ratio(double width, double thickness) {
  return saint_venant_torsion_constant(width, thickness) /
         (width * thickness * thickness * thickness / 3.0);
}

double rectangle_shear_coefficient(double poisson_ratio) {
  return 10.0 * (1.0 + poisson_ratio) / (12.0 + 11.0 * poisson_ratio);
}

}  // namespace microcomp::fem
