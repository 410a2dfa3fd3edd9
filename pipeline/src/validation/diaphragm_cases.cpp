// The piezo unimorph against Tables 3-3, 3-4, 3-5 and Section 4.1.1, with the
// disc built from validation/data/piezo_disc.csv (Table 3-2, Appendix A) and
// the densities of the built-in material table (brass 8500, PZT-5A 7750 kg/m^3).
#include <fmt/format.h>

#include <cmath>

#include "../validation_cases.hpp"
#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/clpt.hpp"
#include "microcomp/pipeline/csv.hpp"
#include "microcomp/pipeline/materials.hpp"

namespace microcomp::pipeline {
namespace {

double quantity(const CsvTable& t, const std::string& name) { return t.lookup("quantity", name); }

/// Table 3-2's disc: brass plate 0..Ro under a PZT-5A disc 0..Ri, clamped at Ro.
fem::Laminate table_3_2_disc() {
  const CsvTable t = CsvTable::embedded("validation/data/piezo_disc.csv");
  fem::Laminate lam;
  lam.outer_radius = quantity(t, "plate_radius_Ro");
  lam.edge = fem::EdgeCondition::clamped;
  fem::AnnularLayer brass;
  brass.name = "brass";
  brass.youngs_modulus = quantity(t, "plate_E_brass");
  brass.poisson_ratio = quantity(t, "plate_nu_brass");
  brass.density = find_material("brass")->density;
  brass.thickness = quantity(t, "plate_thickness_Td");
  brass.r_outer = lam.outer_radius;
  fem::AnnularLayer pzt;
  pzt.name = "PZT-5A";
  pzt.youngs_modulus = quantity(t, "piezo_E_PZT5A");
  pzt.poisson_ratio = quantity(t, "piezo_nu");
  pzt.density = find_material("PZT-5A")->density;
  pzt.thickness = quantity(t, "piezo_thickness_Tp");
  pzt.r_outer = quantity(t, "piezo_radius_Ri");
  pzt.piezoelectric = true;
  pzt.d31 = quantity(t, "d31");
  lam.layers = {brass, pzt};
  return lam;
}

constexpr double kUm = 1e-6;

std::vector<ValidationCase> diaphragm_cases() {
  const fem::Laminate disc = table_3_2_disc();
  const fem::Face opposing = fem::Face::top;  // Table 3-4: pressure against the voltage bulge
  const fem::StrokeCoefficients clpt = fem::clpt_stroke_coefficients(disc, opposing);
  const fem::AxisymmetricPlate plate(disc);
  const fem::StrokeCoefficients fe = plate.stroke_coefficients(opposing);
  std::vector<ValidationCase> cases;

  const CsvTable t = CsvTable::embedded("validation/data/clpt_center_deflection.csv");
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double volts = t.number(r, "voltage_V"), pascals = t.number(r, "pressure_Pa");
    const bool table_3_3 = t.text(r, "source") == "Table 3-3";
    const double w = fem::center_deflection(clpt, volts, pascals) / kUm;
    cases.push_back(
        compare(fmt::format("diaphragm.{}.clpt_center_deflection.{:g}V_{:g}kPa",
                            table_3_3 ? "table_3_3" : "table_3_4", volts, pascals / 1e3),
                t.text(r, "source") + " CLPT column", t.number(r, "clpt_um"), w, "um",
                Tolerance::relative(table_3_3 ? 0.01 : 0.02),
                fmt::format("closed form (Appendix A, N layers); printed values are truncated; the "
                            "dissertation's FEA column gives {} um (3-D FEA, ~3.7% softer)",
                            t.text(r, "fea_um"))));
  }

  // FE against the closed form on the same disc, default mesh.
  const std::string mesh =
      fmt::format("{} elements, {} DOFs", plate.mesh().element_count(), plate.dof_count());
  cases.push_back(compare("diaphragm.fe_vs_clpt.center_deflection_per_volt", "CLPT closed form",
                          clpt.center_deflection_per_volt / kUm,
                          fe.center_deflection_per_volt / kUm, "um/V", Tolerance::relative(1e-3),
                          "axisymmetric plate FE, " + mesh));
  cases.push_back(compare("diaphragm.fe_vs_clpt.stroke_volume_per_volt", "CLPT closed form",
                          clpt.stroke_volume_per_volt, fe.stroke_volume_per_volt, "m^3/V",
                          Tolerance::relative(1e-3), "C_E, " + mesh));
  cases.push_back(compare("diaphragm.fe_vs_clpt.stroke_volume_per_pascal", "CLPT closed form",
                          clpt.stroke_volume_per_pascal, fe.stroke_volume_per_pascal, "m^3/Pa",
                          Tolerance::relative(1e-3), "C_P, " + mesh));

  const CsvTable dyn = CsvTable::embedded("validation/data/diaphragm_dynamics.csv");
  const fem::AxisymmetricModes modes = plate.solve_modes();
  cases.push_back(compare(
      "diaphragm.first_mode", "Table 3-5 FEA", quantity(dyn, "resonance_fea"),
      modes.frequency.front(), "Hz", Tolerance::relative(0.10),
      fmt::format("clamped edge, consistent mass, densities brass {:g} and PZT-5A {:g} kg/m^3; "
                  "the measured {:g} Hz (O-ring mount, softer than a clamp) is {:.1f}% lower",
                  disc.layers[0].density, disc.layers[1].density,
                  quantity(dyn, "resonance_measured"),
                  100.0 * (1.0 - quantity(dyn, "resonance_measured") / modes.frequency.front()))));
  // Section 4.1.1: the volume under the static profile whose center is at 13 um.
  const double volts_13um = 13.0 * kUm / fe.center_deflection_per_volt;
  cases.push_back(compare("diaphragm.half_stroke_volume_at_13um", "Section 4.1.1 (Figure 3-12)",
                          quantity(dyn, "stroke_half_volume_at_13um_center"),
                          fe.stroke_volume_per_volt * volts_13um, "m^3", Tolerance::relative(0.15),
                          fmt::format("static FE profile at {:.1f} V", volts_13um)));
  cases.push_back(
      compare("diaphragm.blocking_pressure_60V", "Section 3.1.6 (Figure 3-10, read off the plot)",
              quantity(dyn, "collapse_pressure_at_60V"), fem::blocking_pressure(fe, 60.0), "Pa",
              Tolerance::relative(0.05),
              "pressure opposing the 60 V bulge that brings the center back to zero; the figure's "
              "'near 10 kPa' is a reading, hence 5%"));
  return cases;
}

}  // namespace

void register_diaphragm_cases(std::vector<ValidationGroup>& groups) {
  groups.push_back({"piezo diaphragm", diaphragm_cases});
}

}  // namespace microcomp::pipeline
