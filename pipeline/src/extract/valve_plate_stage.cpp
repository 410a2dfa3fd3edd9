// The tethered valve plate (Section 3.2.5, Table 3-10): stiffness k_v, effective
// mass, the first modes and the beam-formula estimate (Eq. 3-29 to 3-32) from
// the valve's structural model (valves[].model: plate, kirchhoff_plate or solid) on
// its tether geometry or outline polygon.
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "microcomp/core/errors.hpp"
#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/meshes/vtu.hpp"
#include "microcomp/pipeline/planform_meshes.hpp"
#include "microcomp/pipeline/valve_coupling.hpp"
#include "valve_names.hpp"
#include "valve_reports.hpp"
#include "valve_stages.hpp"

namespace microcomp::pipeline {
namespace {

/// VTU of the valve: static deflection per pascal on the plate and every mode shape.
void write_valve_vtu(std::ostream& out, const fem::ValvePlateCharacterization& c) {
  std::vector<meshes::VtuField> fields;
  fields.push_back({"w_per_pascal_m_per_Pa", 1, c.pressure_solution.w});
  for (std::size_t k = 0; k < c.modal.w.size(); ++k)
    fields.push_back(
        {fmt::format("mode{}_{:.0f}Hz_w", k + 1, c.modal.frequency[k]), 1, c.modal.w[k]});
  meshes::write_vtu(out, c.mesh, fields, {}, meshes::valve_region_names(c.mesh));
}

/// What each structural model is, for the parameters' model strings.
std::string structure_description(const fem::ValvePlateCharacterization& c) {
  switch (c.model) {
    case fem::ValveStructureModel::solid:
    case fem::ValveStructureModel::coarse_solid:
      return fmt::format(
          "3-D solid FE (18-node quadratic wedges, {} layers through the "
          "thickness, {} mesh), clamped anchor faces",
          c.solid_layers, c.model == fem::ValveStructureModel::solid ? "reference" : "production");
    case fem::ValveStructureModel::kirchhoff_plate:
      return "planform plate FE (DKT bending + membrane triangles, Kirchhoff torsion), clamped "
             "at the anchors";
    case fem::ValveStructureModel::plate:
      break;
  }
  return fmt::format(
      "planform plate FE (DKT bending + membrane triangles) with Saint-Venant "
      "torsion on {} arm triangles, clamped at the anchors",
      c.torsion_corrected_triangles);
}

}  // namespace

void report_valve_plate(const Device& device, const Valve& valve,
                        const fem::ValvePlateCharacterization& c, ExtractOutput& out) {
  const std::string prefix = valve_prefix(device, valve);
  const fem::ValvePlateMaterial material = valve_material(valve);
  const std::string structure = structure_description(c);
  const nlohmann::ordered_json settings = {{"model", structure},
                                           {"structure_model", fem::to_string(c.model)},
                                           {"triangles", c.mesh_quality.triangles},
                                           {"dofs", c.dof_count},
                                           {"min_angle_degrees", c.mesh_quality.min_angle_degrees},
                                           {"youngs_modulus", material.youngs_modulus},
                                           {"poisson_ratio", material.poisson_ratio},
                                           {"density", material.density},
                                           {"thickness", valve.plate_thickness},
                                           {"material_source", valve.material.source}};
  auto add = [&](const std::string& name, double value, const char* unit,
                 const std::string& model) {
    out.parameters.add(prefix + name, {value, unit, model, std::nullopt, settings});
  };
  const std::string fe = fem::to_string(c.model) + std::string(" model");
  add("stiffness", c.stiffness, "N/m",
      "uniform pressure on the plate disc / mean plate deflection (" + fe + ")");
  if (c.stiffness_point_load > 0.0)
    add("stiffness_point_load", c.stiffness_point_load, "N/m",
        "central point force / centre deflection (" + fe + ")");
  add("effective_mass", c.effective_mass, "kg",
      "1 / a_p^2: modal mass of the piston mode seen from the plate disc's mean lift (" + fe + ")");
  add("f1", c.f1, "Hz", "lowest mode of any kind, consistent mass, unloaded (" + fe + ")");
  add("piston_mode_frequency", c.piston_mode_frequency, "Hz",
      "the mode carrying most of the static disc compliance (" + fe + ")");
  add("piston_compliance_share", c.piston_compliance_share, "-",
      "k_v a_p^2 / omega_p^2: the piston mode's share of the static disc compliance");
  add("tilt_mode_frequency", c.tilt_mode_frequency, "Hz", "lowest tilt mode (" + fe + ")");
  add("plate_mass", c.total_mass, "kg", "mass of the plate and arms (planform area x t x rho)");
  if (c.beam_formula_stiffness > 0.0) {
    nlohmann::ordered_json beam = settings;
    beam["fe_over_beam_formula"] = c.stiffness / c.beam_formula_stiffness;
    out.parameters.add(
        prefix + "stiffness_beam_formula",
        {c.beam_formula_stiffness, "N/m",
         "fixed-guided beams in series, arms in parallel (Eq. 3-29 to 3-32)", std::nullopt, beam});
  }

  const std::string stem = device.valves.size() == 1 ? std::string("valve") : "valve_" + valve.name;
  Table modes{stem + "_modes.csv",
              {"mode", "frequency [Hz]", "piston_participation [-]", "tilt_participation [-]",
               "out_of_plane_fraction [-]", "compliance_share [-]"},
              {}};
  std::string kinds;
  for (std::size_t k = 0; k < c.modes.size(); ++k) {
    const fem::ValveMode& m = c.modes[k];
    modes.rows.push_back({static_cast<double>(k + 1), m.frequency, m.piston_participation,
                          m.tilt_participation, m.out_of_plane_fraction, m.compliance_share});
    kinds += fmt::format("{}{} {:.0f} Hz ({})", k ? ", " : "", k + 1, m.frequency,
                         fem::to_string(m.kind));
  }
  out.tables.push_back(std::move(modes));
  out.notes.push_back(
      c.beam_formula_stiffness > 0.0
          ? fmt::format("{}: {} k_v = {:.1f} N/m (beam formula Eq. 3-29..3-32: {:.1f} "
                        "N/m, FE/beam {:.2f}); modes {}",
                        valve.name, fe, c.stiffness, c.beam_formula_stiffness,
                        c.stiffness / c.beam_formula_stiffness, kinds)
          : fmt::format("{}: {} k_v = {:.1f} N/m (outline valve: no beam chain for "
                        "Eq. 3-29..3-32); modes {}",
                        valve.name, fe, c.stiffness, kinds));
  if (c.in_plane_mode_below_piston)
    out.warnings.push_back(fmt::format(
        "{}: an in-plane mode lies below the piston mode ({:.0f} Hz); the lumped valve, a "
        "piston oscillator, does not see it",
        valve.name, c.piston_mode_frequency));
  out.files.emplace_back(stem + "_plate.vtu",
                         [c](std::ostream& stream) { write_valve_vtu(stream, c); });
}

std::vector<ValveDerivation> extract_valves(const Device& device, bool fluid_structure,
                                            ExtractOutput& out) {
  std::vector<ValveDerivation> derived(device.valves.size());
  if (!fluid_structure)
    out.notes.push_back(
        "valve fluid-structure: skipped (--skip valve-fluid-structure); the plate alone is "
        "characterised, and zeta and the film load come from the device file");
  for (std::size_t v = 0; v < device.valves.size(); ++v) {
    const Valve& valve = device.valves[v];
    if (!valve.has_planform()) {
      out.notes.push_back(fmt::format(
          "{}: no tether or planform, so k_v, m_eff, the modes and the ring-down are not "
          "derived (the lumped block's values are used)",
          valve.name));
      continue;
    }
    // One plate FE serves the plate characterisation and the coupling at the
    // initial gap (checked > 0 before the stages run). The solid model
    // characterises the plate on its own mesh; the coupling stays on the plate.
    std::optional<ValveStructure> structure;
    if (fluid_structure) structure.emplace(device, valve);
    fem::ValvePlateCharacterization c =
        characterize_valve(device, valve, structure ? &*structure : nullptr);
    report_valve_plate(device, valve, c, out);
    derived[v].plate = std::make_shared<const fem::ValvePlateCharacterization>(std::move(c));
    if (!structure) continue;
    const ValveFsi fsi = compute_valve_fsi(device, valve, *structure);
    report_valve_fsi(device, valve, *structure, fsi, out);
    derived[v].ring_down = fsi.ring_down.fit;
    derived[v].film_load_per_pascal = fsi.film_load_per_pascal;
  }
  return derived;
}

}  // namespace microcomp::pipeline
