// The gas value type: the polytropic density law and the checks of its fields.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/physics/gas.hpp"

namespace physics = microcomp::physics;

TEST(Gas, DensityFollowsThePolytropicLaw) {
  physics::Gas air;
  // P V^n = const with rho ~ 1/V: doubling P raises rho by 2^(1/n).
  EXPECT_NEAR(air.density_at(2.0 * air.ambient_pressure) / air.density, std::pow(2.0, 1.0 / 1.401),
              1e-14);
  EXPECT_DOUBLE_EQ(air.density_at(air.ambient_pressure), air.density);
  air.polytropic_index = 1.0;  // isothermal: the ideal-gas law
  EXPECT_NEAR(air.density_at(0.7 * air.ambient_pressure) / air.density, 0.7, 1e-14);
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
