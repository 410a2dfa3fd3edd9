// The extraction stages, each returning its typed result, and extract itself.
#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/progress.hpp"
#include "microcomp/pipeline/stages.hpp"

namespace microcomp::python {
namespace {

namespace mp = microcomp::pipeline;

/// What extract derived: parameters.json's numbers and its tables as arrays.
struct Extraction {
  py::dict parameters;  // {name: Parameter}
  py::dict tables;      // {table: {column: NumPy array}}, e.g. tables["performance_curve"]
  py::dict units;       // {table: {column: SI unit}}
  std::vector<std::string> notes;
  std::vector<std::string> warnings;
};

/// A list of tables as {stem: {column: array}} and {stem: {column: unit}}.
std::pair<py::dict, py::dict> tables_of(const std::vector<mp::Table>& tables) {
  py::dict arrays, units;
  for (const mp::Table& t : tables) {
    const std::string stem = t.file_name.substr(0, t.file_name.rfind('.'));
    auto [columns, column_units] = columns_of(t);
    arrays[py::str(stem)] = columns;
    units[py::str(stem)] = column_units;
  }
  return {arrays, units};
}

Extraction extraction_of(const mp::ExtractOutput& out) {
  Extraction e;
  for (const auto& [name, p] : out.parameters.entries()) e.parameters[py::str(name)] = p;
  std::tie(e.tables, e.units) = tables_of(out.tables);
  e.notes = out.notes;
  e.warnings = out.warnings;
  return e;
}

void bind_results(py::module_& m) {
  py::class_<mp::Parameter>(m, "Parameter", "One number of parameters.json.")
      .def_readonly("value", &mp::Parameter::value, "The value, in `unit` (SI)")
      .def_readonly("unit", &mp::Parameter::unit, "SI unit, '-' for dimensionless")
      .def_readonly("model", &mp::Parameter::model, "The model and equation it comes from")
      .def_readonly("sigma", &mp::Parameter::sigma, "One standard deviation where a fit gave one")
      .def("__repr__", [](const mp::Parameter& p) {
        return "<Parameter " + py::repr(py::float_(p.value)).cast<std::string>() + " " + p.unit +
               ">";
      });

  py::class_<Extraction>(m, "Extraction", "What extract derived for a device.")
      .def_readonly("parameters", &Extraction::parameters, "{name: Parameter} (parameters.json)")
      .def_readonly("tables", &Extraction::tables,
                    "{table: {column: NumPy array}}, the CSV tables (SI)")
      .def_readonly("units", &Extraction::units, "{table: {column: SI unit}}")
      .def_readonly("notes", &Extraction::notes, "Notes extract prints after its summary")
      .def_readonly("warnings", &Extraction::warnings, "Warnings, one line each");
}

void bind_diaphragm(py::module_& m) {
  py::class_<mp::DiaphragmModeShape>(m, "DiaphragmMode",
                                     "One axisymmetric mode of the diaphragm, mass normalised.")
      .def_readonly("frequency", &mp::DiaphragmModeShape::frequency, "Hz")
      .def_readonly("force_per_volt", &mp::DiaphragmModeShape::force_per_volt,
                    "theta: modal force of the drive per volt, N/(V sqrt(kg))")
      .def_readonly("volume", &mp::DiaphragmModeShape::volume,
                    "m^3 of displaced volume per unit modal coordinate")
      .def_readonly("center_deflection", &mp::DiaphragmModeShape::center_deflection,
                    "m of centre deflection per unit modal coordinate");
  py::class_<mp::DiaphragmStroke>(m, "DiaphragmStroke",
                                  "The diaphragm's stroke coefficients (Eq. 3-2) and modes.")
      .def_readonly("volume_per_pascal", &mp::DiaphragmStroke::volume_per_pascal,
                    "C_P, m^3/Pa, static, for a pressure opposing the voltage bulge (< 0)")
      .def(
          "volume_per_volt",
          [](const mp::DiaphragmStroke& s, double frequency) {
            return s.volume_per_volt.at(frequency);
          },
          py::arg("frequency"),
          "S(f), m^3/V (complex): displaced volume per volt of drive at frequency f (Hz)")
      .def_readonly("modes", &mp::DiaphragmStroke::modes, "The lowest modes (DiaphragmMode)")
      .def_readonly("clamped_capacitance", &mp::DiaphragmStroke::clamped_capacitance,
                    "C0 of the electrodes at zero strain, F (None without a permittivity)");
  m.def(
      "diaphragm",
      [](const mp::Device& d) { return solve([&] { return mp::derive_diaphragm(d); }); },
      py::arg("device"),
      "extract's diaphragm stage (axisymmetric plate FE): C_P, S(f), modes, C0.");
}

/// One loss factor of a valve's Navier-Stokes fit, or None where the stage did not run.
template <fit::Estimate fit::LossFactorFit::*factor>
std::optional<fit::Estimate> loss_factor(const mp::ValveDerivation& v) {
  if (!v.loss_factors) return std::nullopt;
  return (*v.loss_factors).*factor;
}

void bind_valve_plate(py::module_& m) {
  using fem::ValveMode;
  using fem::ValvePlateCharacterization;
  py::class_<ValveMode>(m, "ValveMode", "One mode of the valve plate.")
      .def_readonly("frequency", &ValveMode::frequency, "Hz")
      .def_property_readonly(
          "kind", [](const ValveMode& v) { return std::string(fem::to_string(v.kind)); },
          "piston, tilt, plate_bending, arm, in_plane or other")
      .def_readonly("piston_participation", &ValveMode::piston_participation, "in [0, 1]")
      .def_readonly("tilt_participation", &ValveMode::tilt_participation, "in [0, 1]")
      .def_readonly("out_of_plane_fraction", &ValveMode::out_of_plane_fraction,
                    "share of the kinetic energy out of the plane, in [0, 1]")
      .def_readonly("compliance_share", &ValveMode::compliance_share,
                    "share of the static plate-disc compliance, in [0, 1]");
  py::class_<ValvePlateCharacterization, std::shared_ptr<ValvePlateCharacterization>>(
      m, "ValvePlate", "The tethered valve plate by planform FE (or the 3-D solid reference).")
      .def_property_readonly(
          "model", [](const ValvePlateCharacterization& v) { return fem::to_string(v.model); },
          "coarse_solid, plate, kirchhoff_plate or solid")
      .def_readonly("stiffness", &ValvePlateCharacterization::stiffness,
                    "k_v, N/m: p A_plate / mean plate deflection under a uniform p")
      .def_readonly("effective_mass", &ValvePlateCharacterization::effective_mass,
                    "m_eff, kg, of the piston mode")
      .def_readonly("f1", &ValvePlateCharacterization::f1, "Lowest frequency, Hz")
      .def_readonly("piston_mode_frequency", &ValvePlateCharacterization::piston_mode_frequency,
                    "Hz")
      .def_readonly("tilt_mode_frequency", &ValvePlateCharacterization::tilt_mode_frequency,
                    "Hz (0 if none among the modes)")
      .def_readonly("beam_formula_stiffness", &ValvePlateCharacterization::beam_formula_stiffness,
                    "Eq. 3-29..3-32, N/m (0 where the arms have no beam formula)")
      .def_readonly("plate_mass", &ValvePlateCharacterization::plate_mass, "kg")
      .def_readonly("total_mass", &ValvePlateCharacterization::total_mass, "kg")
      .def_readonly("dof_count", &ValvePlateCharacterization::dof_count, "free DOFs")
      .def_readonly("modes", &ValvePlateCharacterization::modes, "ValveMode list");
  py::class_<mp::ValveDerivation>(m, "ValveDerivation",
                                  "What the valve stages derived for one valve (None where a "
                                  "stage did not apply).")
      .def_property_readonly(
          "plate",
          [](const mp::ValveDerivation& v) {
            return std::const_pointer_cast<ValvePlateCharacterization>(v.plate);
          },
          "ValvePlate (None without a planform)")
      .def_property_readonly(
          "damping_ratio",
          [](const mp::ValveDerivation& v) -> std::optional<fit::Estimate> {
            if (!v.ring_down) return std::nullopt;
            return v.ring_down->damping_ratio;
          },
          "zeta from the fluid-structure ring-down (Estimate), or None")
      .def_readonly("film_load_per_pascal", &mp::ValveDerivation::film_load_per_pascal,
                    "C_d A_v, m^2: the film's load per pascal, or None")
      .def_property_readonly("xi1", loss_factor<&fit::LossFactorFit::xi1>,
                             "Navier-Stokes viscous loss factor (Estimate), or None")
      .def_property_readonly("xi2", loss_factor<&fit::LossFactorFit::xi2>,
                             "Navier-Stokes quadratic loss factor (Estimate), or None")
      .def_readonly("flow_coefficient", &mp::ValveDerivation::flow_coefficient,
                    "Bernoulli C_f from the Navier-Stokes points (Estimate), or None");
  m.def(
      "valve_plates",
      [](const mp::Device& d, bool fluid_structure) {
        return solve([&] { return mp::derive_valves(d, fluid_structure); });
      },
      py::arg("device"), py::arg("fluid_structure") = false,
      "extract's valve plate stage (planform FE: k_v, m_eff, modes) for every valve, in\n"
      "device order; with fluid_structure=True also the fluid-structure stage (zeta, C_d A_v).");
  m.def(
      "loss_factors",
      [](const mp::Device& d, std::vector<mp::ValveDerivation> valves) {
        return solve([&] {
          mp::Progress quiet(false);
          mp::derive_loss_factors(d, valves, quiet);
          return valves;
        });
      },
      py::arg("device"), py::arg("valves"),
      "extract's Navier-Stokes loss-factor stage: xi1, xi2 and C_f at each valve's working\n"
      "gap, added to `valves` (from valve_plates); returns the completed list.");
  m.def(
      "gap_flow",
      [](const mp::Device& d) {
        const auto tables = solve([&] { return mp::derive_valve_gap_flow(d); });
        return tables_of(tables).first;
      },
      py::arg("device"),
      "extract's valve gap-flow stage: the lubrication pressure-flow curves of each valve\n"
      "(Eq. 3-19..3-27) as {table: {column: NumPy array}}, SI (flows in m^3/s, Pa).");
}

}  // namespace

void bind_stages(py::module_& m) {
  bind_results(m);
  bind_diaphragm(m);
  bind_valve_plate(m);
  m.def(
      "extract",
      [](const mp::Device& device, bool navier_stokes, bool fluid_structure, bool lumped) {
        const mp::ExtractOutput out = solve([&] {
          mp::Progress quiet(false);
          return mp::run_extract(device, extract_options(navier_stokes, fluid_structure, lumped),
                                 quiet);
        });
        if (out.failure) throw microcomp::SolverError(out.failure->stage, out.failure->error);
        return extraction_of(out);
      },
      py::arg("device"), py::arg("navier_stokes") = true, py::arg("fluid_structure") = true,
      py::arg("lumped") = true,
      "Derives every parameter of a device, as `microcomp extract` does.\n\n"
      "navier_stokes, fluid_structure, lumped: run those stages (as extract --skip).\n"
      "Returns an Extraction: .parameters {name: Parameter}, the names and values of\n"
      "parameters.json (SI); .tables {table: {column: NumPy array}} and .units, the CSV\n"
      "tables it writes (performance_curve, frequency_sweep, valve_pressure_flow, ...).\n"
      "Raises InputError for a device the chain cannot take, SolverError for a failed stage.");
}

}  // namespace microcomp::python
