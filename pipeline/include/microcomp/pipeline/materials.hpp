// Built-in material table for device files. A device names a material
// ("brass", "PZT-5A", ...) or gives its properties inline; either way the
// solvers receive plain SI numbers. Every entry says where its numbers come from.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace microcomp::pipeline {

struct Material {
  std::string name;
  double youngs_modulus = 0.0;           // Pa
  double poisson_ratio = 0.0;            // -
  double density = 0.0;                  // kg/m^3
  std::optional<double> d31;             // m/V, piezoelectric layers only
  std::optional<double> permittivity;    // F/m, eps33 at constant stress, piezo only
  std::string source;                    // where the numbers come from
  std::optional<double> loss_tangent{};  // -, dielectric tan delta at low field, piezo only
};

/// The built-in table: brass, PZT-5A, PZT-4, SU-8, silicon, stainless steel, acrylic.
const std::vector<Material>& builtin_materials();

/// Looks a material up by name, case-insensitively ("pzt-5a" finds PZT-5A).
std::optional<Material> find_material(std::string_view name);

/// Vacuum permittivity, F/m (CODATA 2018).
inline constexpr double kVacuumPermittivity = 8.8541878128e-12;

}  // namespace microcomp::pipeline
