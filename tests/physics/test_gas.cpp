// The gas value type: the polytropic density law and the checks of its fields.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/physics/gas.hpp"

namespace physics = microcomp::physics;

TEST(Gas, DensityFollowsThePolytropicLaw) {
  physics::Gas air;
  // P V^n = const with rho ~ 1/V: doubling P raises rho by 2^(1/n). Round-off of one pow.
  EXPECT_NEAR(air.density_at(2.0 * air.ambient_pressure) / air.density, std::pow(2.0, 1.0 / 1.401),
              1e-14);
  EXPECT_DOUBLE_EQ(air.density_at(air.ambient_pressure), air.density);
  air.polytropic_index = 1.0;  // isothermal: the ideal-gas law
  EXPECT_NEAR(air.density_at(0.7 * air.ambient_pressure) / air.density, 0.7, 1e-14);
}

// h(P) = int_P0^P dp / rho(p): against a composite Simpson quadrature of 1/rho
// (2000 panels; its error ~ (dP)^4 max|d^4(1/rho)/dp^4| / 180 per panel is below 1e-13
// of h here), at air's n and near the isothermal limit, where the closed form's (n-1) cancels.
TEST(Gas, PolytropicHeadIsTheIntegralOfOneOverDensity) {
  for (double n : {1.401, 1.0 + 1e-7, 1.0}) {
    physics::Gas air;
    air.polytropic_index = n;
    for (double ratio : {0.6, 1.02, 2.5}) {
      const double p0 = air.ambient_pressure, p = ratio * p0;
      const int panels = 2000;
      const double dp = (p - p0) / panels;
      double sum = 0.0;
      for (int i = 0; i <= panels; ++i) {
        const double w = (i == 0 || i == panels) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += w / air.density_at(p0 + i * dp);
      }
      const double simpson = sum * dp / 3.0;
      EXPECT_NEAR(air.polytropic_head(p), simpson, 1e-10 * std::abs(simpson))
          << "n = " << n << ", P/P0 = " << ratio;
    }
    EXPECT_EQ(air.polytropic_head(air.ambient_pressure), 0.0);
  }
}

TEST(Gas, ValidateNamesTheFieldThatIsOutOfRange) {
  const auto field_of = [](const physics::Gas& g) {
    try {
      g.validate("device.gas");
    } catch (const microcomp::InputError& e) {
      return e.field();
    }
    return std::string("none");
  };
  physics::Gas g;
  EXPECT_EQ(field_of(g), "none");
  g.polytropic_index = 0.9;
  EXPECT_EQ(field_of(g), "device.gas.polytropic_index");
  g = {};
  g.viscosity = -1.0;
  EXPECT_EQ(field_of(g), "device.gas.viscosity");
  g = {};
  g.ambient_pressure = std::nan("");
  EXPECT_EQ(field_of(g), "device.gas.ambient_pressure");
}
