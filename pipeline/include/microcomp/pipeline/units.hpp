// Physical quantities with units, parsed at the edge ("0.21 mm", "5.8 kHz",
// "2.45 sccm/kPa") into SI doubles, and SI doubles printed back with a unit.
//
// Grammar: <number> [<unit expression>], where a unit expression is a product of
// factors separated by spaces or '*', each factor a symbol with an optional SI
// prefix (p n u µ m c k M G) and an optional integer power (^3, ^-1); '/' divides
// by the next factor or by a parenthesised group: "kg/m^3", "Pa s", "J/(kg K)".
// Symbols: m g s Hz N Pa J W V C F A K bar atm psi L min sccm deg rad.
// sccm is a mass flow: standard cm^3 per minute of air at 0 degC and 101.325 kPa
// (1.2929 kg/m^3), so 1 sccm = 2.15483e-8 kg/s.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace microcomp::pipeline {

/// Exponents of the SI base units m, kg, s, A, K, plus plane angle (rad), which
/// is kept apart so that a phase cannot be given in Hz.
struct Dimension {
  std::array<int, 6> exponent{};  // m, kg, s, A, K, rad

  static Dimension none() { return {}; }
  static Dimension length() { return {{1, 0, 0, 0, 0, 0}}; }
  static Dimension area() { return {{2, 0, 0, 0, 0, 0}}; }
  static Dimension volume() { return {{3, 0, 0, 0, 0, 0}}; }
  static Dimension mass() { return {{0, 1, 0, 0, 0, 0}}; }
  static Dimension time() { return {{0, 0, 1, 0, 0, 0}}; }
  static Dimension frequency() { return {{0, 0, -1, 0, 0, 0}}; }
  static Dimension pressure() { return {{-1, 1, -2, 0, 0, 0}}; }
  static Dimension voltage() { return {{2, 1, -3, -1, 0, 0}}; }
  static Dimension angle() { return {{0, 0, 0, 0, 0, 1}}; }
  static Dimension density() { return {{-3, 1, 0, 0, 0, 0}}; }
  static Dimension viscosity() { return {{-1, 1, -1, 0, 0, 0}}; }
  static Dimension stiffness() { return {{0, 1, -2, 0, 0, 0}}; }                   // N/m
  static Dimension mass_flow() { return {{0, 1, -1, 0, 0, 0}}; }                   // kg/s
  static Dimension leak_coefficient() { return {{1, 0, 1, 0, 0, 0}}; }             // kg/(s Pa)
  static Dimension piezo_coefficient() { return {{-1, -1, 3, 1, 0, 0}}; }          // m/V = C/N
  static Dimension permittivity() { return {{-3, -1, 4, 2, 0, 0}}; }               // F/m
  static Dimension edge_rotational_stiffness() { return {{1, 1, -2, 0, 0, -1}}; }  // N m/(rad m)

  Dimension operator*(const Dimension& o) const;
  Dimension operator/(const Dimension& o) const;
  Dimension pow(int p) const;
  bool operator==(const Dimension& o) const = default;

  /// SI spelling, e.g. "kg m^-3"; "-" for dimensionless.
  std::string si_unit() const;
  /// A name a user recognises ("length", "pressure"), or the SI spelling.
  std::string describe() const;
};

struct Quantity {
  double value = 0.0;  // in SI units
  Dimension dimension;
};

/// The SI unit of a dimension as engineers write it ("Pa", "Hz", "N/m"), the
/// base-unit form ("m^-1 kg s^-2") where no named one fits.
std::string named_si_unit(const Dimension& d);

/// The magnitudes a non-zero value of a dimension may have, SI: orders of
/// magnitude beyond any micro compressor on either side, so a slip of unit or
/// exponent (1e-300 mm, 1e300 Pa) is refused before a solver sees it
/// (docs/device-schema.md). Dimensionless and other dimensions: finite.
struct PlausibleMagnitude {
  double min, max;
};
PlausibleMagnitude plausible_magnitude(const Dimension& d);

/// Parses a unit expression ("mm", "kg/m^3", "sccm/kPa"; "" is dimensionless).
/// Throws InputError (no field, no location) naming the bad symbol.
Quantity parse_unit(std::string_view unit);

/// Parses "<number> <unit>" into SI. Throws InputError on a malformed number or unit.
Quantity parse_quantity(std::string_view text);

/// Parses text and checks its dimension; a bare number is accepted only for a
/// dimensionless expectation. Throws InputError whose message names the
/// expected and the given dimension.
double parse_quantity_as(std::string_view text, const Dimension& expected);

/// 1 sccm in kg/s (0 degC, 101.325 kPa, air 1.2929 kg/m^3).
inline constexpr double kSccmInKgPerSecond = 1.2929 * 1e-6 / 60.0;

}  // namespace microcomp::pipeline
