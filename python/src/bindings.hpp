// The pieces of the microcomp Python module, one file per part of the program:
// devices, the extraction stages, the lumped compressor, the fits and the
// studies. Every long solve goes through solve(): the GIL released and Ctrl-C
// honoured at the solvers' natural steps.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <utility>

#include "microcomp/core/interrupt.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/results.hpp"

namespace microcomp::python {

namespace py = pybind11;

void bind_devices(py::module_& m);
void bind_stages(py::module_& m);
void bind_lumped(py::module_& m);
void bind_fits(py::module_& m);
void bind_studies(py::module_& m);

/// While a solve runs, SIGINT (Ctrl-C) asks it to stop at its next step instead
/// of running the interpreter's handler, which could only act once the solve
/// returned: the handler sets the request (an atomic store, safe in a signal
/// handler) and the interpreter's own handler is put back afterwards. Solves
/// from several Python threads share one installation.
class InterruptibleSolve {
 public:
  InterruptibleSolve();
  ~InterruptibleSolve();
  InterruptibleSolve(const InterruptibleSolve&) = delete;
  InterruptibleSolve& operator=(const InterruptibleSolve&) = delete;
};

/// Runs a long solve with the GIL released and Ctrl-C honoured: the solve then
/// throws microcomp::Interrupted, raised as KeyboardInterrupt naming where it was.
template <class Solve>
auto solve(Solve&& work) {
  InterruptibleSolve interruptible;
  py::gil_scoped_release release;
  return std::forward<Solve>(work)();
}

/// The stages extract runs, as extract --skip chooses them (plots never: the
/// module returns numbers; write them with the program).
pipeline::ExtractOptions extract_options(bool navier_stokes, bool fluid_structure, bool lumped);

/// A table's "name [unit]" columns as {name: NumPy array} and {name: SI unit}.
std::pair<py::dict, py::dict> columns_of(const pipeline::Table& table);

/// NumPy array copy of a vector of doubles.
py::array_t<double> array_of(const std::vector<double>& values);

}  // namespace microcomp::python
