// Unit conversions at the edges, for the units that trip people.
// sccm is a MASS flow: standard cubic centimetres per minute at 0 degC and
// 101.325 kPa, air density 1.2929 kg/m^3, so 1 sccm = 1e-6 m^3 * 1.2929 / 60 s
// = 2.15483e-8 kg/s.
#pragma once

namespace microcomp::lumped {

inline constexpr double kStandardAirDensity = 1.2929;  // kg/m^3 at 0 degC, 101.325 kPa
inline constexpr double kKgPerSecondPerSccm = 1e-6 * kStandardAirDensity / 60.0;

/// kg/s -> sccm
constexpr double kg_per_s_to_sccm(double mass_flow) { return mass_flow / kKgPerSecondPerSccm; }
/// sccm -> kg/s
constexpr double sccm_to_kg_per_s(double sccm) { return sccm * kKgPerSecondPerSccm; }
/// Leak coefficient beta: sccm/kPa -> kg/(s Pa)   (Eq. 5-1, Table 5-1)
constexpr double sccm_per_kpa_to_si(double beta) { return sccm_to_kg_per_s(beta) / 1000.0; }

}  // namespace microcomp::lumped
