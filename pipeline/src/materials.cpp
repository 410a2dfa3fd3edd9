#include "microcomp/pipeline/materials.hpp"

#include <algorithm>
#include <cctype>

namespace microcomp::pipeline {

const std::vector<Material>& builtin_materials() {
  static const std::vector<Material> table = {
      {"brass", 110e9, 0.27, 8500.0, std::nullopt, std::nullopt,
       "E: dissertation Table 3-2; nu: Appendix A; density: 8500 kg/m^3, typical of "
       "CuZn37 (8.4-8.7 g/cm^3)"},
      {"PZT-5A", 63e9, 0.30, 7750.0, 175e-12, 1700.0 * kVacuumPermittivity,
       "E, d31 (magnitude as printed, 175e-12 C/N): Table 3-2; nu: Appendix A; density "
       "7750 kg/m^3, eps33^T = 1700 eps0 and tan delta = 0.02: PZT-5A (Navy II) datasheet "
       "values (low-field dissipation factor at 1 kHz)",
       0.02},
      {"PZT-4", 81.3e9, 0.31, 7500.0, 123e-12, 1300.0 * kVacuumPermittivity,
       "PZT-4 (Navy I) datasheet values: 1/s11^E = 81.3 GPa, nu = -s12/s11 = 0.31, "
       "|d31| = 123e-12 m/V, eps33^T = 1300 eps0, 7500 kg/m^3, tan delta = 0.004 (low field)",
       0.004},
      {"SU-8", 4.02e9, 0.22, 1145.0, std::nullopt, std::nullopt,
       "E = 4.02 GPa, nu = 0.22: hard-baked SU-8 (Lorenz et al. 1997; the literature spans "
       "2-5 GPa with bake); density 1145 kg/m^3: dissertation Appendix B"},
      {"silicon", 169e9, 0.064, 2329.0, std::nullopt, std::nullopt,
       "single-crystal Si along <110> in a (100) wafer (Hopcroft et al., JMEMS 2010)"},
      {"stainless steel", 193e9, 0.29, 8000.0, std::nullopt, std::nullopt,
       "AISI 304 annealed, typical handbook values"},
      {"acrylic", 3.2e9, 0.35, 1180.0, std::nullopt, std::nullopt,
       "PMMA, typical handbook values (the housing material, Section 5.3)"},
  };
  return table;
}

std::optional<Material> find_material(std::string_view name) {
  auto lower = [](std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
  };
  const std::string key = lower(name);
  for (const Material& m : builtin_materials())
    if (lower(m.name) == key) return m;
  return std::nullopt;
}

}  // namespace microcomp::pipeline
