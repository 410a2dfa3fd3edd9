// The microcomp Python module: devices read with the same validation and
// messages as the program, every extraction stage and the lumped compressor
// returning typed results, the fits and the design studies. A bad input raises
// microcomp.InputError ("file:line:col: field: message"), a failed solve
// microcomp.SolverError, Ctrl-C during a solve KeyboardInterrupt. Long solves
// release the GIL. SI units throughout.
#include <pybind11/pybind11.h>

#include <csignal>
#include <mutex>

#include "bindings.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/core/interrupt.hpp"
#include "microcomp/pipeline/version.hpp"

namespace microcomp::python {

pipeline::ExtractOptions extract_options(bool navier_stokes, bool fluid_structure, bool lumped) {
  pipeline::ExtractOptions o;
  o.plots = false;
  o.navier_stokes = navier_stokes;
  o.fluid_structure = fluid_structure;
  o.lumped = lumped;
  return o;
}

std::pair<py::dict, py::dict> columns_of(const pipeline::Table& table) {
  py::dict arrays, units;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    const auto [name, unit] = pipeline::split_label(table.columns[c]);
    py::array_t<double> values(static_cast<py::ssize_t>(table.rows.size()));
    auto v = values.mutable_unchecked<1>();
    for (std::size_t k = 0; k < table.rows.size(); ++k)
      v(static_cast<py::ssize_t>(k)) = table.rows[k][c];
    arrays[py::str(name)] = values;
    units[py::str(name)] = unit.empty() ? "-" : unit;
  }
  return {arrays, units};
}

namespace {
std::mutex solves_mutex;
int running_solves = 0;
struct sigaction interpreter_sigint;  // the handler put back after the last solve
extern "C" void request_stop(int) { request_interrupt(); }
}  // namespace

InterruptibleSolve::InterruptibleSolve() {
  std::lock_guard<std::mutex> lock(solves_mutex);
  if (running_solves++ > 0) return;
  clear_interrupt();
  struct sigaction stop {};
  stop.sa_handler = &request_stop;
  sigemptyset(&stop.sa_mask);
  sigaction(SIGINT, &stop, &interpreter_sigint);
}

InterruptibleSolve::~InterruptibleSolve() {
  std::lock_guard<std::mutex> lock(solves_mutex);
  if (--running_solves > 0) return;
  sigaction(SIGINT, &interpreter_sigint, nullptr);
  clear_interrupt();
}

py::array_t<double> array_of(const std::vector<double>& values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

}  // namespace microcomp::python

PYBIND11_MODULE(microcomp, m) {
  namespace mpy = microcomp::python;
  namespace py = pybind11;
  m.doc() =
      "microcomp: a piezo micro gas compressor from geometry to performance curve.\n\n"
      "Devices: load_device, device_from_dict, default_device. Stages of extract, each\n"
      "returning its typed result: diaphragm, valve_plates, loss_factors, gap_flow,\n"
      "lumped_model; extract runs them all. The lumped compressor: operating_point,\n"
      "performance_curve, max_pressure_rise, frequency_sweep, trace, simulate. Fits:\n"
      "fit. Studies: sweep, design. SI units throughout: every value is in the unit\n"
      "its `unit` names or its docstring states.";
  m.attr("__version__") = microcomp::kVersion;

  static py::exception<microcomp::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<microcomp::SolverError> solver_error(m, "SolverError", PyExc_RuntimeError);
  input_error.attr("__doc__") =
      "Bad input: the message names every problem as 'file:line:col: field: message'.";
  solver_error.attr("__doc__") = "A solve failed: the message says what failed and how far it got.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const microcomp::InputErrors& e) {
      input_error(e.what());  // every problem of the file, one per line
    } catch (const microcomp::InputError& e) {
      input_error(e.what());
    } catch (const microcomp::SolverError& e) {
      solver_error(e.what());
    } catch (const microcomp::Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });

  mpy::bind_devices(m);
  mpy::bind_stages(m);
  mpy::bind_lumped(m);
  mpy::bind_fits(m);
  mpy::bind_studies(m);
}
