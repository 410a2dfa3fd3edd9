// The fits of `microcomp fit`, on NumPy arrays: each value with its sigma and
// the covariance of the fitted parameters.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "microcomp/fit/fit_result.hpp"
#include "microcomp/pipeline/csv.hpp"
#include "microcomp/pipeline/fit_command.hpp"

namespace microcomp::python {
namespace {

namespace mp = microcomp::pipeline;

/// {"name [unit]": array} as the CSV text the program reads: the same column
/// names, unit conversions and row checks as `microcomp fit` (17 digits: exact).
std::string csv_text_of(const py::dict& data) {
  std::vector<std::string> header;
  std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>> columns;
  for (const auto& [key, values] : data) {
    header.push_back(py::str(key));
    columns.push_back(
        py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values));
    if (!columns.back() || columns.back().ndim() != 1)
      throw InputError(header.back(), "must be a one-dimensional array of numbers", "data");
    if (columns.back().size() != columns.front().size())
      throw InputError(header.back(),
                       fmt::format("has {} values, '{}' has {}", columns.back().size(),
                                   header.front(), columns.front().size()),
                       "data");
  }
  if (header.empty()) throw InputError("data", "has no columns", "data");
  std::string text;
  for (std::size_t c = 0; c < header.size(); ++c) text += (c ? "," : "") + mp::csv_field(header[c]);
  text += "\n";
  for (py::ssize_t r = 0; r < columns.front().size(); ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c)
      text += fmt::format("{}{:.17g}", c ? "," : "", columns[c].at(r));
    text += "\n";
  }
  return text;
}

/// C_ij = rho_ij sigma_i sigma_j of the fitted parameters.
py::array_t<double> covariance_of(const fit::FitResult& f) {
  const auto n = static_cast<py::ssize_t>(f.parameters.size());
  py::array_t<double> c({n, n});
  auto v = c.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t j = 0; j < n; ++j) {
      const bool known = f.covariance_ok && static_cast<py::ssize_t>(f.correlation.size()) == n;
      v(i, j) = known ? f.correlation[i][j] * f.parameters[i].sigma * f.parameters[j].sigma
                      : std::numeric_limits<double>::quiet_NaN();
    }
  return c;
}

struct FitReport {
  std::vector<mp::NamedFit> fits;
  py::dict curve;  // fit_curve.csv's columns: the data beside each fitted model
  py::dict units;
  bool all_converged = false;
};

}  // namespace

void bind_fits(py::module_& m) {
  py::class_<fit::Estimate>(m, "Estimate", "A named value with its one-sigma uncertainty.")
      .def_readonly("name", &fit::Estimate::name)
      .def_readonly("unit", &fit::Estimate::unit, "SI unit, '-' for dimensionless")
      .def_readonly("value", &fit::Estimate::value, "in `unit`")
      .def_readonly("sigma", &fit::Estimate::sigma, "one standard deviation")
      .def("__repr__", [](const fit::Estimate& e) {
        return "<Estimate " + e.name + " = " + py::repr(py::float_(e.value)).cast<std::string>() +
               " +- " + py::repr(py::float_(e.sigma)).cast<std::string>() + " " + e.unit + ">";
      });
  py::class_<mp::NamedFit>(m, "Fit", "One fitted model (fit.json's entry).")
      .def_readonly("model", &mp::NamedFit::model, "e.g. 'loss_factors h=30 um'")
      .def_property_readonly("status", &mp::fit_status,
                             "converged, at_bound, does_not_reproduce_data or not_converged")
      .def_property_readonly("converged", [](const mp::NamedFit& f) { return f.result.converged; })
      .def_property_readonly("message", [](const mp::NamedFit& f) { return f.result.message; })
      .def_property_readonly(
          "parameters", [](const mp::NamedFit& f) { return f.result.parameters; },
          "Estimate list: the fitted parameters, in the covariance's order")
      .def_property_readonly(
          "derived", [](const mp::NamedFit& f) { return f.result.derived; },
          "Estimate list: values computed from the parameters, sigma propagated")
      .def_readonly("cross_checks", &mp::NamedFit::cross_checks,
                    "Estimate list: values computed without the fit")
      .def_property_readonly(
          "covariance", [](const mp::NamedFit& f) { return covariance_of(f.result); },
          "NumPy (p, p) covariance of the parameters, SI units (NaN if not identifiable)")
      .def_property_readonly(
          "points", [](const mp::NamedFit& f) { return f.result.points; }, "residuals N")
      .def_property_readonly(
          "residual_rms", [](const mp::NamedFit& f) { return f.result.residual_rms; },
          "sqrt(SSR/N) in the data's SI unit");
  py::class_<FitReport>(m, "FitReport", "The fits of one kind on one data set.")
      .def_readonly("fits", &FitReport::fits, "Fit list")
      .def_readonly("curve", &FitReport::curve, "{column: NumPy array}: data beside each model")
      .def_readonly("units", &FitReport::units, "{column: SI unit}")
      .def_readonly("all_converged", &FitReport::all_converged);
  m.def(
      "fit",
      [](const std::string& kind, const py::dict& data, const mp::Device* device,
         const std::string& valve, const std::string& loss, bool offset, const std::string& free) {
        mp::FitCommandArgs args;
        args.kind = kind;
        args.valve = valve;
        args.loss = loss;
        args.offset = offset;
        args.free = free;
        const mp::CsvTable table = mp::CsvTable::parse(csv_text_of(data), "data");
        const mp::Device dev = device ? *device : mp::default_device();
        const mp::FitCommandOutput out = solve([&] { return mp::run_fit(args, table, dev); });
        FitReport r;
        r.fits = out.fits;
        std::tie(r.curve, r.units) = columns_of(out.curve);
        r.all_converged = out.all_converged;
        return r;
      },
      py::arg("kind"), py::arg("data"), py::arg("device") = nullptr, py::arg("valve") = "",
      py::arg("loss") = "none", py::arg("offset") = false, py::arg("free") = "beta,C_f",
      "The fits of `microcomp fit KIND`, on arrays.\n\n"
      "kind: loss-factors, ring-down, leak, valve-curve, performance or mount.\n"
      "data: {'name [unit]': array}, the columns the CSV of that kind has, any unit of\n"
      "the right dimension (e.g. {'time [s]': t, 'displacement [um]': x} for ring-down;\n"
      "{'flow [sccm]': q, 'pressure_drop [kPa]': dp} for loss-factors; optional\n"
      "'<column>_sigma' weights). device: geometry and gas (None: the built-in).\n"
      "valve: its name (empty: the first). loss: none, huber or cauchy. offset: leak fits\n"
      "M_0 too. free: performance's free parameters. Returns a FitReport; each Fit has\n"
      "parameters (value, sigma) and their covariance.");
}

}  // namespace microcomp::python
