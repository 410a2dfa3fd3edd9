#include "microcomp/pipeline/fit_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <regex>
#include <sstream>

#include "extract/lumped_inputs.hpp"
#include "extract/model_inputs.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fit/leak.hpp"
#include "microcomp/fit/least_squares.hpp"
#include "microcomp/fit/loss_factors.hpp"
#include "microcomp/fit/ring_down.hpp"
#include "microcomp/fit/valve_curve.hpp"
#include "microcomp/lumped/performance.hpp"
#include "microcomp/pipeline/csv.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/output.hpp"
#include "microcomp/pipeline/plot.hpp"
#include "microcomp/pipeline/suggest.hpp"
#include "microcomp/pipeline/units.hpp"

namespace microcomp::pipeline {
namespace {

// ---- reading the CSV ----------------------------------------------------

void require_column(const CsvTable& t, const std::string& name, const std::string& kind) {
  if (!t.has_column(name))
    throw InputError(name, "missing column (the '" + kind + "' fit needs it)",
                     t.name() + ":header");
}

void require_rows(const CsvTable& t) {
  if (t.rows() == 0) throw InputError("", "no data rows", t.name());
}

/// The cell in SI, checked finite; errors name file:row.
double finite_cell(const CsvTable& t, std::size_t row, const std::string& column,
                   const Dimension& d) {
  const double v = t.number_as(row, column, d);
  if (!std::isfinite(v))
    throw InputError(column, "must be a finite number, got '" + t.text(row, column) + "'",
                     t.where(row));
  return v;
}

/// A flow cell as a volume flow (m^3/s): the column may hold a volume flow or a
/// mass flow (sccm, kg/s), the latter converted with the gas density, Q = m / rho.
double volume_flow_cell(const CsvTable& t, std::size_t row, const std::string& column,
                        double density) {
  try {
    return finite_cell(t, row, column, Dimension::volume() / Dimension::time());
  } catch (const InputError& e) {
    if (e.location() != t.name() + ":header") throw;
  }
  try {
    return finite_cell(t, row, column, Dimension::mass_flow()) / density;
  } catch (const InputError& e) {
    if (e.location() != t.name() + ":header") throw;
  }
  throw InputError(column,
                   "column unit is neither a volume flow (m^3/s, mL/min) nor a mass flow "
                   "(sccm, kg/s)",
                   t.name() + ":header");
}

/// A given 1-sigma must be positive: 0 or less is a typo, not "no uncertainty".
double checked_sigma(const CsvTable& t, std::size_t row, const std::string& name, double sigma) {
  if (!(sigma > 0.0))
    throw InputError(name, "a 1-sigma uncertainty must be > 0, got '" + t.text(row, name) + "'",
                     t.where(row));
  return sigma;
}

/// The optional 1-sigma column "<column>_sigma" (same dimension), 0 if absent.
double sigma_cell(const CsvTable& t, std::size_t row, const std::string& column,
                  const Dimension& d) {
  const std::string name = column + "_sigma";
  return t.has_column(name) ? checked_sigma(t, row, name, finite_cell(t, row, name, d)) : 0.0;
}

double flow_sigma_cell(const CsvTable& t, std::size_t row, const std::string& column,
                       double density) {
  const std::string name = column + "_sigma";
  return t.has_column(name) ? checked_sigma(t, row, name, volume_flow_cell(t, row, name, density))
                            : 0.0;
}

/// The columns each fit kind reads (each may have a "_sigma" partner where the
/// kind weights by it); any other column is an error, with the nearest name.
void check_known_columns(const CsvTable& t, const std::string& kind) {
  static const std::map<std::string, std::vector<std::string>> known = {
      {"loss-factors", {"flow", "pressure_drop", "gap_height", "pressure_drop_sigma"}},
      {"ring-down", {"time", "displacement"}},
      {"leak", {"back_pressure", "leak_flow", "leak_flow_sigma"}},
      {"valve-curve", {"pressure", "flow", "flow_sigma"}},
      {"performance", {"back_pressure", "flow", "flow_sigma"}},
      {"mount", {"frequency", "frequency_sigma"}},
  };
  const auto it = known.find(kind);
  if (it == known.end()) return;  // the kind itself is refused by run_fit
  const std::vector<std::string>& names = it->second;
  // The suggestion: the nearest of the names the file lacks (a misspelt column
  // is usually one the fit needs and does not find).
  std::vector<std::string> absent;
  for (const std::string& n : names)
    if (!t.has_column(n)) absent.push_back(n);
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  for (const std::string& column : t.header()) {
    if (std::find(names.begin(), names.end(), column) != names.end()) continue;
    std::string hint;
    if (const auto nearest = nearest_name(column, absent, column.size() + absent.size()))
      hint = " (did you mean '" + *nearest + "'?)";
    throw InputError(column,
                     "unknown column for a '" + kind + "' fit" + hint + "; it reads " + list,
                     t.name() + ":header");
  }
}

/// A fit's InputError on "points[i]..." or "record.*[i]" re-located at the CSV
/// row rows[i]; others at the file.
InputError located_in(const InputError& e, const CsvTable& t,
                      const std::vector<std::size_t>& rows) {
  static const std::regex index_re(R"(\[(\d+)\])");
  std::smatch m;
  const std::string field = e.field();
  if (std::regex_search(field, m, index_re)) {
    const std::size_t i = std::stoul(m[1].str());
    if (i < rows.size()) return e.located(t.where(rows[i]));
  }
  return e.located(t.name());
}

std::vector<std::size_t> identity_rows(std::size_t n) {
  std::vector<std::size_t> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = i;
  return r;
}

fit::FitOptions fit_options(const std::string& loss) {
  fit::FitOptions o;
  if (loss == "none") {
    o.loss = fit::RobustLoss::none;
  } else if (loss == "huber") {
    o.loss = fit::RobustLoss::huber;
    o.loss_scale = 1.345;
  } else if (loss == "cauchy") {
    o.loss = fit::RobustLoss::cauchy;
    o.loss_scale = 2.385;
  } else {
    throw InputError("--loss", "must be none, huber or cauchy, got '" + loss + "'", "command line");
  }
  return o;
}

// ---- the device ---------------------------------------------------------

const Valve& valve_of(const Device& device, const std::string& name) {
  if (device.valves.empty()) throw InputError("valves", "the device has no valve", device.source);
  if (name.empty()) return device.valves.front();
  const Valve* v = device.find_valve(name);
  if (!v)
    throw InputError("--valve", "no valve named '" + name + "' in " + device.name, "command line");
  return *v;
}

physics::RadialGapGeometry geometry_of(const Valve& v) {
  return {v.seat_hole_radius, v.plate_radius};
}

// ---- output -------------------------------------------------------------

nlohmann::ordered_json estimates_json(const std::vector<fit::Estimate>& es) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& e : es) j[e.name] = {{"value", e.value}, {"sigma", e.sigma}, {"unit", e.unit}};
  return j;
}

nlohmann::ordered_json fit_json(const NamedFit& nf) {
  const auto& r = nf.result;
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  for (const auto& p : r.parameters) names.push_back(p.name);
  nlohmann::ordered_json j = {
      {"model", nf.model},
      {"status", fit_status(nf)},
      {"converged", r.converged},
      {"termination", r.termination},
      {"message", r.message},
      {"iterations", r.iterations},
      {"points", r.points},
      {"weighted", r.weighted},
      {"residual_rms", r.residual_rms},
      {"residual_sigma", r.residual_sigma},
      {"residual_unit", r.residual_unit},
      {"covariance_ok", r.covariance_ok},
      {"at_bound", r.at_bound},
      {"sigma_note", r.weighted ? "from the data sigmas"
                                : "covariance scaled by s^2 = SSR/(N-p) (data sigmas unknown)"},
      {"parameters", estimates_json(r.parameters)},
      {"derived", estimates_json(r.derived)},
      {"correlation", {{"names", names}, {"matrix", r.correlation}}},
  };
  if (!nf.cross_checks.empty()) j["cross_checks"] = estimates_json(nf.cross_checks);
  if (!nf.notes.empty()) j["notes"] = nf.notes;
  if (!nf.reproduction.empty()) j["reproduction"] = nf.reproduction;
  return j;
}

// A unit a reader knows, for the printed table (the JSON stays SI): a fixed one
// per SI unit, so the rows of one table read alike (the plots choose theirs from
// the data, display_unit in plot.hpp).
DisplayUnit table_unit(const std::string& si) {
  static const std::map<std::string, DisplayUnit> m = {
      {"m", {"um", 1e6}},
      {"Pa", {"kPa", 1e-3}},
      {"Hz", {"kHz", 1e-3}},
      {"kg", {"ug", 1e9}},
      {"kg/s", {"sccm", 1.0 / kSccmInKgPerSecond}},
      {"kg/(s Pa)", {"sccm/kPa", 1e3 / kSccmInKgPerSecond}},
      {"m^3/s", {"mL/min", 6e7}},
  };
  const auto it = m.find(si);
  return it == m.end() ? DisplayUnit{si, 1.0} : it->second;
}

std::string line(const fit::Estimate& e, const char* tag) {
  const DisplayUnit d = table_unit(e.unit);
  return fmt::format("  {:<10} {:<8} {:>13.6g} +- {:<11.4g} {:<10} = {:>11.5g} +- {:<10.3g} {}\n",
                     e.name, tag, e.value, e.sigma, e.unit, e.value * d.factor, e.sigma * d.factor,
                     d.unit);
}

// ---- the fits -----------------------------------------------------------

FitCommandOutput fit_loss_factors_csv(const CsvTable& t, const Device& device, const Valve& valve,
                                      const fit::FitOptions& options) {
  require_column(t, "flow", "loss-factors");
  require_column(t, "pressure_drop", "loss-factors");
  require_rows(t);
  const bool has_gap = t.has_column("gap_height");
  const physics::Gas& gas = device.gas;
  // Group the rows by gap height, in order of first appearance.
  std::vector<double> heights;
  std::vector<std::vector<fit::PressureFlowPoint>> groups;
  std::vector<std::vector<std::size_t>> group_rows;
  for (std::size_t row = 0; row < t.rows(); ++row) {
    const double h =
        has_gap ? finite_cell(t, row, "gap_height", Dimension::length()) : valve.initial_gap;
    fit::PressureFlowPoint p{volume_flow_cell(t, row, "flow", gas.density),
                             finite_cell(t, row, "pressure_drop", Dimension::pressure()),
                             sigma_cell(t, row, "pressure_drop", Dimension::pressure())};
    std::size_t k = 0;
    while (k < heights.size() && heights[k] != h) ++k;
    if (k == heights.size()) {
      heights.push_back(h);
      groups.emplace_back();
      group_rows.emplace_back();
    }
    groups[k].push_back(p);
    group_rows[k].push_back(row);
  }
  FitCommandOutput out;
  out.curve.file_name = "fit_curve.csv";
  out.curve.columns = {"gap_height [m]", "volume_flow [m^3/s]", "pressure_drop [Pa]",
                       "model_pressure_drop [Pa]"};
  for (std::size_t k = 0; k < heights.size(); ++k) {
    fit::LossFactorFit f;
    try {
      f = fit::fit_loss_factors(groups[k], geometry_of(valve), gas, heights[k], options);
    } catch (const InputError& e) {
      throw located_in(e, t, group_rows[k]);
    }
    out.fits.push_back(
        {fmt::format("loss_factors (Eq. 3-22 to 3-24) at h = {:.6g} um", heights[k] * 1e6),
         f.fit,
         {}});
    for (const auto& p : groups[k])
      out.curve.rows.push_back(
          {heights[k], p.volume_flow, p.pressure_drop,
           physics::loss_factor_pressure_drop(geometry_of(valve), gas, heights[k], f.xi1.value,
                                              f.xi2.value, p.volume_flow)});
  }
  return out;
}

FitCommandOutput fit_ring_down_csv(const CsvTable& t, const Valve& valve,
                                   const fit::FitOptions& options) {
  require_column(t, "time", "ring-down");
  require_column(t, "displacement", "ring-down");
  require_rows(t);
  fit::RingDownRecord rec;
  for (std::size_t row = 0; row < t.rows(); ++row) {
    rec.time.push_back(finite_cell(t, row, "time", Dimension::time()));
    rec.displacement.push_back(finite_cell(t, row, "displacement", Dimension::length()));
  }
  fit::RingDownOptions o;
  o.fit = options;
  o.stiffness = valve.lumped.stiffness;
  fit::RingDownFit f;
  try {
    f = fit::fit_ring_down(rec, o);
  } catch (const InputError& e) {
    throw located_in(e, t, identity_rows(t.rows()));
  }
  FitCommandOutput out;
  NamedFit nf{"ring_down x(t) = A exp(-zeta omega t) cos(omega_d t + phi) + x_inf (Eq. 3-33, 3-36)",
              f.fit,
              {}};
  if (f.log_decrement.ok) {
    nf.cross_checks = {{"delta", "-", f.log_decrement.delta, 0.0},
                       {"zeta_logdec", "-", f.log_decrement.damping_ratio, 0.0},
                       {"f_d_peaks", "Hz", f.log_decrement.damped_frequency, 0.0},
                       {"f_logdec", "Hz", f.log_decrement.natural_frequency, 0.0}};
  }
  out.fits.push_back(nf);
  out.curve.file_name = "fit_curve.csv";
  out.curve.columns = {"time [s]", "displacement [m]", "model_displacement [m]"};
  const double t0 = rec.time.front();
  for (std::size_t i = 0; i < rec.time.size(); ++i)
    out.curve.rows.push_back(
        {rec.time[i], rec.displacement[i],
         fit::damped_sinusoid(rec.time[i] - t0, f.amplitude.value, f.damping_ratio.value,
                              f.natural_frequency.value, f.phase.value, f.offset.value)});
  return out;
}

FitCommandOutput fit_leak_csv(const CsvTable& t, const fit::FitOptions& options, bool offset) {
  require_column(t, "back_pressure", "leak");
  require_column(t, "leak_flow", "leak");
  require_rows(t);
  std::vector<fit::LeakPoint> pts;
  for (std::size_t row = 0; row < t.rows(); ++row)
    pts.push_back({finite_cell(t, row, "back_pressure", Dimension::pressure()),
                   finite_cell(t, row, "leak_flow", Dimension::mass_flow()),
                   sigma_cell(t, row, "leak_flow", Dimension::mass_flow())});
  fit::LeakOptions o;
  o.fit = options;
  o.offset = offset;
  fit::LeakFit f;
  try {
    f = fit::fit_leak(pts, o);
  } catch (const InputError& e) {
    throw located_in(e, t, identity_rows(t.rows()));
  }
  FitCommandOutput out;
  out.fits.push_back(
      {offset ? "leak M = beta dP + M_0 (Eq. 3-28)" : "leak M = beta dP (Eq. 3-28)", f.fit, {}});
  out.curve.file_name = "fit_curve.csv";
  out.curve.columns = {"back_pressure [Pa]", "leak_flow [kg/s]", "model_leak_flow [kg/s]"};
  for (const auto& p : pts)
    out.curve.rows.push_back(
        {p.back_pressure, p.mass_flow, f.beta.value * p.back_pressure + f.offset.value});
  return out;
}

/// First axisymmetric resonance of the device's diaphragm on an elastic edge of
/// rotational stiffness k (N m/(rad m)); k = 0 and infinity bound it (pinned
/// with u = 0, clamped).
double mounted_resonance(const Device& device, double k) {
  fem::Laminate lam = laminate_of(device);
  lam.edge = fem::EdgeCondition::elastic;
  lam.edge_rotational_stiffness = k;
  fem::ModalOptions mo;
  mo.count = 1;
  return fem::AxisymmetricPlate(lam).solve_modes(mo).frequency.front();
}

/// The diaphragm mount: the rotational stiffness of an elastic edge whose first
/// resonance is the measured in-air one. f1(k) rises monotonically from the
/// pinned to the clamped disc, so the (weighted) mean measured frequency fixes k
/// by bisection in log k; sigma_k = sigma_f / (df1/dk) at the root.
FitCommandOutput fit_mount_csv(const CsvTable& t, const Device& device) {
  require_column(t, "frequency", "mount");
  require_rows(t);
  double sum_w = 0.0, sum_wf = 0.0;
  bool weighted = true;
  for (std::size_t row = 0; row < t.rows(); ++row) {
    const double f = finite_cell(t, row, "frequency", Dimension::frequency());
    const double sigma = sigma_cell(t, row, "frequency", Dimension::frequency());
    weighted = weighted && sigma > 0.0;
    const double w = sigma > 0.0 ? 1.0 / (sigma * sigma) : 1.0;
    sum_w += w;
    sum_wf += w * f;
  }
  const double measured = sum_wf / sum_w;
  const double sigma_f = weighted ? 1.0 / std::sqrt(sum_w) : 0.0;
  double lo = 1e-6, hi = 1e9;  // N m/(rad m): far below and above the disc's D/Ro
  const double f_lo = mounted_resonance(device, lo), f_hi = mounted_resonance(device, hi);
  if (!(measured > f_lo && measured < f_hi))
    throw InputError(
        "frequency",
        fmt::format("{:.1f} Hz is outside what a rotational mount gives this diaphragm ({:.1f} Hz "
                    "pinned .. {:.1f} Hz clamped)",
                    measured, f_lo, f_hi),
        t.where(0));
  int iterations = 0;
  for (; iterations < 200 && hi / lo > 1.0 + 1e-9; ++iterations) {
    const double mid = std::sqrt(lo * hi);
    (mounted_resonance(device, mid) < measured ? lo : hi) = mid;
  }
  const double k = std::sqrt(lo * hi);
  const double dk = 1e-3 * k;
  const double slope = (mounted_resonance(device, k + dk) - mounted_resonance(device, k - dk)) /
                       (2.0 * dk);  // Hz per N m/(rad m)
  NamedFit nf;
  nf.model = "diaphragm on an elastic edge: M_r = k_theta w' (plate FE first mode)";
  fit::FitResult& r = nf.result;
  r.converged = true;
  r.termination = "bisection in log k_theta";
  r.message = "f1(k_theta) = measured in-air resonance";
  r.iterations = iterations;
  r.parameters.push_back({"edge_rotational_stiffness", "N m/(rad m)", k, sigma_f / slope});
  r.derived.push_back({"f1_mounted", "Hz", mounted_resonance(device, k), sigma_f});
  r.covariance_ok = weighted;
  r.weighted = weighted;
  r.points = t.rows();
  r.residual_unit = "Hz";
  nf.cross_checks.push_back({"f1_clamped", "Hz", f_hi, 0.0});
  nf.cross_checks.push_back({"f1_pinned", "Hz", f_lo, 0.0});
  if (!weighted) nf.notes.push_back("no frequency_sigma column: the stiffness has no sigma");
  FitCommandOutput out;
  out.fits.push_back(std::move(nf));
  out.curve.file_name = "fit_curve.csv";
  out.curve.columns = {"edge_rotational_stiffness [N m/(rad m)]", "f1 [Hz]"};
  for (double x = -2.0; x <= 4.0 + 1e-9; x += 0.25) {
    const double kx = k * std::pow(10.0, x - 1.0);
    out.curve.rows.push_back({kx, mounted_resonance(device, kx)});
  }
  return out;
}

FitCommandOutput fit_valve_curve_csv(const CsvTable& t, const Device& device, const Valve& valve,
                                     const fit::FitOptions& options) {
  require_column(t, "pressure", "valve-curve");
  require_column(t, "flow", "valve-curve");
  require_rows(t);
  const physics::Gas& gas = device.gas;
  const auto geom = geometry_of(valve);
  std::vector<fit::ValveCurvePoint> pts;
  for (std::size_t row = 0; row < t.rows(); ++row)
    pts.push_back({finite_cell(t, row, "pressure", Dimension::pressure()),
                   volume_flow_cell(t, row, "flow", gas.density),
                   flow_sigma_cell(t, row, "flow", gas.density)});
  if (!valve.lumped.stiffness)
    throw InputError("valves." + valve.name + ".lumped.stiffness",
                     "the flexible-plate and two-regime fits need the valve stiffness k_v",
                     device.source);
  const double k_v = *valve.lumped.stiffness;
  const auto rows = identity_rows(pts.size());
  FitCommandOutput out;
  try {
    fit::FixedPlateOptions fo;
    fo.fit = options;
    fo.loss_factor = 1.0;
    const auto fixed = fit::fit_fixed_plate(pts, geom, gas, fo);
    out.fits.push_back(
        {"fixed_plate Q = pi h^3 p / (6 xi1 mu ln(r2/r1)), xi1 = 1 (Eq. 3-21)", fixed.fit, {}});
    fit::FlexiblePlateOptions xo;
    xo.fit = options;
    xo.stiffness = k_v;
    const auto flex = fit::fit_flexible_plate(pts, geom, gas, xo);
    out.fits.push_back(
        {fmt::format("flexible_plate h = S p/(xi k_v), k_v = {:.6g} N/m (Eq. 3-26, 3-27)", k_v),
         flex.fit,
         {}});
    fit::TwoRegimeOptions to;
    to.fit = options;
    to.stiffness = k_v;
    to.loss_factor = 1.0;
    const auto two = fit::fit_two_regime(pts, geom, gas, to);
    out.fits.push_back(
        {fmt::format("two_regime (Figure 3-32): gap h0 until p_lift, then S (p - p_lift)/(xi "
                     "k_v), k_v = {:.6g} N/m, xi1 = 1",
                     k_v),
         two.fit,
         {}});
    out.curve.file_name = "fit_curve.csv";
    out.curve.columns = {"pressure [Pa]", "volume_flow [m^3/s]", "fixed_plate [m^3/s]",
                         "flexible_plate [m^3/s]", "two_regime [m^3/s]"};
    const auto& fp = fixed.fit.parameters;
    const auto& xp = flex.fit.parameters;
    const auto& tp = two.fit.parameters;
    for (const auto& p : pts)
      out.curve.rows.push_back(
          {p.pressure, p.volume_flow,
           fit::fixed_plate_flow(geom, gas, fp[0].value, 1.0, p.pressure),
           fit::flexible_plate_flow(geom, gas, k_v, xp[0].value, 0.0, p.pressure),
           fit::two_regime_flow(geom, gas, tp[0].value, 1.0, tp[1].value, k_v, tp[2].value,
                                p.pressure)});
  } catch (const InputError& e) {
    throw located_in(e, t, rows);
  }
  return out;
}

// The lumped compressor with the free parameters x applied (names as in `free`).
lumped::Compressor calibrated(const lumped::Compressor& base, const std::vector<std::string>& free,
                              const std::vector<double>& x) {
  lumped::Compressor c = base;
  auto each_valve = [&c](auto&& f) {
    if (c.valves.empty()) f(c.valve);
    for (auto& v : c.valves) f(v);
  };
  for (std::size_t j = 0; j < free.size(); ++j) {
    if (free[j] == "beta") each_valve([&](lumped::Valve& v) { v.reverse_leak_coefficient = x[j]; });
    if (free[j] == "C_f") each_valve([&](lumped::Valve& v) { v.flow_coefficient = x[j]; });
    if (free[j] == "k_v") each_valve([&](lumped::Valve& v) { v.stiffness = x[j]; });
    if (free[j] == "m_eff") each_valve([&](lumped::Valve& v) { v.effective_mass = x[j]; });
    if (free[j] == "stroke")
      for (lumped::Stage& s : c.stages) s.scale_stroke(x[j]);
  }
  return c;
}

/// Cycle-mean outlet flow (kg/s) at each back pressure; false if a point failed.
bool model_flows(const lumped::Compressor& c, const std::vector<double>& back_pressures,
                 std::vector<double>& flows) {
  try {
    const auto points = lumped::performance_curve(c, back_pressures);
    flows.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].converged) return false;
      flows[i] = points[i].outlet_mass_flow;
    }
    return true;
  } catch (const SolverError&) {
    return false;
  }
}

}  // namespace

lumped::Compressor fit_performance_base_model(const Device& device) {
  Progress quiet(false);
  return derive_lumped_model(device, {}, quiet).compressor;
}

namespace {

// The free parameters of a performance calibration (--free beta,C_f,k_v,m_eff,stroke),
// each starting from the base model's value; appends them to the problem.
std::vector<std::string> performance_parameters(const std::string& free_list,
                                                const lumped::Compressor& base,
                                                fit::BlackBoxProblem& problem) {
  const lumped::Valve& v0 = base.valves.empty() ? base.valve : base.valves.front();
  std::vector<std::string> free;
  std::stringstream list(free_list);
  for (std::string name; std::getline(list, name, ',');) {
    if (name == "beta")
      problem.parameters.push_back(
          {"beta", "kg/(s Pa)", v0.reverse_leak_coefficient,
           v0.reverse_leak_coefficient > 0.0 ? v0.reverse_leak_coefficient : 1e-11, 0.0});
    else if (name == "C_f")
      problem.parameters.push_back(
          {"C_f", "-", v0.flow_coefficient, v0.flow_coefficient, 0.01, 5.0});
    else if (name == "k_v")
      problem.parameters.push_back({"k_v", "N/m", v0.stiffness, v0.stiffness, 20.0, 2e4});
    else if (name == "m_eff")
      problem.parameters.push_back(
          {"m_eff", "kg", v0.effective_mass, v0.effective_mass, 1e-9, 1e-4});
    else if (name == "stroke")
      problem.parameters.push_back({"stroke", "-", 1.0, 1.0, 0.1, 10.0});
    else
      throw InputError("--free", "unknown parameter '" + name + "' (beta, C_f, k_v, m_eff, stroke)",
                       "command line");
    free.push_back(name);
  }
  return free;
}

// Does the calibrated model reproduce the measured flows? Not if its residuals
// leave more than a quarter of the data's sum of squares about zero unexplained
// (residual RMS above half the data's RMS): then the free parameters cannot bend
// this model onto the curve, whatever their sigma says.
void judge_reproduction(const std::vector<double>& data, const std::vector<double>* model,
                        NamedFit& nf) {
  if (!model) {
    nf.reproduces_data = false;
    nf.reproduction = "the calibrated model could not be evaluated at the data's back pressures";
    return;
  }
  double ssr = 0.0, sst = 0.0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    ssr += ((*model)[i] - data[i]) * ((*model)[i] - data[i]);
    sst += data[i] * data[i];
  }
  const double unexplained = sst > 0.0 ? ssr / sst : (ssr > 0.0 ? 1.0 : 0.0);
  nf.reproduces_data = unexplained <= 0.25;
  if (!nf.reproduces_data)
    nf.reproduction = fmt::format(
        "residual RMS {:.3g} sccm against a data RMS of {:.3g} sccm: {:.0f} % of the data's sum "
        "of squares unexplained (at most 25 %)",
        std::sqrt(ssr / data.size()) / kSccmInKgPerSecond,
        std::sqrt(sst / data.size()) / kSccmInKgPerSecond, 100.0 * unexplained);
}

// End points of the calibrated model as a check.
void add_end_point_checks(const lumped::Compressor& fitted, NamedFit& nf) {
  try {
    const auto mp = lumped::max_pressure_rise(fitted);
    if (mp.converged) {
      nf.cross_checks.push_back({"max_pressure_rise_fitted", "Pa", mp.max_pressure_rise, 0.0});
      nf.cross_checks.push_back(
          {"flow_at_zero_back_pressure_fitted", "kg/s", mp.flow_at_zero_back_pressure, 0.0});
    }
  } catch (const SolverError& e) {
    nf.notes.push_back(std::string("max_pressure_rise_fitted not computed: ") + e.what());
  }
}

// The same calibrated values on another device (k_v, m_eff, C_f, beta set on every
// valve; stroke as a factor on every stage's stroke volume).
void add_prediction(const Device& other, const std::vector<std::string>& free,
                    const std::vector<double>& x, NamedFit& nf) {
  const lumped::Compressor predicted = calibrated(fit_performance_base_model(other), free, x);
  try {
    const auto mp = lumped::max_pressure_rise(predicted);
    nf.cross_checks.push_back(
        {"predicted_" + other.name + "_max_pressure_rise", "Pa", mp.max_pressure_rise, 0.0});
    nf.cross_checks.push_back({"predicted_" + other.name + "_flow_at_zero_back_pressure", "kg/s",
                               mp.flow_at_zero_back_pressure, 0.0});
  } catch (const SolverError& e) {
    // The calibration stands; the prediction on the other device failed.
    nf.notes.push_back("prediction on " + other.name + " not computed: " + e.what());
  }
  if (other.measured.max_pressure_rise)
    nf.cross_checks.push_back({"measured_" + other.name + "_max_pressure_rise", "Pa",
                               *other.measured.max_pressure_rise, 0.0});
  if (other.measured.max_flow)
    nf.cross_checks.push_back(
        {"measured_" + other.name + "_max_flow", "kg/s", *other.measured.max_flow, 0.0});
}

FitCommandOutput fit_performance_csv(const CsvTable& t, const Device& device,
                                     const fit::FitOptions& options, const std::string& free_list,
                                     const std::string& predict_device) {
  require_column(t, "back_pressure", "performance");
  require_column(t, "flow", "performance");
  require_rows(t);
  std::vector<double> bp, flow, sigma;
  for (std::size_t row = 0; row < t.rows(); ++row) {
    bp.push_back(finite_cell(t, row, "back_pressure", Dimension::pressure()));
    flow.push_back(finite_cell(t, row, "flow", Dimension::mass_flow()));
    sigma.push_back(sigma_cell(t, row, "flow", Dimension::mass_flow()));
  }
  const bool weighted = sigma.front() > 0.0;
  for (std::size_t i = 0; i < sigma.size(); ++i)
    if ((sigma[i] > 0.0) != weighted)
      throw InputError("flow_sigma", "give a sigma for every row or for none", t.where(i));

  const lumped::Compressor base = fit_performance_base_model(device);

  fit::BlackBoxProblem problem;
  const std::vector<std::string> free = performance_parameters(free_list, base, problem);
  if (free.empty()) throw InputError("--free", "no parameter to fit", "command line");
  if (bp.size() < free.size())
    throw InputError(
        "", std::to_string(bp.size()) + " rows for " + std::to_string(free.size()) + " parameters",
        t.name());

  problem.residual_count = bp.size();
  problem.residuals_are_weighted = weighted;
  problem.residual_unit = weighted ? "-" : "kg/s";
  problem.relative_step = 0.02;  // the periodic solve is converged to ~1e-6: a wider step
  problem.residuals = [&](const std::vector<double>& x, std::vector<double>& r) {
    std::vector<double> m;
    if (!model_flows(calibrated(base, free, x), bp, m)) return false;
    for (std::size_t i = 0; i < bp.size(); ++i)
      r[i] = (m[i] - flow[i]) / (weighted ? sigma[i] : 1.0);
    return true;
  };
  FitCommandOutput out;
  out.lumped_model = base;
  NamedFit nf;
  nf.model = "lumped calibration: lumped::performance_curve of the device, free " + free_list;
  // Does the model with the device's own values pump forward? (the first guess)
  std::vector<double> initial;
  const bool initial_ok = model_flows(base, bp, initial);
  if (initial_ok)
    for (std::size_t i = 0; i < bp.size(); ++i)
      nf.cross_checks.push_back(
          {fmt::format("flow_device_values_at_{:.4g}_kPa", bp[i] * 1e-3), "kg/s", initial[i], 0.0});
  fit::FitOptions o = options;
  o.max_iterations = std::min(o.max_iterations, 40);
  // Each iteration costs 2p + 1 performance curves. Looser tolerances (1e-4 on
  // the parameters) stop the single-stage calibration early on a plateau of the
  // backward-pumping region, so these stay tight.
  o.function_tolerance = 1e-8;
  o.parameter_tolerance = 1e-6;
  o.gradient_tolerance = 1e-10;
  nf.result = fit::fit_black_box(problem, o);
  std::vector<double> x;
  for (const auto& p : nf.result.parameters) x.push_back(p.value);
  const lumped::Compressor fitted = calibrated(base, free, x);
  std::vector<double> final_flows;
  const bool final_ok = model_flows(fitted, bp, final_flows);
  judge_reproduction(flow, final_ok ? &final_flows : nullptr, nf);
  add_end_point_checks(fitted, nf);
  if (!predict_device.empty()) add_prediction(load_device(predict_device), free, x, nf);
  out.fits.push_back(nf);
  out.curve.file_name = "fit_curve.csv";
  // Model columns only where the model could be evaluated (never a made-up 0).
  out.curve.columns = {"back_pressure [Pa]", "flow [kg/s]"};
  if (initial_ok) out.curve.columns.push_back("model_device_values [kg/s]");
  if (final_ok) out.curve.columns.push_back("model_fitted [kg/s]");
  for (std::size_t i = 0; i < bp.size(); ++i) {
    std::vector<double> row{bp[i], flow[i]};
    if (initial_ok) row.push_back(initial[i]);
    if (final_ok) row.push_back(final_flows[i]);
    out.curve.rows.push_back(row);
  }
  return out;
}

}  // namespace

/// Every value and sigma a fit reports is finite: a NaN or an infinity (data far
/// outside the model's range, an unidentifiable parameter) is a failed fit, named.
void require_finite_estimates(const NamedFit& f) {
  for (const auto* list : {&f.result.parameters, &f.result.derived, &f.cross_checks})
    for (const fit::Estimate& e : *list)
      if (!std::isfinite(e.value) || !std::isfinite(e.sigma))
        throw SolverError("fit " + f.model,
                          fmt::format("{} = {} +- {}: not finite (data far outside the model's "
                                      "range, or a parameter the data cannot determine)",
                                      e.name, e.value, e.sigma));
}

/// The worst status over the fits (fit_status order).
std::string worst_status(const std::vector<NamedFit>& fits) {
  static const std::vector<std::string> order = {"not_converged", "does_not_reproduce_data",
                                                 "at_bound", "converged"};
  std::size_t worst = order.size() - 1;
  for (const NamedFit& f : fits) {
    const auto it = std::find(order.begin(), order.end(), fit_status(f));
    worst = std::min(worst, static_cast<std::size_t>(it - order.begin()));
  }
  return order[worst];
}

FitCommandOutput run_fit(const FitCommandArgs& args) {
  fit_options(args.loss);  // a bad --loss is named before any file is read
  const Device device = args.device.empty() ? default_device() : load_device(args.device);
  return run_fit(args, CsvTable::load(args.data), device);
}

FitCommandOutput run_fit(const FitCommandArgs& args, const CsvTable& table, const Device& device) {
  const fit::FitOptions options = fit_options(args.loss);
  check_known_columns(table, args.kind);
  FitCommandOutput out;
  std::string valve_name;
  if (args.kind == "loss-factors") {
    const Valve& v = valve_of(device, args.valve);
    valve_name = v.name;
    out = fit_loss_factors_csv(table, device, v, options);
  } else if (args.kind == "ring-down") {
    const Valve& v = valve_of(device, args.valve);
    valve_name = v.name;
    out = fit_ring_down_csv(table, v, options);
  } else if (args.kind == "leak") {
    out = fit_leak_csv(table, options, args.offset);
  } else if (args.kind == "valve-curve") {
    const Valve& v = valve_of(device, args.valve);
    valve_name = v.name;
    out = fit_valve_curve_csv(table, device, v, options);
  } else if (args.kind == "performance") {
    out = fit_performance_csv(table, device, options, args.free, args.predict_device);
  } else if (args.kind == "mount") {
    out = fit_mount_csv(table, device);
  } else {
    throw InputError(
        "kind",
        "must be loss-factors, ring-down, leak, valve-curve, performance or mount, got '" +
            args.kind + "'",
        "command line");
  }
  out.all_converged = true;
  nlohmann::ordered_json fits = nlohmann::ordered_json::array();
  for (const auto& f : out.fits) {
    require_finite_estimates(f);
    out.all_converged = out.all_converged && f.result.converged;
    fits.push_back(fit_json(f));
  }
  out.json = {{"command", "fit " + args.kind},
              {"data", table.name()},
              {"device", device.name},
              {"valve", valve_name},
              {"loss", args.loss},
              {"units", "SI"},
              {"all_converged", out.all_converged},
              {"status", worst_status(out.fits)},
              {"fits", fits}};
  return out;
}

/// The status line of a fit's summary, and of its warning.
std::string status_line(const NamedFit& f) {
  const fit::FitResult& r = f.result;
  const std::string status = fit_status(f);
  if (status == "not_converged") return "NOT CONVERGED (" + r.message + ")";
  std::string s = "converged";
  if (!r.at_bound.empty()) {
    s += ", AT A BOUND:";
    for (const std::string& name : r.at_bound) s += " " + name;
    s += " (the best the bounds allow; its sigma is only indicative)";
  }
  if (!f.reproduces_data) s += ", DOES NOT REPRODUCE ITS DATA (" + f.reproduction + ")";
  return s;
}

std::string format_fit_table(const FitCommandOutput& output) {
  std::string s;
  for (const auto& f : output.fits) {
    const auto& r = f.result;
    s += fmt::format("{}\n  {} after {} iterations, N = {}, residual RMS {:.4g} {}{}\n", f.model,
                     status_line(f), r.iterations, r.points, r.residual_rms, r.residual_unit,
                     r.covariance_ok ? "" : "; no covariance: " + r.message);
    for (const auto& e : r.parameters) s += line(e, "fitted");
    for (const auto& e : r.derived) s += line(e, "derived");
    for (const auto& e : f.cross_checks) s += line(e, "check");
    for (const auto& note : f.notes) s += "  note: " + note + "\n";
    if (r.parameters.size() > 1 && r.covariance_ok) {
      s += "  correlation:";
      for (std::size_t a = 0; a < r.parameters.size(); ++a)
        for (std::size_t b = a + 1; b < r.parameters.size(); ++b)
          s += fmt::format(" {}/{} {:+.3f}", r.parameters[a].name, r.parameters[b].name,
                           r.correlation[a][b]);
      s += "\n";
    }
  }
  return s;
}

std::string fit_status(const NamedFit& fit) {
  if (!fit.result.converged) return "not_converged";
  if (!fit.reproduces_data) return "does_not_reproduce_data";
  if (!fit.result.at_bound.empty()) return "at_bound";
  return "converged";
}

/// fit_curve's plot: the data as points against each fitted model as a line (the
/// loss-factor fit, over several gap heights, as points: drop against flow).
PlotSpec fit_plot(const std::string& kind, const Table& curve) {
  PlotSpec plot;
  plot.name = "fit_curve";
  plot.csv_file = curve.file_name;
  plot.title = "fit " + kind + ": data and fitted model";
  const bool loss = kind == "loss-factors";
  const int x = loss ? 2 : 1;
  const int data = loss ? 3 : 2;
  plot.x_label = curve.columns[static_cast<std::size_t>(x - 1)];
  plot.y_label = curve.columns[static_cast<std::size_t>(data - 1)];
  for (std::string* label : {&plot.x_label, &plot.y_label})
    std::replace(label->begin(), label->end(), '_', ' ');
  const bool curve_only = kind == "mount";  // f1(k_theta): a model curve, no data column
  plot.log_x = curve_only;
  plot.series.push_back(
      {curve_only ? "plate FE f1" : "data", x, data, curve_only ? "lines" : "points pt 7"});
  for (std::size_t c = static_cast<std::size_t>(data); c < curve.columns.size(); ++c)
    plot.series.push_back({curve.columns[c].substr(0, curve.columns[c].find(" [")), x,
                           static_cast<int>(c) + 1, loss ? "points pt 6" : "lines"});
  return plot;
}

int run_fit_command(const FitCommandArgs& args, std::ostream& out, std::ostream& warnings) {
  const std::filesystem::path dir = args.output.empty()
                                        ? std::filesystem::path("results") / ("fit-" + args.kind)
                                        : std::filesystem::path(args.output);
  ResultsDirectory folder(dir,
                          {.option = "-o", .command = "fit " + args.kind, .force = args.force});
  const FitCommandOutput result = run_fit(args);
  write_file(folder.path("fit.json"), result.json.dump(2) + "\n");
  write_csv(result.curve, folder.path("fit_curve.csv"));
  if (!result.curve.columns.empty())
    render_plot(fit_plot(args.kind, result.curve), folder.path(""));
  folder.commit();
  out << format_fit_table(result)
      << fmt::format("results: {}/fit.json, {}/fit_curve.csv\n", dir.string(), dir.string());
  bool reproduces = true;
  for (const NamedFit& f : result.fits) {
    if (fit_status(f) != "converged")
      warnings << "microcomp: warning: fit " << f.model << ": " << status_line(f) << "\n";
    reproduces = reproduces && f.reproduces_data;
  }
  if (!result.all_converged) return 3;
  return reproduces ? 0 : kExitFitDoesNotReproduceData;
}

}  // namespace microcomp::pipeline
