// `microcomp fit KIND DATA.csv [--device DEVICE] [-o DIR]`: the fits of
// microcomp::fit on a measured (or simulated) CSV curve, with the geometry and
// gas taken from a device file (default: the built-in le-single-stage).
//
// CSV columns (header "name [unit]", any unit of the right dimension; flows may
// be a mass flow (sccm, kg/s) or a volume flow (m^3/s, mL/min), converted with
// the device gas density rho, i.e. Q = m / rho):
//   loss-factors  flow, pressure_drop [, gap_height]   (no gap_height: the
//                 valve's initial_gap; several heights give the Table 3-7 table)
//   ring-down     time, displacement                   (m_eff from the valve's
//                 lumped stiffness when the device gives it)
//   leak          back_pressure, leak_flow             (--offset fits M_0 too)
//   valve-curve   pressure, flow                       (fixed plate h with xi1 = 1,
//                 flexible plate xi with the device k_v, two-regime curve)
//   performance   back_pressure, flow [, flow_sigma]  (lumped calibration: the
//                 lumped compressor of the device, lumped::performance_curve,
//                 fitted by the black-box fit with central differences; the
//                 free parameters are --free, default "beta,C_f": beta = the
//                 valves' reverse-leak coefficient (Eq. 5-1), C_f = their flow
//                 coefficient (Eq. 4-12), k_v and m_eff = their plate stiffness
//                 and effective mass (Eq. 4-18), "stroke" = a factor on every stage's
//                 stroke volume. The device values are the first guess, and
//                 the model flows with them are reported as cross-checks.)
//   mount         frequency [, frequency_sigma]       (the diaphragm's in-air first
//                 resonance: the rotational stiffness k_theta of an elastic edge,
//                 M_r = k_theta w', whose plate-FE f1 equals it; for
//                 diaphragm.edge: elastic)
// Optional 1-sigma columns "<column>_sigma" (pressure_drop_sigma, leak_flow_sigma,
// flow_sigma; for every row or none) weight the fit by 1/sigma^2 and make the
// reported sigma come from them; without them the covariance is scaled by
// s^2 = SSR/(N - p), which assumes the same noise on every point.
// The valve is the device's first (or --valve NAME). Results: DIR/fit.json (every
// fit: converged, termination, iterations, N, residual RMS, parameters and
// derived values with sigma and SI unit, correlation matrix) and
// DIR/fit_curve.csv (the data beside each fitted model), written to a
// temporary folder and moved into place when complete.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "microcomp/fit/fit_result.hpp"
#include "microcomp/lumped/compressor.hpp"
#include "microcomp/pipeline/csv.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/results.hpp"

namespace microcomp::pipeline {

struct FitCommandArgs {
  std::string kind;           // loss-factors | ring-down | leak | valve-curve | performance | mount
  std::string data;           // CSV path
  std::string device;         // device file; empty = built-in default
  std::string valve;          // valve name; empty = the device's first valve
  std::string output;         // results folder; empty = results/fit-<kind>
  bool force = false;         // replace a non-empty folder that is not a microcomp result
  std::string loss = "none";  // none | huber | cauchy
  bool offset = false;        // leak: also fit the offset M_0
  std::string free = "beta,C_f";  // performance: comma-separated of beta, C_f, k_v, m_eff, stroke
  /// performance: a second device predicted with the calibrated values (a
  /// prediction, not a fit): its max pressure rise and zero-back-pressure flow
  /// are reported beside its measured values as cross-checks.
  std::string predict_device;
};

/// One fitted model of a command.
struct NamedFit {
  std::string model;  // e.g. "fixed_plate (Eq. 3-21)", "loss_factors h=30 um"
  fit::FitResult result;
  /// Values computed without the fit, reported beside it (sigma 0), e.g. the
  /// log decrement of a ring-down (Eq. 3-34/3-35).
  std::vector<fit::Estimate> cross_checks;
  /// Cross-checks that could not be computed, and why (the fit itself stands).
  std::vector<std::string> notes{};
  /// False when the fitted model does not reproduce its data (a calibration whose
  /// best parameters still leave more than a quarter of the data's sum of squares
  /// unexplained); `reproduction` says how far it is.
  bool reproduces_data = true;
  std::string reproduction{};
};

/// What became of a fit, worst first: "not_converged", "does_not_reproduce_data",
/// "at_bound" (converged, some parameter on a bound: the best the bounds allow,
/// its sigma only indicative), "converged".
std::string fit_status(const NamedFit& fit);

struct FitCommandOutput {
  std::vector<NamedFit> fits;
  Table curve;                  // fit_curve.csv: data and each fitted model, SI units
  nlohmann::ordered_json json;  // fit.json
  bool all_converged = false;
  /// performance: the lumped model the calibration started from (as extract builds it).
  std::optional<lumped::Compressor> lumped_model;
};

/// The lumped model `fit performance` calibrates, before any parameter is
/// freed: the one extract builds (the same stages and adapter).
lumped::Compressor fit_performance_base_model(const Device& device);

/// Runs the fits of args.kind on args.data (reads files, writes nothing).
/// Throws InputError naming the file and row (or header) for bad data: a
/// missing column, a unit of the wrong dimension, a non-number, NaN or Inf.
FitCommandOutput run_fit(const FitCommandArgs& args);
/// The same on a table already read and a device already loaded (args.data and
/// args.device are not opened): the Python module's arrays, as CSV text with
/// their "name [unit]" headers, and its Device.
FitCommandOutput run_fit(const FitCommandArgs& args, const CsvTable& data, const Device& device);

/// The printed table: one line per value, "name  value  sigma  unit".
std::string format_fit_table(const FitCommandOutput& output);

/// run_fit, then prints the table to `out` and writes DIR/fit.json and
/// DIR/fit_curve.csv; a fit at a bound or one that does not reproduce its data is
/// also warned about on `warnings` (stderr). Returns 0 if every fit converged (at a
/// bound included), 3 (the solver-failure exit code) if one did not, 5 if one
/// converged but does not reproduce its data; the results are written in every
/// case, each fit with its "status".
int run_fit_command(const FitCommandArgs& args, std::ostream& out, std::ostream& warnings);

/// Exit code of a fit whose model converged but cannot reproduce its data.
inline constexpr int kExitFitDoesNotReproduceData = 5;

}  // namespace microcomp::pipeline
