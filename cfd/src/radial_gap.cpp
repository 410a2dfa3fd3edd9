#include "microcomp/cfd/radial_gap.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"

namespace microcomp::cfd {
namespace {
constexpr double kPi = std::numbers::pi;
std::string num(double v) { return format_number(v); }
}  // namespace

void validate(const RadialGap& gap) {
  require(std::isfinite(gap.inner_radius) && gap.inner_radius > 0.0, "gap.inner_radius",
          "must be > 0 m, got " + num(gap.inner_radius));
  require(std::isfinite(gap.outer_radius) && gap.outer_radius > gap.inner_radius,
          "gap.outer_radius",
          "must be larger than inner_radius (" + num(gap.inner_radius) + " m), got " +
              num(gap.outer_radius));
  require(std::isfinite(gap.gap_height) && gap.gap_height > 0.0, "gap.gap_height",
          "must be > 0 m, got " + num(gap.gap_height));
}

void validate(const GasProperties& gas) {
  require(gas.viscosity > 0.0, "gas.viscosity", "must be > 0, got " + num(gas.viscosity));
  require(gas.density > 0.0, "gas.density", "must be > 0, got " + num(gas.density));
  require(gas.ambient_pressure > 0.0, "gas.ambient_pressure",
          "must be > 0, got " + num(gas.ambient_pressure));
  require(gas.mean_free_path >= 0.0, "gas.mean_free_path",
          "must be >= 0, got " + num(gas.mean_free_path));
  require(gas.speed_of_sound > 0.0, "gas.speed_of_sound",
          "must be > 0, got " + num(gas.speed_of_sound));
}

double viscous_coefficient(const RadialGap& gap, const GasProperties& gas) {
  validate(gap);
  validate(gas);
  const double h = gap.gap_height;
  return 6.0 * gas.viscosity * std::log(gap.outer_radius / gap.inner_radius) / (kPi * h * h * h);
}

double inertial_coefficient(const RadialGap& gap, const GasProperties& gas) {
  validate(gap);
  validate(gas);
  const double s = gap.outer_radius + gap.inner_radius;
  return gas.density / (4.0 * kPi * kPi * gap.gap_height * gap.gap_height * s * s);
}

double pressure_drop(const RadialGap& gap, const GasProperties& gas, double volume_flow, double xi1,
                     double xi2) {
  // Eq. 3-14, as printed: the inertial term recovers pressure (radial deceleration).
  return xi1 * viscous_coefficient(gap, gas) * volume_flow -
         xi2 * inertial_coefficient(gap, gas) * volume_flow * volume_flow;
}

double lubrication_flow(const RadialGap& gap, const GasProperties& gas, double dp, double xi1) {
  require(xi1 > 0.0, "xi1", "must be > 0, got " + num(xi1));
  return dp / (xi1 * viscous_coefficient(gap, gas));  // Eq. 3-21
}

double lubrication_load(const RadialGap& gap, double dp) {
  validate(gap);
  const double r1 = gap.inner_radius, r2 = gap.outer_radius;
  return kPi * dp * (r2 * r2 - r1 * r1) / (2.0 * std::log(r2 / r1));  // Eq. 3-19
}

double equilibrium_gap(const RadialGap& gap, double dp, double stiffness, double xi) {
  require(stiffness > 0.0, "stiffness", "must be > 0 N/m, got " + num(stiffness));
  require(xi > 0.0, "xi", "must be > 0, got " + num(xi));
  return lubrication_load(gap, dp) / (xi * stiffness);  // corrected Eq. 3-26: k_v h = W / xi
}

double mean_velocity(const RadialGap& gap, double volume_flow, double radius) {
  validate(gap);
  require(radius > 0.0, "radius", "must be > 0 m, got " + num(radius));
  return volume_flow / (2.0 * kPi * radius * gap.gap_height);  // Eq. 3-6
}

double reynolds_number(const RadialGap& gap, const GasProperties& gas, double volume_flow,
                       double radius) {
  validate(gas);
  const double hydraulic_diameter = 2.0 * gap.gap_height;  // parallel plates, Eq. 3-8
  return gas.density * std::abs(mean_velocity(gap, volume_flow, radius)) * hydraulic_diameter /
         gas.viscosity;
}

double mach_number(const RadialGap& gap, const GasProperties& gas, double volume_flow,
                   double radius) {
  validate(gas);
  return std::abs(mean_velocity(gap, volume_flow, radius)) / gas.speed_of_sound;  // Eq. 3-10
}

double knudsen_number(const RadialGap& gap, const GasProperties& gas) {
  validate(gap);
  validate(gas);
  return gas.mean_free_path / gap.gap_height;
}

double compressible_lubrication_mass_flow(const RadialGap& gap, const GasProperties& gas, double p1,
                                          double p2, bool slip) {
  validate(gap);
  validate(gas);
  require(p1 > 0.0 && p2 > 0.0, "pressure", "absolute pressures must be > 0");
  const double h = gap.gap_height;
  const double conductance =
      kPi * h * h * h / (6.0 * gas.viscosity * std::log(gap.outer_radius / gap.inner_radius));
  const double slip_term = slip ? 6.0 * gas.mean_free_path * gas.ambient_pressure / h : 0.0;
  return gas.density / gas.ambient_pressure * conductance *
         (0.5 * (p1 * p1 - p2 * p2) + slip_term * (p1 - p2));
}

}  // namespace microcomp::cfd
