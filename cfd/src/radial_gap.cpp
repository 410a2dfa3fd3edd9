#include "microcomp/cfd/radial_gap.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"

namespace microcomp::cfd {
namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

void validate(const RadialGap& gap) {
  MICROCOMP_REQUIRE(std::isfinite(gap.inner_radius) && gap.inner_radius > 0.0, "gap.inner_radius",
                    "must be > 0 m, got " + format_number(gap.inner_radius));
  MICROCOMP_REQUIRE(std::isfinite(gap.outer_radius) && gap.outer_radius > gap.inner_radius,
                    "gap.outer_radius",
                    "must be larger than inner_radius (" + format_number(gap.inner_radius) +
                        " m), got " + format_number(gap.outer_radius));
  MICROCOMP_REQUIRE(std::isfinite(gap.gap_height) && gap.gap_height > 0.0, "gap.gap_height",
                    "must be > 0 m, got " + format_number(gap.gap_height));
}

double lubrication_flow(const RadialGap& gap, const physics::Gas& gas, double dp, double xi1) {
  validate(gap);
  gas.validate();
  MICROCOMP_REQUIRE(xi1 > 0.0, "xi1", "must be > 0, got " + format_number(xi1));
  return physics::lubrication_flow(gap, gas.viscosity, gap.gap_height, dp, xi1);
}

double lubrication_load(const RadialGap& gap, double dp) {
  validate(gap);
  return physics::film_load_area(gap) * dp;  // Eq. 3-19
}

double equilibrium_gap(const RadialGap& gap, double dp, double stiffness, double xi) {
  MICROCOMP_REQUIRE(stiffness > 0.0, "stiffness",
                    "must be > 0 N/m, got " + format_number(stiffness));
  MICROCOMP_REQUIRE(xi > 0.0, "xi", "must be > 0, got " + format_number(xi));
  return lubrication_load(gap, dp) / (xi * stiffness);  // corrected Eq. 3-26: k_v h = W / xi
}

double mean_velocity(const RadialGap& gap, double volume_flow, double radius) {
  validate(gap);
  MICROCOMP_REQUIRE(radius > 0.0, "radius", "must be > 0 m, got " + format_number(radius));
  return volume_flow / (2.0 * kPi * radius * gap.gap_height);  // Eq. 3-7
}

double reynolds_number(const RadialGap& gap, const physics::Gas& gas, double volume_flow,
                       double radius) {
  gas.validate();
  const double hydraulic_diameter = 2.0 * gap.gap_height;  // parallel plates, Eq. 3-8
  return gas.density * std::abs(mean_velocity(gap, volume_flow, radius)) * hydraulic_diameter /
         gas.viscosity;
}

double mach_number(const RadialGap& gap, const physics::Gas& gas, double volume_flow,
                   double radius) {
  gas.validate();
  return std::abs(mean_velocity(gap, volume_flow, radius)) / gas.speed_of_sound;  // Eq. 3-10
}

double knudsen_number(const RadialGap& gap, const physics::Gas& gas) {
  validate(gap);
  gas.validate();
  return gas.mean_free_path / gap.gap_height;
}

double compressible_lubrication_mass_flow(const RadialGap& gap, const physics::Gas& gas, double p1,
                                          double p2, bool slip) {
  validate(gap);
  gas.validate();
  MICROCOMP_REQUIRE(p1 > 0.0 && p2 > 0.0, "pressure", "absolute pressures must be > 0");
  const double h = gap.gap_height;
  const double conductance = 1.0 / physics::viscous_coefficient(gap, gas.viscosity, h);
  const double slip_term = slip ? 6.0 * gas.mean_free_path * gas.ambient_pressure / h : 0.0;
  return gas.density / gas.ambient_pressure * conductance *
         (0.5 * (p1 * p1 - p2 * p2) + slip_term * (p1 - p2));
}

}  // namespace microcomp::cfd
