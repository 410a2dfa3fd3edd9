// The working gas: one value type for every solver (Appendix B values for air
// at about 20 degC and one atmosphere).
#pragma once

#include <cmath>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"

namespace microcomp::physics {

struct Gas {
  double viscosity = 1.983e-5;         // mu, Pa s
  double density = 1.225;              // rho0, kg/m^3 at ambient_pressure
  double ambient_pressure = 101325.0;  // P0, Pa absolute: the inlet reservoir and density reference
  double polytropic_index = 1.401;     // n of the chamber gas (1 isothermal, 1.4 adiabatic air)
  double mean_free_path = 68e-9;       // lambda at ambient_pressure, m (slip flow only)
  double speed_of_sound = 343.0;       // c, m/s (Mach number only)

  /// Density of a gas parcel compressed polytropically from (P0, rho0):
  /// rho = rho0 (P / P0)^(1/n)   (Eq. 4-9).
  double density_at(double pressure) const {
    return density * std::pow(pressure / ambient_pressure, 1.0 / polytropic_index);
  }

  /// Polytropic head of the gas at `pressure`, J/kg: h(P) = int_P0^P dp / rho(p)
  /// along Eq. 4-9, the work per kilogram to compress it from P0 to P,
  ///   n = 1:  (P0/rho0) ln(P/P0)                                 (isothermal)
  ///   n > 1:  n/(n-1) (P0/rho0) ((P/P0)^((n-1)/n) - 1)           (polytropic).
  /// It is the specific enthalpy of the polytropic gas (dh = dp/rho), so a flow m
  /// from P_up to P_down dissipates m (h(P_up) - h(P_down)).
  double polytropic_head(double pressure) const {
    const double base = ambient_pressure / density, ratio = pressure / ambient_pressure;
    const double n = polytropic_index, exponent = (n - 1.0) / n;
    if (exponent == 0.0) return base * std::log(ratio);
    return base * std::expm1(exponent * std::log(ratio)) / exponent;
  }

  /// Throws InputError naming field + ".<member>" for the first value out of range.
  void validate(const std::string& field = "gas") const {
    MICROCOMP_REQUIRE_POSITIVE(viscosity, field + ".viscosity", "Pa s");
    MICROCOMP_REQUIRE_POSITIVE(density, field + ".density", "kg/m^3");
    MICROCOMP_REQUIRE_POSITIVE(ambient_pressure, field + ".ambient_pressure", "Pa (absolute)");
    MICROCOMP_REQUIRE(std::isfinite(polytropic_index) && polytropic_index >= 1.0,
                      field + ".polytropic_index",
                      "must be >= 1, got " + format_number(polytropic_index));
    MICROCOMP_REQUIRE(std::isfinite(mean_free_path) && mean_free_path >= 0.0,
                      field + ".mean_free_path",
                      "must be >= 0 m, got " + format_number(mean_free_path));
    MICROCOMP_REQUIRE_POSITIVE(speed_of_sound, field + ".speed_of_sound", "m/s");
  }
};

}  // namespace microcomp::physics
