// Design studies: a sweep of a study file into its results folder, and the
// design search, as `microcomp sweep` and `microcomp design` run them.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <thread>

#include "bindings.hpp"
#include "microcomp/pipeline/csv.hpp"
#include "microcomp/pipeline/design.hpp"
#include "microcomp/pipeline/study.hpp"
#include "microcomp/pipeline/sweep.hpp"

namespace microcomp::python {
namespace {

namespace mp = microcomp::pipeline;

int threads_or_all(int threads) {
  return threads > 0 ? threads : std::max(1, int(std::thread::hardware_concurrency()));
}

/// study.csv as {column: NumPy array} where every cell is a number, else {column: [text]}.
py::dict study_table(const std::filesystem::path& csv) {
  const mp::CsvTable t = mp::CsvTable::load(csv.string());
  py::dict columns;
  for (const std::string& label : t.header()) {
    const std::string name = mp::split_label(label).first;
    std::vector<double> numbers;
    py::list texts;
    bool numeric = true;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      texts.append(t.text(r, name));
      if (!numeric) continue;
      try {
        numbers.push_back(t.number(r, name));
      } catch (const InputError&) {
        numeric = false;
      }
    }
    columns[py::str(name)] = numeric ? py::object(array_of(numbers)) : py::object(texts);
  }
  return columns;
}

struct SweepResult {
  mp::SweepSummary summary;
  py::dict table;  // study.csv
};

}  // namespace

void bind_studies(py::module_& m) {
  py::class_<mp::SampleSummary>(m, "SampleSummary", "One output over a sampled study's points.")
      .def_readonly("name", &mp::SampleSummary::name)
      .def_readonly("unit", &mp::SampleSummary::unit, "SI")
      .def_readonly("count", &mp::SampleSummary::count, "points with a value")
      .def_readonly("mean", &mp::SampleSummary::mean)
      .def_readonly("sigma", &mp::SampleSummary::sigma, "sample standard deviation (n - 1)")
      .def_readonly("p5", &mp::SampleSummary::p5, "5 % percentile (NumPy's default method)")
      .def_readonly("p50", &mp::SampleSummary::p50)
      .def_readonly("p95", &mp::SampleSummary::p95)
      .def_readonly("min", &mp::SampleSummary::min)
      .def_readonly("max", &mp::SampleSummary::max);
  py::class_<SweepResult>(m, "SweepResult", "A study's points as stored in its folder.")
      .def_property_readonly("points", [](const SweepResult& r) { return r.summary.points; })
      .def_property_readonly(
          "run", [](const SweepResult& r) { return r.summary.run; },
          "points run by this call (a resumed study skips the done ones)")
      .def_property_readonly("ok", [](const SweepResult& r) { return r.summary.ok; })
      .def_property_readonly("failed", [](const SweepResult& r) { return r.summary.failed; })
      .def_property_readonly("database", [](const SweepResult& r) { return r.summary.database; })
      .def_property_readonly(
          "uncertainty", [](const SweepResult& r) { return r.summary.uncertainty; },
          "SampleSummary per output (sampled studies; empty for a grid)")
      .def_readonly("table", &SweepResult::table,
                    "study.csv: {column: NumPy array} (text columns as lists)");
  m.def(
      "sweep",
      [](const std::filesystem::path& study_file, const std::filesystem::path& output,
         int threads) {
        const mp::Study study = mp::read_study(study_file);
        mp::SweepOptions o;
        o.output = output;
        o.threads = threads_or_all(threads);
        SweepResult r;
        r.summary = solve([&] { return mp::run_sweep(study, o); });
        r.table = study_table(r.summary.table);
        return r;
      },
      py::arg("study"), py::arg("output"), py::arg("threads") = 0,
      "Runs a study file (docs/studies.md) as `microcomp sweep STUDY -o OUTPUT`: every\n"
      "point not yet stored in OUTPUT/study.sqlite, then OUTPUT/study.csv. Returns a\n"
      "SweepResult with study.csv as arrays and, for sampled studies, the summaries.");

  py::class_<mp::DesignEvaluation>(m, "DesignEvaluation", "One candidate of a design search.")
      .def_readonly("stages", &mp::DesignEvaluation::stages)
      .def_readonly("inputs", &mp::DesignEvaluation::inputs, "SI, in the design space's order")
      .def_readonly("ok", &mp::DesignEvaluation::ok)
      .def_readonly("error", &mp::DesignEvaluation::error)
      .def_readonly("pressure_ratio", &mp::DesignEvaluation::pressure_ratio, "-")
      .def_readonly("mass_flow", &mp::DesignEvaluation::mass_flow, "kg/s (flow target)")
      .def_readonly("margin", &mp::DesignEvaluation::margin,
                    "achieved / required - 1 (>= 0 meets the target)");
  py::class_<mp::DesignResult>(m, "DesignResult", "What a design search found.")
      .def_readonly("feasible", &mp::DesignResult::feasible)
      .def_readonly("best", &mp::DesignResult::best, "DesignEvaluation")
      .def_readonly("best_device", &mp::DesignResult::best_device, "its device file text")
      .def_readonly("evaluations", &mp::DesignResult::evaluations)
      .def_readonly("active_limit", &mp::DesignResult::active_limit)
      .def_readonly("what_it_would_take", &mp::DesignResult::what_it_would_take);
  m.def(
      "design",
      [](const std::filesystem::path& target, int threads) {
        const mp::Design design = mp::read_design(target);
        mp::DesignOptions o;
        o.threads = threads_or_all(threads);
        return solve([&] { return mp::run_design(design, o); });
      },
      py::arg("target"), py::arg("threads") = 0,
      "The design search of a target file (docs/design.md), as `microcomp design`,\n"
      "without writing files. Returns a DesignResult.");
}

}  // namespace microcomp::python
