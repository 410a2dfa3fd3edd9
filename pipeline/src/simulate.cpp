#include "microcomp/pipeline/simulate.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "extract/lumped_inputs.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/lumped/compressor.hpp"
#include "microcomp/lumped/performance.hpp"
#include "microcomp/lumped/units.hpp"

namespace microcomp::pipeline {

Table trace_table(const lumped::Trace& trace) {
  Table t;
  t.file_name = "trace.csv";
  t.columns.push_back(std::string(kTraceFirstColumn));
  for (const auto& name : trace.node_names) t.columns.push_back(name + "_pressure [Pa]");
  for (std::size_t v = 0; v < trace.valve_lifts.size(); ++v)
    t.columns.push_back(fmt::format("valve{}_lift [m]", v + 1));
  for (std::size_t v = 0; v < trace.valve_mass_flows.size(); ++v)
    t.columns.push_back(fmt::format("valve{}_mass_flow [kg/s]", v + 1));
  for (const auto& name : trace.node_names) t.columns.push_back(name + "_volume [m^3]");
  for (const auto& name : trace.node_names) t.columns.push_back(name + "_drive_voltage [V]");
  for (std::size_t i = 0; i < trace.time.size(); ++i) {
    std::vector<double> row{trace.time[i]};
    for (const auto& p : trace.node_pressures) row.push_back(p[i]);
    for (const auto& z : trace.valve_lifts) row.push_back(z[i]);
    for (const auto& m : trace.valve_mass_flows) row.push_back(m[i]);
    for (const auto& v : trace.node_volumes) row.push_back(v[i]);
    for (const auto& u : trace.drive_voltages) row.push_back(u[i]);
    t.rows.push_back(std::move(row));
  }
  return t;
}

namespace {

std::string stem_of(const std::string& csv_file) {
  return std::filesystem::path(csv_file).stem().string();
}

// The columns whose label ends with `suffix` (1-based, as gnuplot counts), each
// as a series titled by the label's start.
std::vector<PlotSeries> columns_ending(const Table& t, const std::string& suffix) {
  std::vector<PlotSeries> series;
  for (std::size_t c = 1; c < t.columns.size(); ++c)
    if (t.columns[c].ends_with(suffix))
      series.push_back({t.columns[c].substr(0, t.columns[c].size() - suffix.size()), 1,
                        static_cast<int>(c) + 1, "lines"});
  return series;
}

}  // namespace

std::vector<PlotSpec> trace_plots(const Table& trace, const std::string& csv_file) {
  const std::string stem = stem_of(csv_file);
  PlotSpec pressure{stem + "_pressure", csv_file,        "Node pressures over the recorded cycles",
                    "time [s]",         "pressure [Pa]", columns_ending(trace, "_pressure [Pa]")};
  PlotSpec lift{stem + "_lift", csv_file,   "Valve lifts over the recorded cycles",
                "time [s]",     "lift [m]", columns_ending(trace, "_lift [m]")};
  return {pressure, lift};
}

std::vector<PlotSpec> phase_map_plots(const Table& map, const std::string& csv_file) {
  PlotSpec plot{stem_of(csv_file),
                csv_file,
                "Two-stage zero-flow pressure ratio against stage 2's phase",
                "phase [deg]",
                "max_pressure_ratio [-]",
                {}};
  std::vector<double> ratios;
  for (const auto& row : map.rows)
    if (std::find(ratios.begin(), ratios.end(), row[0]) == ratios.end()) ratios.push_back(row[0]);
  // One curve per f2/f1: the rows of that ratio (the others undefined, 1/0).
  for (double r : ratios)
    plot.series.push_back(
        {fmt::format("f2/f1 = {:g}", r), 2, 3, "linespoints", "",
         fmt::format("2:(abs($1 - {0:.17g}) <= 1e-12 * {0:.17g} ? $3 : 1/0)", r)});
  return {plot};
}

SimulateResult run_simulate(const Device& device, const SimulateOptions& options) {
  MICROCOMP_REQUIRE(
      std::isfinite(options.back_pressure) && options.back_pressure > -device.gas.ambient_pressure,
      "--back-pressure", "must be above -ambient pressure (it is gauge)");
  MICROCOMP_REQUIRE(!options.frequency || *options.frequency > 0.0, "--frequency",
                    "must be > 0 Hz");
  MICROCOMP_REQUIRE(options.cycles >= 1 && options.cycles <= kMaxTraceCycles, "--cycles",
                    "must be in 1.." + std::to_string(kMaxTraceCycles));
  MICROCOMP_REQUIRE(
      options.samples_per_cycle >= 8 && options.samples_per_cycle <= kMaxSamplesPerCycle,
      "--samples", "must be in 8.." + std::to_string(kMaxSamplesPerCycle) + " per cycle");
  const long long rows = static_cast<long long>(options.cycles) * options.samples_per_cycle;
  MICROCOMP_REQUIRE(rows <= kMaxTraceRows, "--samples",
                    fmt::format("--cycles x --samples = {} trace rows (about {:.0f} MB of CSV); at "
                                "most {}",
                                rows, rows * 200e-6, kMaxTraceRows));

  Progress progress = Progress::for_terminal(options.quiet);
  lumped::Compressor compressor =
      derive_lumped_model(device, {.plots = false, .navier_stokes = options.navier_stokes},
                          progress)
          .compressor;
  if (options.frequency) compressor = lumped::driven_at(compressor, *options.frequency);
  lumped::TraceOptions trace_options;
  trace_options.cycles = options.cycles;
  trace_options.samples_per_cycle = options.samples_per_cycle;
  const lumped::Trace trace =
      lumped::simulate(compressor, options.back_pressure, {}, trace_options);
  const lumped::OperatingPoint& op = trace.periodic;
  if (!op.converged)
    throw SolverError("periodic steady state",
                      fmt::format("{} after {} cycles", op.message, op.cycles));

  SimulateResult result;
  result.compressor = compressor;
  result.trace = trace_table(trace);
  result.periodic = op;

  std::string s = fmt::format(
      "microcomp simulate: {} at back pressure {:.4g} kPa, stage 1 at {:.6g} Hz\n"
      "  {} after {} cycles (change {:.2e}, mass residual {:.2e}); outlet flow {:.4g} sccm "
      "({:.4e} kg/s); pressure ratio {:.5f}\n",
      device.name, options.back_pressure / 1e3, compressor.stages.front().frequency,
      op.averaging_time > 0.0 ? "quasi-periodic (running means)" : "periodic", op.cycles,
      op.cycle_change, op.mass_residual, lumped::kg_per_s_to_sccm(op.outlet_mass_flow),
      op.outlet_mass_flow, op.pressure_ratio);
  for (std::size_t j = 0; j < op.rectification_efficiency.size(); ++j)
    s += fmt::format("  chamber {}: eps_f {:.4f}, pressure {:.4g} .. {:.4g} kPa abs\n", j + 1,
                     op.rectification_efficiency[j], op.nodes[j].min_pressure / 1e3,
                     op.nodes[j].max_pressure / 1e3);
  for (std::size_t v = 0; v < op.valves.size(); ++v)
    s += fmt::format(
        "  valve {}: forward {:.4g} sccm, reverse {:.4g} sccm, lift {:.3g} .. {:.3g} um, "
        "{} impacts/cycle\n",
        v + 1, lumped::kg_per_s_to_sccm(op.valves[v].forward_mass_flow),
        lumped::kg_per_s_to_sccm(op.valves[v].reverse_mass_flow), op.valves[v].min_lift * 1e6,
        op.valves[v].max_lift * 1e6, op.valves[v].impacts);
  s += fmt::format("  CVODE: {} steps, {} RHS evaluations, {} seat events (all cycles)\n",
                   op.stats.steps, op.stats.rhs_evaluations, op.stats.root_events);
  result.summary = std::move(s);
  return result;
}

SimulateResult run_phase_map(const Device& device, const PhaseMapOptions& options) {
  MICROCOMP_REQUIRE(device.stages.size() == 2, "stages",
                    "the phase map is for two-stage devices; this one has " +
                        std::to_string(device.stages.size()));
  MICROCOMP_REQUIRE(options.stage1_frequency > 0.0, "--f1", "must be > 0 Hz");
  for (double r : options.frequency_ratios) MICROCOMP_REQUIRE(r > 0.0, "--ratios", "must be > 0");
  Progress progress = Progress::for_terminal(options.quiet);
  const lumped::Compressor compressor =
      derive_lumped_model(device, {.plots = false, .navier_stokes = options.navier_stokes},
                          progress)
          .compressor;
  progress.begin("phase map");
  const auto map = lumped::phase_frequency_map(
      compressor, options.stage1_frequency, options.frequency_ratios, options.phases,
      options.solver, {}, 0, progress.counter("frequency ratio x phase"));
  progress.end();
  SimulateResult result;
  result.trace = {"phase_map.csv",
                  {std::string(kPhaseMapFirstColumn), "phase [deg]", "max_pressure_ratio [-]",
                   "max_pressure_rise [Pa]", "pumps_forward [-]", "further_zero_flow_crossings [-]",
                   "periodic_change [-]", "mass_residual [-]", "converged [-]"},
                  {}};
  std::string s = fmt::format(
      "microcomp phase-map: {}, stage 1 at {:g} Hz (Figure 4-28)\n  {:>8} {:>10} {:>12}\n",
      device.name, options.stage1_frequency, "f2/f1", "phase", "P_out/P_in");
  for (const auto& p : map) {
    const double deg = p.phase * 180.0 / std::numbers::pi;
    // A search that did not converge is kept with what it reached, and said.
    const bool solved = p.result.converged || !p.result.pumps_forward;
    result.trace.rows.push_back({p.frequency_ratio, deg, p.result.max_pressure_ratio,
                                 p.result.max_pressure_rise, p.result.pumps_forward ? 1.0 : 0.0,
                                 double(p.result.further_crossings.size()),
                                 p.result.at_max_pressure.cycle_change,
                                 p.result.at_max_pressure.mass_residual, solved ? 1.0 : 0.0});
    s += fmt::format("  {:>8.4g} {:>10.4g} {:>12.5f}{}\n", p.frequency_ratio, deg,
                     p.result.max_pressure_ratio,
                     !solved                  ? "  (not converged)"
                     : p.result.pumps_forward ? ""
                                              : "  (does not pump)");
    if (!solved) {
      result.complete = false;
      result.warnings.push_back(fmt::format(
          "phase map point f2/f1 = {:g}, phase {:g} deg did not converge after {} periodic "
          "solves: {}",
          p.frequency_ratio, deg, p.result.evaluations, p.result.message));
    }
    if (!p.result.further_crossings.empty())
      result.warnings.push_back(fmt::format(
          "f2/f1 = {:g}, phase {:g} deg: the flow changes sign again at {} Pa back pressure; "
          "the ratio in the map is the first zero-flow crossing",
          p.frequency_ratio, deg, fmt::join(p.result.further_crossings, ", ")));
  }
  result.summary = std::move(s);
  return result;
}

}  // namespace microcomp::pipeline
