// The microcomp Python module: devices read with the same validation and
// messages as the program, and extract's results as typed objects. A bad
// device raises microcomp.InputError ("file:line:col: field: message"); a
// failed solve raises microcomp.SolverError. Long solves release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/progress.hpp"
#include "microcomp/pipeline/results.hpp"
#include "microcomp/pipeline/simulate.hpp"
#include "microcomp/pipeline/version.hpp"

namespace py = pybind11;
namespace mp = microcomp::pipeline;

namespace {

/// The stages `extract` runs, as extract --skip chooses them (plots never: the
/// module returns numbers; write them with the program).
mp::ExtractOptions stages(bool navier_stokes, bool fluid_structure, bool lumped) {
  mp::ExtractOptions o;
  o.plots = false;
  o.navier_stokes = navier_stokes;
  o.fluid_structure = fluid_structure;
  o.lumped = lumped;
  return o;
}

/// A time trace as NumPy arrays: {"time": array, "chamber1_pressure": array, ...}
/// and their SI units, from the table's "name [unit]" columns.
struct Simulation {
  py::dict trace;
  py::dict units;
  std::string summary;
  std::vector<std::string> warnings;
};

/// What extract derived: parameters.json's numbers and its tables as arrays.
struct Extraction {
  py::dict parameters;  // {name: Parameter}
  py::dict tables;      // {table: {column: NumPy array}}, e.g. tables["performance_curve"]
  py::dict units;       // {table: {column: SI unit}}
};

/// A table's "name [unit]" columns as {name: array} and {name: unit}.
std::pair<py::dict, py::dict> columns_of(const mp::Table& t) {
  py::dict arrays, units;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    const auto [name, unit] = mp::split_label(t.columns[c]);
    py::array_t<double> values(static_cast<py::ssize_t>(t.rows.size()));
    auto v = values.mutable_unchecked<1>();
    for (std::size_t k = 0; k < t.rows.size(); ++k) v(static_cast<py::ssize_t>(k)) = t.rows[k][c];
    arrays[py::str(name)] = values;
    units[py::str(name)] = unit.empty() ? "-" : unit;
  }
  return {arrays, units};
}

Extraction extraction_of(const mp::ExtractOutput& out) {
  Extraction e;
  for (const auto& [name, p] : out.parameters.entries()) e.parameters[py::str(name)] = p;
  for (const mp::Table& t : out.tables) {
    const std::string stem = t.file_name.substr(0, t.file_name.rfind('.'));
    auto [arrays, units] = columns_of(t);
    e.tables[py::str(stem)] = arrays;
    e.units[py::str(stem)] = units;
  }
  return e;
}

Simulation simulation_of(const mp::SimulateResult& r) {
  Simulation s;
  s.summary = r.summary;
  s.warnings = r.warnings;
  std::tie(s.trace, s.units) = columns_of(r.trace);
  return s;
}

}  // namespace

PYBIND11_MODULE(microcomp, m) {
  m.doc() =
      "microcomp: a piezo micro gas compressor from geometry to performance curve.\n"
      "SI units throughout: every value is in the unit its `unit` names.";
  m.attr("__version__") = microcomp::kVersion;

  static py::exception<microcomp::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<microcomp::SolverError> solver_error(m, "SolverError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const microcomp::InputErrors& e) {
      input_error(e.what());  // every problem of the file, one per line
    } catch (const microcomp::InputError& e) {
      input_error(e.what());
    } catch (const microcomp::SolverError& e) {
      solver_error(e.what());
    }
  });

  py::class_<mp::Device>(m, "Device", "A device file as read and checked (docs/device-schema.md).")
      .def_readonly("name", &mp::Device::name, "The device's name")
      .def_property_readonly(
          "stage_count", [](const mp::Device& d) { return d.stages.size(); },
          "Number of compressor stages")
      .def_property_readonly(
          "valve_names",
          [](const mp::Device& d) {
            std::vector<std::string> names;
            for (const auto& v : d.valves) names.push_back(v.name);
            return names;
          },
          "Names of the device's valves");

  m.def("load_device", &mp::load_device, py::arg("path"),
        "Reads and checks a device file; raises InputError naming every problem with its "
        "file:line:col.");
  m.def("default_device", &mp::default_device, "The built-in device (le-single-stage).");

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
      .def_readonly("units", &Extraction::units, "{table: {column: SI unit}}");

  py::class_<Simulation>(m, "Simulation",
                         "One lumped operating point at its periodic state, with time traces.")
      .def_readonly("trace", &Simulation::trace,
                    "{name: NumPy array} over the recorded cycles: time, each node's pressure, "
                    "volume and drive voltage, each valve's lift and flow (SI, see units)")
      .def_readonly("units", &Simulation::units, "{name: SI unit} of each trace")
      .def_readonly("summary", &Simulation::summary, "The operating point, as simulate prints it")
      .def_readonly("warnings", &Simulation::warnings, "Warnings, one line each");

  m.def(
      "simulate",
      [](const mp::Device& device, double back_pressure, std::optional<double> frequency,
         int cycles, int samples, bool navier_stokes) {
        mp::SimulateOptions o;
        o.back_pressure = back_pressure;
        o.frequency = frequency;
        o.cycles = cycles;
        o.samples_per_cycle = samples;
        o.navier_stokes = navier_stokes;
        o.quiet = true;
        mp::SimulateResult r;
        {
          py::gil_scoped_release release;  // the chain and the periodic solve: seconds
          r = mp::run_simulate(device, o);
        }
        return simulation_of(r);
      },
      py::arg("device"), py::arg("back_pressure") = 0.0, py::arg("frequency") = py::none(),
      py::arg("cycles") = 2, py::arg("samples") = 400, py::arg("navier_stokes") = true,
      "One operating point of the lumped model, as `microcomp simulate` runs it.\n\n"
      "back_pressure: outlet gauge pressure, Pa. frequency: stage 1's drive, Hz (None: the\n"
      "device's; the other stages keep their ratio). cycles, samples: cycles recorded at\n"
      "the periodic state and samples per cycle. navier_stokes: derive C_f / xi by\n"
      "Navier-Stokes as extract does. Returns a Simulation with NumPy traces.");

  m.def(
      "extract",
      [](const mp::Device& device, bool navier_stokes, bool fluid_structure, bool lumped) {
        mp::ExtractOutput out;
        {
          py::gil_scoped_release release;  // seconds of solver work
          mp::Progress quiet(false);
          out = mp::run_extract(device, stages(navier_stokes, fluid_structure, lumped), quiet);
        }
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
