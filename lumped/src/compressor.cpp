#include "microcomp/lumped/compressor.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <numbers>
#include <numeric>
#include <sstream>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "microcomp/core/interrupt.hpp"
#include "network.hpp"

namespace microcomp::lumped {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kIdealValveTolerance = 1e-8;  // see SolverOptions::relative_tolerance
constexpr double kNoiseFloor = 100.0;          // see SolverOptions::periodic_tolerance
// A change per cycle held below the noise floor this many cycles running is
// noise, not a transient still decaying.
constexpr int kNoiseCycles = 10;
constexpr int kMaxPlenumJumps = 40;     // secant jumps per periodic solve
constexpr int kSubharmonicProbe = 400;  // cycles before subharmonic periods are tried

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_nonnegative(double v) { return std::isfinite(v) && v >= 0.0; }

/// Stroke volume peak to peak of a stage at constant pressure (m^3).
double nominal_stroke(const Stage& s) {
  switch (s.stroke_model) {
    case StrokeModel::constant:
      return s.stroke_volume;
    case StrokeModel::diaphragm:
      return 2.0 * s.electrical_compliance * s.drive_amplitude;
    case StrokeModel::dynamic:
      break;
  }
  return 2.0 * std::abs(s.modal_electrical_compliance()) * s.drive_amplitude;
}

}  // namespace

// --- validation -------------------------------------------------------------

void Valve::validate(const std::string& field) const {
  MICROCOMP_REQUIRE_POSITIVE(face_area, field + ".face_area", "m^2");
  MICROCOMP_REQUIRE_POSITIVE(discharge_coefficient, field + ".discharge_coefficient", "(C_d)");
  MICROCOMP_REQUIRE_NON_NEGATIVE(reverse_leak_coefficient, field + ".reverse_leak_coefficient",
                                 "kg/(s Pa) (beta)");
  MICROCOMP_REQUIRE_POSITIVE(flow_coefficient, field + ".flow_coefficient", "(C_f)");
  MICROCOMP_REQUIRE_POSITIVE(orifice_diameter, field + ".orifice_diameter", "m");
  MICROCOMP_REQUIRE_NON_NEGATIVE(ideal_open_area, field + ".ideal_open_area", "m^2");
  if (response == ValveResponse::dynamic) {
    MICROCOMP_REQUIRE_POSITIVE(effective_mass, field + ".effective_mass", "kg");
    MICROCOMP_REQUIRE_POSITIVE(stiffness, field + ".stiffness", "N/m");
    MICROCOMP_REQUIRE(std::isfinite(restitution) && restitution >= 0.0 && restitution <= 1.0,
                      field + ".restitution",
                      "must be in [0, 1], got " + format_number(restitution));
    MICROCOMP_REQUIRE_NON_NEGATIVE(initial_gap, field + ".initial_gap", "m");
    MICROCOMP_REQUIRE(std::isfinite(lift_stop) && (lift_stop == 0.0 || lift_stop > initial_gap),
                      field + ".lift_stop",
                      "must be 0 (none) or above the initial gap (" + format_number(initial_gap) +
                          " m), got " + format_number(lift_stop));
    MICROCOMP_REQUIRE(finite_nonnegative(damping_ratio), field + ".damping_ratio",
                      "must be >= 0, got " + format_number(damping_ratio));
  }
  if (flow_model != ValveFlowModel::bernoulli) {
    MICROCOMP_REQUIRE_POSITIVE(inner_radius, field + ".inner_radius", "m");
    MICROCOMP_REQUIRE(std::isfinite(outer_radius) && outer_radius > inner_radius,
                      field + ".outer_radius",
                      "must be > inner_radius (" + format_number(inner_radius) + " m), got " +
                          format_number(outer_radius));
  }
  if (flow_model == ValveFlowModel::lubrication) {
    MICROCOMP_REQUIRE(finite_positive(xi1), field + ".xi1",
                      "must be > 0, got " + format_number(xi1));
    MICROCOMP_REQUIRE(std::isfinite(xi2), field + ".xi2",
                      "must be finite, got " + format_number(xi2));
  }
  if (flow_model == ValveFlowModel::loss_table) {
    MICROCOMP_REQUIRE(!loss_table.empty(), field + ".loss_table", "needs at least one row");
    for (std::size_t i = 0; i < loss_table.size(); ++i) {
      const std::string f = field + ".loss_table[" + std::to_string(i) + "]";
      MICROCOMP_REQUIRE(finite_positive(loss_table[i].gap), f + ".gap",
                        "must be > 0 m, got " + format_number(loss_table[i].gap));
      MICROCOMP_REQUIRE(i == 0 || loss_table[i].gap > loss_table[i - 1].gap, f + ".gap",
                        "gaps must increase, got " + format_number(loss_table[i].gap));
      MICROCOMP_REQUIRE(finite_positive(loss_table[i].xi1), f + ".xi1",
                        "must be > 0, got " + format_number(loss_table[i].xi1));
      MICROCOMP_REQUIRE(std::isfinite(loss_table[i].xi2), f + ".xi2", "must be finite");
    }
  }
  if (flow_model == ValveFlowModel::flow_table) flow_table.validate(field + ".flow_table");
}

double Valve::damping() const {
  return 2.0 * damping_ratio * std::sqrt(stiffness * effective_mass);
}

double Valve::static_lift(double dp) const {
  return discharge_coefficient * face_area * dp / stiffness;
}

void Stage::validate(const std::string& field) const {
  MICROCOMP_REQUIRE_POSITIVE(dead_volume, field + ".dead_volume", "m^3");
  MICROCOMP_REQUIRE_POSITIVE(frequency, field + ".frequency", "Hz");
  MICROCOMP_REQUIRE(std::isfinite(phase), field + ".phase",
                    "must be finite, got " + format_number(phase));
  if (stroke_model == StrokeModel::constant) {
    MICROCOMP_REQUIRE_NON_NEGATIVE(stroke_volume, field + ".stroke_volume", "m^3");
  } else if (stroke_model == StrokeModel::dynamic) {
    MICROCOMP_REQUIRE_NON_NEGATIVE(drive_amplitude, field + ".drive_amplitude", "V");
    MICROCOMP_REQUIRE_POSITIVE(reference_pressure, field + ".reference_pressure", "Pa (absolute)");
    MICROCOMP_REQUIRE(!diaphragm_modes.empty(), field + ".diaphragm_modes",
                      "the dynamic stroke model needs at least one diaphragm mode");
    for (std::size_t k = 0; k < diaphragm_modes.size(); ++k) {
      const DiaphragmMode& m = diaphragm_modes[k];
      const std::string f = field + ".diaphragm_modes[" + std::to_string(k) + "]";
      MICROCOMP_REQUIRE(finite_positive(m.modal_mass), f + ".modal_mass",
                        "must be > 0, got " + format_number(m.modal_mass));
      MICROCOMP_REQUIRE(finite_positive(m.modal_stiffness), f + ".modal_stiffness",
                        "must be > 0, got " + format_number(m.modal_stiffness));
      MICROCOMP_REQUIRE(std::isfinite(m.damping_ratio) && m.damping_ratio >= 0.0,
                        f + ".damping_ratio",
                        "must be >= 0, got " + format_number(m.damping_ratio));
      MICROCOMP_REQUIRE(std::isfinite(m.force_per_volt), f + ".force_per_volt",
                        "must be finite, got " + format_number(m.force_per_volt));
      MICROCOMP_REQUIRE(std::isfinite(m.volume_per_coordinate), f + ".volume_per_coordinate",
                        "must be finite, got " + format_number(m.volume_per_coordinate));
    }
  } else {
    MICROCOMP_REQUIRE(std::isfinite(electrical_compliance), field + ".electrical_compliance",
                      "must be finite m^3/V, got " + format_number(electrical_compliance));
    MICROCOMP_REQUIRE_NON_NEGATIVE(drive_amplitude, field + ".drive_amplitude", "V");
    MICROCOMP_REQUIRE_NON_NEGATIVE(pressure_compliance, field + ".pressure_compliance", "m^3/Pa");
    MICROCOMP_REQUIRE_POSITIVE(reference_pressure, field + ".reference_pressure", "Pa (absolute)");
  }
}

double DiaphragmMode::natural_frequency() const {
  return std::sqrt(modal_stiffness / modal_mass) / (2.0 * kPi);
}

double Stage::drive_voltage(double t) const {
  return -drive_amplitude * std::cos(2.0 * kPi * frequency * t + phase);
}

double Stage::modal_electrical_compliance() const {
  double c = 0.0;
  for (const DiaphragmMode& m : diaphragm_modes)
    c += m.volume_per_coordinate * m.force_per_volt / m.modal_stiffness;
  return c;
}

double Stage::modal_pressure_compliance() const {
  double c = 0.0;
  for (const DiaphragmMode& m : diaphragm_modes)
    c += m.volume_per_coordinate * m.volume_per_coordinate / m.modal_stiffness;
  return c;
}

double Stage::rest_volume() const {
  return dead_volume + std::abs(modal_electrical_compliance()) * drive_amplitude;
}

double Stage::sealed_chamber_frequency(const Gas& gas) const {
  MICROCOMP_REQUIRE(!diaphragm_modes.empty(), "diaphragm_modes", "needs at least one mode");
  const DiaphragmMode& m = diaphragm_modes.front();
  const double c_gas = rest_volume() / (gas.polytropic_index * gas.ambient_pressure);
  return m.natural_frequency() * std::sqrt(1.0 + m.volume_per_coordinate * m.volume_per_coordinate /
                                                     (m.modal_stiffness * c_gas));
}

void Stage::scale_stroke(double factor) {
  stroke_volume *= factor;
  electrical_compliance *= factor;
  for (DiaphragmMode& m : diaphragm_modes) m.force_per_volt *= factor;
}

void Stage::set_drive(double new_frequency, double new_drive_phase) {
  phase += new_drive_phase - drive_phase;
  if (stroke_model != StrokeModel::dynamic && volume_per_volt) {
    const std::complex<double> before = volume_per_volt->at(frequency);
    const std::complex<double> after = volume_per_volt->at(new_frequency);
    if (std::abs(before) > 0.0) {
      stroke_volume *= std::abs(after) / std::abs(before);
      electrical_compliance *= std::abs(after) / std::abs(before);
    }
    phase += std::arg(after) - std::arg(before);
  }
  frequency = new_frequency;
  drive_phase = new_drive_phase;
}

double Stage::volume(double t, double pressure) const {
  const double theta = 2.0 * kPi * frequency * t + phase;
  if (stroke_model == StrokeModel::constant)
    return dead_volume + 0.5 * stroke_volume * (1.0 - std::cos(theta));  // Eq. 4-11
  return dead_volume + electrical_compliance * drive_amplitude * (1.0 - std::cos(theta)) +
         pressure_compliance * (pressure - reference_pressure);
}

std::size_t Compressor::valve_count() const {
  std::size_t n = stages.size() + 1;
  for (double v : interconnect_volumes)
    if (v > 0.0) ++n;
  return n;
}

const Valve& Compressor::valve_at(std::size_t i) const {
  return valves.empty() ? valve : valves[i];
}

void Compressor::validate() const {
  gas.validate("gas");
  MICROCOMP_REQUIRE(!stages.empty(), "stages", "at least one stage is needed");
  for (std::size_t j = 0; j < stages.size(); ++j)
    stages[j].validate("stages[" + std::to_string(j) + "]");
  MICROCOMP_REQUIRE(
      interconnect_volumes.empty() || interconnect_volumes.size() + 1 == stages.size(),
      "interconnect_volumes",
      "needs " + std::to_string(stages.size() - 1) + " entries (one per gap) or none, got " +
          std::to_string(interconnect_volumes.size()));
  for (std::size_t j = 0; j < interconnect_volumes.size(); ++j)
    MICROCOMP_REQUIRE(finite_nonnegative(interconnect_volumes[j]),
                      "interconnect_volumes[" + std::to_string(j) + "]",
                      "must be >= 0 m^3, got " + format_number(interconnect_volumes[j]));
  if (valves.empty()) {
    valve.validate("valve");
  } else {
    MICROCOMP_REQUIRE(valves.size() == valve_count(), "valves",
                      "needs " + std::to_string(valve_count()) +
                          " entries (flow order) or none, got " + std::to_string(valves.size()));
    for (std::size_t i = 0; i < valves.size(); ++i)
      valves[i].validate("valves[" + std::to_string(i) + "]");
  }
}

void SolverOptions::validate() const {
  MICROCOMP_REQUIRE(
      std::isfinite(relative_tolerance) && relative_tolerance > 0.0 && relative_tolerance < 0.1,
      "solver.relative_tolerance", "must be in (0, 0.1), got " + format_number(relative_tolerance));
  MICROCOMP_REQUIRE(finite_positive(periodic_tolerance), "solver.periodic_tolerance",
                    "must be > 0, got " + format_number(periodic_tolerance));
  MICROCOMP_REQUIRE(finite_positive(mass_balance_tolerance), "solver.mass_balance_tolerance",
                    "must be > 0, got " + format_number(mass_balance_tolerance));
  MICROCOMP_REQUIRE(min_cycles >= 1, "solver.min_cycles",
                    "must be >= 1, got " + std::to_string(min_cycles));
  MICROCOMP_REQUIRE(max_cycles >= min_cycles, "solver.max_cycles",
                    "must be >= min_cycles, got " + std::to_string(max_cycles));
  MICROCOMP_REQUIRE_POSITIVE(regularization_pressure, "solver.regularization_pressure", "Pa");
  MICROCOMP_REQUIRE_NON_NEGATIVE(seat_velocity_threshold, "solver.seat_velocity_threshold", "m/s");
  MICROCOMP_REQUIRE(max_steps_per_cycle > 0, "solver.max_steps_per_cycle", "must be > 0");
  MICROCOMP_REQUIRE(max_events_per_cycle > 0, "solver.max_events_per_cycle", "must be > 0");
  MICROCOMP_REQUIRE(subharmonic_orders >= 1, "solver.subharmonic_orders",
                    "must be >= 1, got " + std::to_string(subharmonic_orders));
  MICROCOMP_REQUIRE_NON_NEGATIVE(cycle_period, "solver.cycle_period", "s");
  MICROCOMP_REQUIRE(running_mean_window >= 1, "solver.running_mean_window",
                    "must be >= 1, got " + std::to_string(running_mean_window));
  MICROCOMP_REQUIRE(finite_positive(running_mean_tolerance), "solver.running_mean_tolerance",
                    "must be > 0, got " + format_number(running_mean_tolerance));
}

SolverStats& SolverStats::operator+=(const SolverStats& o) {
  steps += o.steps;
  rhs_evaluations += o.rhs_evaluations;
  jacobian_evaluations += o.jacobian_evaluations;
  nonlinear_iterations += o.nonlinear_iterations;
  error_test_failures += o.error_test_failures;
  root_events += o.root_events;
  impacts += o.impacts;
  lift_offs += o.lift_offs;
  return *this;
}

double oscillation_frequency(const std::vector<double>& time, const std::vector<double>& signal) {
  MICROCOMP_REQUIRE(time.size() == signal.size() && time.size() >= 3, "signal",
                    "needs as many samples as times, at least 3");
  const auto [lo, hi] = std::minmax_element(signal.begin(), signal.end());
  const double mid = 0.5 * (*lo + *hi);
  std::vector<double> crossings;
  for (std::size_t i = 1; i < signal.size(); ++i)
    if (signal[i - 1] < mid && signal[i] >= mid) {
      const double w = (mid - signal[i - 1]) / (signal[i] - signal[i - 1]);
      crossings.push_back(time[i - 1] + w * (time[i] - time[i - 1]));
    }
  if (crossings.size() < 2)
    throw SolverError("oscillation frequency", "fewer than two upward crossings in " +
                                                   std::to_string(signal.size()) + " samples");
  return double(crossings.size() - 1) / (crossings.back() - crossings.front());
}

Compressor driven_at(const Compressor& compressor, double stage1_frequency) {
  MICROCOMP_REQUIRE(!compressor.stages.empty(), "stages", "at least one stage is needed");
  MICROCOMP_REQUIRE(std::isfinite(stage1_frequency) && stage1_frequency > 0.0, "frequency",
                    "must be > 0 Hz, got " + format_number(stage1_frequency));
  Compressor c = compressor;
  const double scale = stage1_frequency / compressor.stages.front().frequency;
  for (Stage& s : c.stages) s.set_drive(s.frequency * scale, s.drive_phase);
  return c;
}

std::optional<double> find_common_period(const std::vector<Stage>& stages) {
  MICROCOMP_REQUIRE(!stages.empty(), "stages", "at least one stage is needed");
  const double f1 = stages.front().frequency;
  MICROCOMP_REQUIRE_POSITIVE(f1, "stages[0].frequency", "Hz");
  for (int q = 1; q <= 1000; ++q) {
    const double t = q / f1;
    bool ok = true;
    for (const Stage& s : stages) {
      const double cycles = s.frequency * t;
      if (std::abs(cycles - std::round(cycles)) > 1e-9 * std::max(1.0, cycles) ||
          std::round(cycles) < 1.0) {
        ok = false;
        break;
      }
    }
    if (ok) return t;
  }
  return std::nullopt;
}

double common_period(const std::vector<Stage>& stages) {
  if (const std::optional<double> t = find_common_period(stages)) return *t;
  throw InputError("stages.frequency",
                   "the stage frequencies have no common period within 1000 cycles of stage 1: "
                   "choose frequencies whose ratios to stage 1's are fractions p/q with q <= 1000 "
                   "(a library caller may also set SolverOptions::cycle_period)");
}

// --- network assembly ---------------------------------------------------------

namespace {

struct Built {
  detail::Network net;
  std::vector<int> internal;                 // node indices of chambers/plenums in flow order
  std::vector<int> chamber_in, chamber_out;  // per chamber: upstream and downstream link
  double period = 0.0;
  double flow_scale = 0.0;  // rho0 max(V_s f), kg/s
};

Built build(const Compressor& c, double back_pressure, const SolverOptions& o) {
  Built b{detail::Network(c.gas, o.regularization_pressure, o.chamber_state == ChamberState::mass),
          {},
          {},
          {},
          0.0,
          0.0};
  const double p0 = c.gas.ambient_pressure;
  const int inlet = b.net.add_reservoir("inlet", p0);
  int prev = inlet;
  std::size_t valve = 0;
  for (std::size_t j = 0; j < c.stages.size(); ++j) {
    const int ch = b.net.add_chamber("chamber" + std::to_string(j + 1), c.stages[j]);
    b.chamber_in.push_back(b.net.add_link(c.valve_at(valve++), prev, ch));
    b.internal.push_back(ch);
    prev = ch;
    if (j + 1 < c.stages.size() && !c.interconnect_volumes.empty() &&
        c.interconnect_volumes[j] > 0.0) {  // configuration B: valve, plenum, valve
      const int pl = b.net.add_plenum("plenum" + std::to_string(j + 1), c.interconnect_volumes[j]);
      b.net.add_link(c.valve_at(valve++), prev, pl);
      b.internal.push_back(pl);
      prev = pl;
    }
  }
  const int outlet = b.net.add_reservoir("outlet", p0 + back_pressure);
  b.net.add_link(c.valve_at(valve++), prev, outlet);
  // links are numbered in flow order, so the link leaving chamber j is the next one
  for (int l : b.chamber_in) b.chamber_out.push_back(l + 1);
  b.period = o.cycle_period > 0.0 ? o.cycle_period : common_period(c.stages);
  for (const Stage& s : c.stages)
    b.flow_scale = std::max(b.flow_scale, c.gas.density * nominal_stroke(s) * s.frequency);
  if (!(b.flow_scale > 0.0)) b.flow_scale = c.gas.density * c.stages[0].dead_volume * 1e-3;
  return b;
}

detail::IntegratorSettings settings_for(const SolverOptions& o, const Built& b) {
  detail::IntegratorSettings s;
  s.relative_tolerance = o.relative_tolerance;
  for (const detail::Link& l : b.net.links())
    if (l.valve.response == ValveResponse::ideal)
      s.relative_tolerance = std::min(s.relative_tolerance, kIdealValveTolerance);
  s.seat_velocity_threshold = o.seat_velocity_threshold;
  s.max_steps = o.max_steps_per_cycle;
  s.max_events = o.max_events_per_cycle;
  s.quadrature_scale = b.flow_scale * b.period;  // mass displaced per cycle
  // work per cycle: 1% of P0 over the swept volume (or 1e-3 of the dead volume)
  double swept = 0.0;
  for (const detail::Node& n : b.net.nodes())
    if (n.kind == detail::Node::Kind::chamber)
      swept = std::max({swept, nominal_stroke(n.stage), 1e-3 * n.stage.dead_volume});
  s.work_scale = 1e-2 * b.net.gas().ambient_pressure * swept;
  // the drive of the fastest stage, resolved with >= 40 steps per its period
  double fmax = 0.0;
  for (const detail::Node& n : b.net.nodes())
    if (n.kind == detail::Node::Kind::chamber) fmax = std::max(fmax, n.stage.frequency);
  s.max_step = 1.0 / (40.0 * fmax);
  return s;
}

/// Initial state: the warm start if it fits, else start-up from rest.
std::vector<double> initial_state(const Built& b, const Compressor& c, const PeriodicState* warm) {
  std::vector<double> y(b.net.state_size(), 0.0);
  const auto& links = b.net.links();
  std::size_t modal_states = 0;
  for (int node : b.net.dynamic_chambers())
    modal_states += b.net.nodes()[node].stage.diaphragm_modes.size();
  if (warm && warm->node_pressures.size() == b.internal.size() &&
      warm->lifts.size() == links.size() && warm->velocities.size() == links.size() &&
      warm->seated.size() == links.size() && warm->modal_coordinates.size() == modal_states &&
      warm->modal_velocities.size() == modal_states) {
    std::size_t q = 0;
    for (int node : b.net.dynamic_chambers()) {
      const detail::Node& n = b.net.nodes()[node];
      for (std::size_t k = 0; k < n.stage.diaphragm_modes.size(); ++k, ++q) {
        y[n.mode_state + 2 * k] = warm->modal_coordinates[q];
        y[n.mode_state + 2 * k + 1] = warm->modal_velocities[q];
      }
    }
    for (std::size_t i = 0; i < b.internal.size(); ++i)
      b.net.set_pressure(b.internal[i], 0.0, warm->node_pressures[i], y.data());
    for (std::size_t k = 0; k < links.size(); ++k)
      if (links[k].state >= 0) {
        y[links[k].state] = warm->lifts[k];
        y[links[k].state + 1] = warm->velocities[k];
      }
    return y;
  }
  // start-up from rest: every node at the inlet pressure, so no node holds more
  // gas than the pump can put there (gas trapped behind a closed outlet valve
  // would otherwise stay and fake a pressure); diaphragms on their sealed-chamber
  // harmonic motion
  b.net.set_harmonic_diaphragms(0.0, y.data());
  for (int idx : b.internal) b.net.set_pressure(idx, 0.0, c.gas.ambient_pressure, y.data());
  return y;
}

/// The state at a cycle start as a PeriodicState (warm start of the next solve).
PeriodicState periodic_state_of(const Built& b, const std::vector<double>& y) {
  const detail::Network& net = b.net;
  const auto& links = net.links();
  PeriodicState st;
  for (int idx : b.internal) st.node_pressures.push_back(net.pressure(idx, 0.0, y.data()));
  st.lifts.assign(links.size(), 0.0);
  st.velocities.assign(links.size(), 0.0);
  st.seated = net.seated;
  for (std::size_t k = 0; k < links.size(); ++k)
    if (links[k].state >= 0) {
      st.lifts[k] = y[links[k].state];
      st.velocities[k] = y[links[k].state + 1];
    }
  for (int node : net.dynamic_chambers()) {
    const detail::Node& n = net.nodes()[node];
    for (std::size_t k = 0; k < n.stage.diaphragm_modes.size(); ++k) {
      st.modal_coordinates.push_back(y[n.mode_state + 2 * k]);
      st.modal_velocities.push_back(y[n.mode_state + 2 * k + 1]);
    }
  }
  return st;
}

/// Range of a smooth signal sampled at the integrator's steps: each sample, and
/// at a local extremum of three consecutive samples the vertex of the parabola
/// through them (the steps are up to 1/40 of a drive period apart: the samples
/// alone miss a cosine's peak by up to (2 pi/40)^2/8 = 0.3%, the parabola by
/// O(h^3)).
struct RangeTracker {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  double t0 = 0.0, x0 = 0.0, t1 = 0.0, x1 = 0.0;
  int count = 0;
  void add(double t, double x) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    if (count >= 2 && t > t1 && t1 > t0 && ((x1 > x0 && x1 >= x) || (x1 < x0 && x1 <= x))) {
      // divided differences of the parabola through (t0,x0), (t1,x1), (t,x)
      const double d01 = (x1 - x0) / (t1 - t0), d12 = (x - x1) / (t - t1);
      const double a = (d12 - d01) / (t - t0);
      if (a != 0.0) {
        const double tv = 0.5 * (t0 + t1) - d01 / (2.0 * a);
        const double xv = x0 + d01 * (tv - t0) + a * (tv - t0) * (tv - t1);
        if (tv > t0 && tv < t) {
          lo = std::min(lo, xv);
          hi = std::max(hi, xv);
        }
      }
    }
    t0 = t1;
    x0 = x1;
    t1 = t;
    x1 = x;
    ++count;
  }
  double span() const { return count > 0 ? hi - lo : 0.0; }
};

struct CycleRecord {
  std::vector<double> forward, reverse;               // kg per cycle per link
  std::vector<double> pmin, pmax, pmean;              // per internal node
  std::vector<RangeTracker> volume, deflection;       // per internal node: V, w(0)
  std::vector<double> imax;                           // per internal node: max |I|
  std::vector<double> zmax, zmin, open_time, t_zmax;  // per link
};

/// w(0) = sum phi_k(0) q_k of a dynamic chamber's diaphragm, m.
double center_deflection(const detail::Node& n, const double* y) {
  double w = 0.0;
  for (std::size_t k = 0; k < n.stage.diaphragm_modes.size(); ++k)
    w += n.stage.diaphragm_modes[k].center_deflection_per_coordinate * y[n.mode_state + 2 * k];
  return w;
}

/// I = C0 dU/dt + sum theta_k q_k' of a dynamic chamber's piezo, A.
double electrode_current(const detail::Network& net, int node, double t, const double* y) {
  const Stage& s = net.nodes()[node].stage;
  const double omega = 2.0 * kPi * s.frequency;
  const double du = s.drive_amplitude * omega * std::sin(omega * t + s.phase);  // d/dt of -U_a cos
  return s.clamped_capacitance * du + net.motional_current(node, y);
}

/// The diaphragm's cycle means from the work quadratures (`work`, per dynamic
/// chamber) and the electrical powers:
///   real      P = mean(U sum theta q') + omega C0 U_a^2 tan_d / 2
///   reactive  Q = omega mean(U (C0 U + sum theta q)) = omega (C0 U_a^2/2 + mean(U sum theta q))
/// and the pneumatic power and efficiency of OperatingPoint.
void report_diaphragm_energy(const Built& b, const std::vector<double>& work,
                             const std::vector<double>& current_max, double period,
                             OperatingPoint& res) {
  const detail::Network& net = b.net;
  constexpr int nw = detail::Network::kWorkRates;
  res.electrical_power = 0.0;
  for (std::size_t j = 0; j < net.dynamic_chambers().size(); ++j) {
    const int node = net.dynamic_chambers()[j];
    const std::size_t slot =
        std::size_t(std::find(b.internal.begin(), b.internal.end(), node) - b.internal.begin());
    const Stage& s = net.nodes()[node].stage;
    const double omega = 2.0 * kPi * s.frequency;
    const double c0_power =
        0.5 * omega * s.clamped_capacitance * s.drive_amplitude * s.drive_amplitude;
    NodeResult& n = res.nodes[slot];
    n.drive_power = work[nw * j] / period;
    n.damping_power = work[nw * j + 1] / period;
    n.gas_power = work[nw * j + 2] / period;
    n.electrical_power = n.drive_power + c0_power * s.dielectric_loss_tangent;
    n.reactive_power = c0_power + omega * work[nw * j + 3] / period;
    n.current_amplitude = current_max[slot];
    res.electrical_power += n.electrical_power;
  }
  const Gas& gas = net.gas();
  const double p_out = gas.ambient_pressure + res.back_pressure;
  res.pneumatic_power = res.outlet_mass_flow > 0.0 && p_out > gas.ambient_pressure
                            ? res.outlet_mass_flow * gas.ambient_pressure / gas.density *
                                  std::log(p_out / gas.ambient_pressure)
                            : 0.0;
  res.efficiency = res.electrical_power > 0.0 ? res.pneumatic_power / res.electrical_power : 0.0;
}

/// The cycle's energy balance (EnergyBalance) from the valve quadratures, the
/// impacts and the stored energies at the cycle's start and end; needs every
/// chamber on the dynamic diaphragm (a prescribed volume's work is not integrated).
void report_energy_balance(const Built& b, const detail::Integrator& integ,
                           const detail::Network::StoredEnergy& start,
                           const detail::Network::StoredEnergy& end, OperatingPoint& res) {
  const detail::Network& net = b.net;
  constexpr int nv = detail::Network::kValveEnergyRates;
  const std::vector<double>& valve = integ.valve_energy();
  res.energy = {};
  std::size_t chambers = 0;
  for (int node : b.internal)
    if (net.nodes()[node].kind == detail::Node::Kind::chamber) ++chambers;
  if (valve.empty() || net.dynamic_chambers().size() != chambers) return;
  const double period = b.period;
  EnergyBalance& e = res.energy;
  for (std::size_t k = 0; k < net.links().size(); ++k) {
    ValveResult& v = res.valves[k];
    v.flow_dissipation = valve[nv * k] / period;
    v.plate_pressure_work = valve[nv * k + 2] / period;
    v.plate_damping = valve[nv * k + 3] / period;
    v.impact_loss = integ.impact_losses()[k] / period;
    e.flow_dissipation += v.flow_dissipation;
    e.compression_power += valve[nv * k + 1] / period;
    e.plate_pressure_work += v.plate_pressure_work;
    e.plate_damping += v.plate_damping;
    e.impact_loss += v.impact_loss;
  }
  for (const NodeResult& n : res.nodes) {
    e.electrical_input += n.electrical_power;
    e.dielectric_loss += n.electrical_power - n.drive_power;
    e.diaphragm_damping += n.damping_power;
  }
  e.stored_change = (end.gas_and_diaphragms - start.gas_and_diaphragms) / period;
  e.residual = e.electrical_input - e.dielectric_loss - e.diaphragm_damping - e.compression_power -
               e.flow_dissipation - e.stored_change;
  e.plate_stored_change = (end.plates - start.plates) / period;
  e.plate_residual =
      e.plate_pressure_work - e.plate_damping - e.impact_loss - e.plate_stored_change;
}

}  // namespace

namespace {

/// Watches one cycle's steps: pressure range and mean, volume and deflection
/// ranges, electrode current, valve lift range, its phase and open time.
class CycleObserver {
 public:
  CycleObserver(const Built& b, CycleRecord& rec) : b_(b), rec_(rec) {}

  void start(const std::vector<double>& y) {
    const std::size_t ni = b_.internal.size(), nl = b_.net.links().size();
    rec_.pmin.assign(ni, std::numeric_limits<double>::infinity());
    rec_.pmax.assign(ni, -std::numeric_limits<double>::infinity());
    rec_.pmean.assign(ni, 0.0);
    rec_.volume.assign(ni, {});
    rec_.deflection.assign(ni, {});
    rec_.imax.assign(ni, 0.0);
    rec_.zmax.assign(nl, 0.0);
    rec_.zmin.assign(nl, std::numeric_limits<double>::infinity());
    rec_.open_time.assign(nl, 0.0);
    rec_.t_zmax.assign(nl, 0.0);
    last_p_.resize(ni);
    for (std::size_t i = 0; i < ni; ++i)
      last_p_[i] = b_.net.pressure(b_.internal[i], 0.0, y.data());
    last_z_.resize(nl);
    for (std::size_t k = 0; k < nl; ++k) {
      const int state = b_.net.links()[k].state;
      last_z_[k] = state >= 0 ? std::max(y[state], 0.0) : 0.0;
    }
  }

  void operator()(double ta, double tb, const double* yy) {
    const detail::Network& net = b_.net;
    const double dt = tb - ta;
    for (std::size_t i = 0; i < b_.internal.size(); ++i) {
      const int node = b_.internal[i];
      const double p = net.pressure(node, tb, yy);
      rec_.pmin[i] = std::min(rec_.pmin[i], p);
      rec_.pmax[i] = std::max(rec_.pmax[i], p);
      rec_.pmean[i] += 0.5 * (p + last_p_[i]) * dt;
      last_p_[i] = p;
      rec_.volume[i].add(tb, net.volume(node, tb, p, yy));
      if (net.nodes()[node].dynamic()) {
        rec_.imax[i] = std::max(rec_.imax[i], std::abs(electrode_current(net, node, tb, yy)));
        rec_.deflection[i].add(tb, center_deflection(net.nodes()[node], yy));
      }
    }
    for (std::size_t k = 0; k < net.links().size(); ++k) {
      const int state = net.links()[k].state;
      const double z = state >= 0 ? std::max(yy[state], 0.0) : 0.0;
      const bool open = state >= 0 ? !net.seated[k] && (z > 0.0 || last_z_[k] > 0.0)
                                   : net.force(int(k), tb, yy) > 0.0;
      if (z > rec_.zmax[k]) {
        rec_.zmax[k] = z;
        rec_.t_zmax[k] = tb;
      }
      rec_.zmin[k] = std::min(rec_.zmin[k], z);
      if (open) rec_.open_time[k] += dt;
      last_z_[k] = z;
    }
  }

 private:
  const Built& b_;
  CycleRecord& rec_;
  std::vector<double> last_p_, last_z_;
};

/// A cycle's balances: net flow per link, accumulation and mass-balance error per
/// node, and the convergence measure (largest change, relative to P0 or the flow
/// scale; `fast_change` over the chambers' pressures only).
struct CycleBalance {
  std::vector<double> netflow, accumulation, mass_error;
  std::vector<double> through;  // kg/s per node: half its gross exchange, floored
  double change = 0.0, fast_change = 0.0;
  double mass_residual = 0.0;  // largest |accumulation| / floored through-flow over the nodes
};

CycleBalance balance_cycle(const Built& b, const CycleRecord& rec, const std::vector<double>& y,
                           const std::vector<double>& y_start, const std::vector<double>& m_start,
                           const std::vector<double>& prev_net, const SolverOptions& options) {
  const detail::Network& net = b.net;
  const auto& links = net.links();
  const std::size_t nl = links.size(), ni = b.internal.size();
  const double period = b.period, p0 = net.gas().ambient_pressure;
  CycleBalance c;
  c.netflow.resize(nl);
  for (std::size_t k = 0; k < nl; ++k) c.netflow[k] = (rec.forward[k] - rec.reverse[k]) / period;
  c.accumulation.resize(ni);
  c.through.resize(ni);
  c.mass_error.resize(ni);
  for (std::size_t i = 0; i < ni; ++i) {
    const int idx = b.internal[i];
    double in = 0.0, out = 0.0, gross_in = 0.0;
    for (std::size_t k = 0; k < nl; ++k) {
      if (links[k].down == idx) {
        in += rec.forward[k] - rec.reverse[k];
        gross_in += rec.forward[k] + rec.reverse[k];
      }
      if (links[k].up == idx) {
        out += rec.forward[k] - rec.reverse[k];
        gross_in += rec.forward[k] + rec.reverse[k];
      }
    }
    const double dm = net.mass(idx, period, y.data()) - m_start[i];
    c.accumulation[i] = (in - out) / period;  // kg/s accumulated: zero when periodic
    // The node's through-flow is half its gross exchange. It may gain or lose
    // mass_balance_tolerance of it per cycle, or periodic_tolerance of the flow
    // scale where it hardly exchanges gas (at the edge of zero flow both vanish):
    // the through-flow is floored at the ratio of the two times the flow scale.
    const double floor = options.periodic_tolerance / options.mass_balance_tolerance * b.flow_scale;
    const double through = std::max(0.5 * gross_in / period, floor);
    c.through[i] = through;
    c.mass_residual = std::max(c.mass_residual, std::abs(c.accumulation[i]) / through);
    c.mass_error[i] = std::abs(dm - (in - out)) / std::max(gross_in, 1e-300);
    const double dp =
        std::abs(net.pressure(idx, period, y.data()) - net.pressure(idx, 0.0, y_start.data())) / p0;
    c.change = std::max({c.change, dp, std::abs(c.accumulation[i]) / b.flow_scale});
    if (net.nodes()[idx].kind == detail::Node::Kind::chamber)
      c.fast_change = std::max(c.fast_change, dp);
  }
  for (std::size_t k = 0; k < nl; ++k) {
    const double d = std::isnan(prev_net[k]) ? std::numeric_limits<double>::infinity()
                                             : std::abs(c.netflow[k] - prev_net[k]) / b.flow_scale;
    c.change = std::max(c.change, d);
  }
  return c;
}

/// The cycle's results into `res` (kept if it is the last).
void store_cycle(const Built& b, const CycleRecord& rec, const CycleBalance& c,
                 const std::vector<long>& impacts, const std::vector<long>& stop_impacts,
                 const detail::Integrator& integ, const detail::Network::StoredEnergy& start,
                 const detail::Network::StoredEnergy& end, OperatingPoint& res) {
  const std::size_t nl = b.net.links().size(), ni = b.internal.size();
  const double period = b.period;
  res.outlet_mass_flow = c.netflow[nl - 1];
  res.inlet_mass_flow = c.netflow[0];
  res.valves.assign(nl, {});
  for (std::size_t k = 0; k < nl; ++k) {
    ValveResult& v = res.valves[k];
    v.forward_mass_flow = rec.forward[k] / period;
    v.reverse_mass_flow = rec.reverse[k] / period;
    v.net_mass_flow = c.netflow[k];
    v.max_lift = rec.zmax[k];
    v.min_lift = std::isfinite(rec.zmin[k]) ? rec.zmin[k] : 0.0;
    v.open_fraction = rec.open_time[k] / period;
    v.phase_of_max_lift = 2.0 * kPi * rec.t_zmax[k] / period;
    v.impacts = impacts[k];
    v.stop_impacts = stop_impacts[k];
  }
  res.nodes.assign(ni, {});
  for (std::size_t i = 0; i < ni; ++i) {
    NodeResult& n = res.nodes[i];
    n.is_plenum = b.net.nodes()[b.internal[i]].kind == detail::Node::Kind::plenum;
    n.min_pressure = rec.pmin[i];
    n.max_pressure = rec.pmax[i];
    n.mean_pressure = rec.pmean[i] / period;
    n.mass_balance_error = c.mass_error[i];
    n.min_volume = rec.volume[i].lo;
    n.max_volume = rec.volume[i].hi;
    n.center_deflection_amplitude = 0.5 * rec.deflection[i].span();
  }
  report_diaphragm_energy(b, integ.diaphragm_work(), rec.imax, period, res);
  report_energy_balance(b, integ, start, end, res);
  const double in_net = rec.forward[0] - rec.reverse[0];
  const double out_net = rec.forward[nl - 1] - rec.reverse[nl - 1];
  res.inlet_outlet_mismatch =
      std::abs(in_net - out_net) /
      std::max({std::abs(in_net), rec.forward[0], b.flow_scale * period * 1e-12});
  res.cycle_change = c.change;
  res.mass_residual = c.mass_residual;
}

/// Plenums much larger than the upstream chamber relax over thousands of cycles: when a
/// plenum's accumulation keeps its sign, its pressure is probed and moved by a
/// secant step to zero accumulation (see SolverOptions::accelerate_plenums). The
/// jump only moves the start state; convergence is still judged on integrated
/// cycles.
class PlenumAccelerator {
  // A plenum relaxes over ~V_plenum / V_chamber cycles: above this ratio waiting
  // costs thousands of cycles, below it the integration alone is quicker.
  static constexpr double kSlowVolumeRatio = 10.0;
  // A drift keeps its sign cycle after cycle; integration noise flips it.
  static constexpr int kDriftCycles = 8;
  // The chambers follow a plenum pressure step within a few cycles: the probe's
  // accumulation is read this many cycles after it, and jumps are this far apart.
  static constexpr int kProbeSettleCycles = 3;
  static constexpr int kCyclesBetweenJumps = 4;
  // Probing starts only once the chamber flows have settled to this relative
  // change per cycle, so what still changes is the plenum.
  static constexpr double kSettledChamberChange = 1e-3;
  // Probe steps, as fractions of P0: the first one (no slope known yet), and the
  // range of later ones (kProbeOvershoot times the secant's distance to the root:
  // the accumulation is not linear over 1% of P0 near zero flow).
  static constexpr double kFirstProbe = 0.01, kSmallestProbe = 1e-4, kProbeOvershoot = 4.0;
  // A secant jump moves a plenum by at most half of P0 and never below 5% of it
  // (a vacuum start would stall the integrator).
  static constexpr double kLargestJump = 0.5, kLowestPressure = 0.05;

 public:
  explicit PlenumAccelerator(const Built& b) {
    const auto& nodes = b.net.nodes();
    // only plenums much larger than the chambers relax slowly enough to need it
    for (std::size_t i = 1; i < b.internal.size(); ++i) {
      const detail::Node& nd = nodes[b.internal[i]];
      const Stage& upstream = nodes[b.internal[i - 1]].stage;
      if (nd.kind == detail::Node::Kind::plenum &&
          nd.volume > kSlowVolumeRatio * (upstream.dead_volume + 0.5 * nominal_stroke(upstream)))
        slots_.push_back(int(i));
    }
    drift_streak_.assign(slots_.size(), 0);
    drift_sign_.assign(slots_.size(), 0.0);
    last_slope_.assign(slots_.size(), 0.0);
  }

  /// After cycle `cycle` (not converged): may move the plenum pressures in y.
  /// Returns true when it did, so the cycle-to-cycle flow change restarts.
  bool after_cycle(int cycle, const CycleBalance& c, double periodic_tol, Built& b,
                   std::vector<double>& y, const std::vector<double>& y_start, int& jumps) {
    for (std::size_t q = 0; q < slots_.size(); ++q) {
      const double a_now = c.accumulation[slots_[q]];
      drift_streak_[q] = (a_now > 0.0) == (drift_sign_[q] > 0.0) ? drift_streak_[q] + 1 : 1;
      drift_sign_[q] = a_now > 0.0 ? 1.0 : -1.0;
    }
    if (slots_.empty()) return false;
    if (probe_cycle_ >= 0 && cycle == probe_cycle_ + kProbeSettleCycles) {
      jump(c, b, y, y_start, jumps);
      last_jump_ = cycle;
      return true;
    }
    if (probe_cycle_ < 0 && cycle - last_jump_ >= kCyclesBetweenJumps &&
        c.fast_change < kSettledChamberChange && jumps < kMaxPlenumJumps &&
        drifting(c, periodic_tol, b.flow_scale)) {
      probe(c, b, y, y_start);
      probe_cycle_ = cycle;
      return true;
    }
    return false;
  }

 private:
  /// A slow drift keeps its sign cycle after cycle (noise does not).
  bool drifting(const CycleBalance& c, double periodic_tol, double fscale) const {
    bool any = false;
    for (std::size_t q = 0; q < slots_.size(); ++q)
      any = any || (drift_streak_[q] >= kDriftCycles &&
                    std::abs(c.accumulation[slots_[q]]) / fscale > periodic_tol);
    return any;
  }

  /// Perturb in the direction each plenum is drifting; once a slope is known, by
  /// a few times the expected distance to the root (the accumulation is not
  /// linear over 1% of P0 near zero flow).
  void probe(const CycleBalance& c, Built& b, std::vector<double>& y,
             const std::vector<double>& y_start) {
    const double p0 = b.net.gas().ambient_pressure;
    probe_p_.clear();
    probe_a_.clear();
    for (int i : slots_) {
      const double p_now = b.net.pressure(b.internal[i], 0.0, y.data());
      probe_p_.push_back(0.5 * (p_now + b.net.pressure(b.internal[i], 0.0, y_start.data())));
      probe_a_.push_back(c.accumulation[i]);
      double delta = kFirstProbe * p0;
      const std::size_t q = probe_p_.size() - 1;
      if (last_slope_[q] < 0.0)
        delta = std::clamp(kProbeOvershoot * std::abs(c.accumulation[i] / last_slope_[q]),
                           kSmallestProbe * p0, kFirstProbe * p0);
      b.net.set_pressure(b.internal[i], 0.0, p_now + (c.accumulation[i] > 0.0 ? 1.0 : -1.0) * delta,
                         y.data());
    }
  }

  /// The secant step on the accumulation A(P) measured at the probe and now.
  void jump(const CycleBalance& c, Built& b, std::vector<double>& y,
            const std::vector<double>& y_start, int& jumps) {
    const double p0 = b.net.gas().ambient_pressure;
    bool jumped = false;
    MICROCOMP_ASSERT(probe_p_.size() == slots_.size());  // a jump follows its probe
    for (std::size_t q = 0; q < slots_.size(); ++q) {
      const int i = slots_[q];
      const double p_b = 0.5 * (b.net.pressure(b.internal[i], 0.0, y.data()) +
                                b.net.pressure(b.internal[i], 0.0, y_start.data()));
      const double a_b = c.accumulation[i];
      const double slope = (a_b - probe_a_[q]) / (p_b - probe_p_[q]);
      if (slope < 0.0 && std::isfinite(slope)) {
        last_slope_[q] = slope;
        const double step = std::clamp(-a_b / slope, -kLargestJump * p0, kLargestJump * p0);
        const double p_now = b.net.pressure(b.internal[i], 0.0, y.data());
        b.net.set_pressure(b.internal[i], 0.0, std::max(p_now + step, kLowestPressure * p0),
                           y.data());
        jumped = true;
      }
    }
    if (jumped) ++jumps;
    std::fill(drift_streak_.begin(), drift_streak_.end(), 0);
    probe_cycle_ = -1;
  }

  std::vector<int> slots_;  // positions in Built::internal
  std::vector<int> drift_streak_;
  std::vector<double> drift_sign_, last_slope_;  // last_slope: dA/dP of the last secant
  int last_jump_ = 0;
  int probe_cycle_ = -1;  // cycle at which a probe perturbation was applied
  std::vector<double> probe_p_, probe_a_;
};

/// The last cycles of a solve, to say why it did not become periodic: a state
/// still drifting towards one (the budget was too small) differs from one that
/// never repeats (the cycle means scatter around a steady average: valves that
/// bounce differently each cycle, a chaotic or quasi-periodic response).
class CycleWindow {
 public:
  static constexpr std::size_t kCycles = 200;

  void add(const CycleBalance& c, std::size_t outlet_link, long impacts) {
    outlet_.push_back(c.netflow[outlet_link]);
    accumulation_.push_back(c.accumulation);
    through_.push_back(c.through);
    impacts_.push_back(impacts);
    if (outlet_.size() > kCycles) {
      outlet_.pop_front();
      accumulation_.pop_front();
      through_.pop_front();
      impacts_.pop_front();
    }
  }

  /// A full window of cycles whose means scatter far above the integration
  /// noise around a steady average, every node balanced: more cycles will not
  /// make it periodic.
  bool never_repeats(double flow_scale, const SolverOptions& options) const {
    if (outlet_.size() < kCycles) return false;
    const Statistics w = statistics(flow_scale);
    return !w.drifting && w.residual <= options.mass_balance_tolerance &&
           w.relative_sd > kAperiodicScatter * options.periodic_tolerance;
  }

  /// Why the last cycles are not periodic, for OperatingPoint::message.
  std::string diagnosis(double flow_scale, const SolverOptions& options) const {
    if (outlet_.size() < 20) return "";
    const Statistics w = statistics(flow_scale);
    std::ostringstream m;
    m.precision(3);
    if (w.drifting || w.residual > options.mass_balance_tolerance)
      m << "; still drifting: over the last " << w.cycles
        << " cycles the cycle-mean outlet flow moved by " << w.relative_drift
        << " of its mean and the nodes gain or lose up to " << w.residual
        << " of their through-flow on average (a larger max_cycles may reach the periodic state)";
    else
      m << "; the response never repeats: over the last " << w.cycles
        << " cycles the cycle-mean outlet flow scatters by " << w.relative_sd
        << " (relative sd) around " << w.mean
        << " kg/s without drift, every node balances on average (" << w.residual
        << " of its through-flow) and the valves hit their seats " << w.fewest_impacts << " to "
        << w.most_impacts
        << " times per cycle: a chaotic or quasi-periodic state, not periodic at 1 to "
        << options.subharmonic_orders << " drive periods";
    return m.str();
  }

 private:
  // Scatter of the cycle means, relative to periodic_tolerance, above which a
  // steady window is a state that never repeats rather than integration noise
  // (which the noise-floor path accepts at 100 rtol ~ 10x periodic_tolerance).
  static constexpr double kAperiodicScatter = 100.0;

  struct Statistics {
    std::size_t cycles = 0;
    double mean = 0.0, relative_sd = 0.0, relative_drift = 0.0;
    bool drifting = false;
    double residual = 0.0;  // largest window-mean |accumulation| / through-flow of a node
    long fewest_impacts = 0, most_impacts = 0;
  };

  Statistics statistics(double flow_scale) const {
    Statistics w;
    const std::size_t n = w.cycles = outlet_.size();
    // Halves of the window: a drift moves the mean from one to the other by
    // more than the scatter explains (3 standard errors of the difference).
    const std::size_t h = n / 2;
    double m1 = 0.0, m2 = 0.0, var = 0.0;
    for (std::size_t k = 0; k < h; ++k) m1 += outlet_[k] / double(h);
    for (std::size_t k = n - h; k < n; ++k) m2 += outlet_[k] / double(h);
    for (double q : outlet_) w.mean += q / double(n);
    for (double q : outlet_) var += (q - w.mean) * (q - w.mean) / double(n - 1);
    const double sd = std::sqrt(var), scale = std::max(std::abs(w.mean), 1e-6 * flow_scale);
    w.drifting = std::abs(m2 - m1) > 3.0 * sd * std::sqrt(2.0 / double(h)) + 1e-12 * flow_scale;
    w.relative_sd = sd / scale;
    w.relative_drift = std::abs(m2 - m1) / scale;
    // Averaged over the window, does any node still fill or empty?
    for (std::size_t i = 0; i < accumulation_.front().size(); ++i) {
      double acc = 0.0, through = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        acc += accumulation_[k][i];
        through += through_[k][i];
      }
      w.residual = std::max(w.residual, std::abs(acc) / through);
    }
    const auto [lo, hi] = std::minmax_element(impacts_.begin(), impacts_.end());
    w.fewest_impacts = *lo;
    w.most_impacts = *hi;
    return w;
  }

 private:
  std::deque<double> outlet_;
  std::deque<std::vector<double>> accumulation_, through_;
  std::deque<long> impacts_;
};

/// Message, warm-start state, Eq. 4-3 per chamber and the counters, once the
/// cycles are done.
void finish_periodic(const Built& b, const detail::Integrator& integ, const std::vector<double>& y,
                     int cycles, bool converged, bool noise_limited, double change,
                     double noise_tol, const SolverOptions& options, const std::string& diagnosis,
                     OperatingPoint& res) {
  res.cycles = cycles;
  res.converged = converged;
  std::ostringstream m;
  m.precision(3);
  if (converged)
    m << "periodic after " << cycles << " cycles (change " << change
      << " <= " << (noise_limited ? noise_tol : options.periodic_tolerance)
      << (noise_limited ? ": integration noise floor 100 rtol, held for 10 cycles)" : ")");
  else if (res.mass_residual > options.mass_balance_tolerance)
    m << "not periodic (in the last cycle a node gains or loses " << res.mass_residual
      << " of its through-flow, more than " << options.mass_balance_tolerance << "; change "
      << change << ")" << diagnosis;
  else
    m << "not periodic (change " << change << " > " << options.periodic_tolerance << ")"
      << diagnosis;
  res.message = m.str();
  // state at the end of the last cycle: the start of the next one (for a warm
  // start); for a periodic solution it equals the last cycle's start
  res.state = periodic_state_of(b, y);
  // Eq. 4-3 per chamber: (phi1+ - phi2-) / (phi2+ - phi1-)
  for (std::size_t j = 0; j < b.chamber_in.size(); ++j) {
    const ValveResult& vin = res.valves[b.chamber_in[j]];
    const ValveResult& vout = res.valves[b.chamber_out[j]];
    const double den = vout.forward_mass_flow - vin.reverse_mass_flow;
    res.rectification_efficiency.push_back(
        den > 0.0 ? (vin.forward_mass_flow - vout.reverse_mass_flow) / den : 0.0);
  }
  res.stats = integ.stats();
  for (std::size_t k = 0; k < b.net.links().size(); ++k) {
    res.stats.impacts += integ.events().impacts[k];
    res.stats.lift_offs += integ.events().lift_offs[k];
  }
}

/// Per-link difference of two event counters.
std::vector<long> counted_since(const std::vector<long>& now, const std::vector<long>& before) {
  std::vector<long> d(now.size());
  for (std::size_t k = 0; k < now.size(); ++k) d[k] = now[k] - before[k];
  return d;
}

/// Flows of a quasi-periodic state (stage drives with no common period): running
/// means over windows (SolverOptions::running_mean_window), each window's masses
/// kept so the two halves of the averaging time can be compared. The averaging
/// starts at window min_cycles and again after a plenum jump.
class RunningMean {
 public:
  RunningMean(const Built& b, const SolverOptions& o) : b_(b), o_(o) {}

  void restart() { windows_.clear(); }

  /// Adds a window (its record and balance); true once the means have converged.
  bool add(int cycle, const CycleRecord& rec, const CycleBalance& c) {
    if (cycle + 1 < o_.min_cycles) return false;
    windows_.push_back({rec.forward, rec.reverse, c.accumulation, c.through});
    const std::size_t n = windows_.size();
    if (n < 4 || (n & (n - 1)) != 0) return false;  // judged at 4, 8, 16, ... windows
    change_ = 0.0;
    const std::vector<double> first = net_means(0, n / 2), second = net_means(n / 2, n);
    for (std::size_t k = 0; k < first.size(); ++k)
      change_ = std::max(change_, std::abs(second[k] - first[k]) / b_.flow_scale);
    residual_ = 0.0;
    for (std::size_t i = 0; i < b_.internal.size(); ++i) {
      double accumulation = 0.0, through = 0.0;
      for (const Window& w : windows_) {
        accumulation += w.accumulation[i];
        through += w.through[i];
      }
      residual_ = std::max(residual_, std::abs(accumulation) / through);
    }
    return change_ <= o_.running_mean_tolerance && residual_ <= o_.mass_balance_tolerance;
  }

  /// The running means into `res` (flows, per valve; the rest stays the last
  /// window's) and its message.
  void report(bool converged, OperatingPoint& res) const {
    const std::size_t n = windows_.size(), nl = b_.net.links().size();
    if (n == 0) {
      res.message =
          "quasi-periodic, not converged: the stage drives share no period, and the budget "
          "ended before the running means started (min_cycles windows)";
      return;
    }
    const double time = n * b_.period;
    for (std::size_t k = 0; k < nl; ++k) {
      double forward = 0.0, reverse = 0.0;
      for (const Window& w : windows_) {
        forward += w.forward[k];
        reverse += w.reverse[k];
      }
      ValveResult& v = res.valves[k];
      v.forward_mass_flow = forward / time;
      v.reverse_mass_flow = reverse / time;
      v.net_mass_flow = (forward - reverse) / time;
    }
    res.inlet_mass_flow = res.valves.front().net_mass_flow;
    res.outlet_mass_flow = res.valves.back().net_mass_flow;
    res.averaging_time = time;
    res.cycle_change = change_;
    res.mass_residual = residual_;
    std::ostringstream m;
    m.precision(3);
    m << (converged ? "quasi-periodic: " : "quasi-periodic, not converged: ")
      << "the stage drives share no period, so the flows are running means over " << n
      << " windows of " << o_.running_mean_window << " strokes of stage 1 (" << time
      << " s); its two halves differ by " << change_ << " of the flow scale ("
      << (converged ? "<= " : "tolerance ") << o_.running_mean_tolerance
      << ") and the nodes balance to " << residual_ << " of their through-flow";
    res.message = m.str();
  }

 private:
  struct Window {
    std::vector<double> forward, reverse, accumulation, through;
  };
  std::vector<double> net_means(std::size_t from, std::size_t to) const {
    std::vector<double> net(b_.net.links().size(), 0.0);
    for (std::size_t j = from; j < to; ++j)
      for (std::size_t k = 0; k < net.size(); ++k)
        net[k] += (windows_[j].forward[k] - windows_[j].reverse[k]) / ((to - from) * b_.period);
    return net;
  }
  const Built& b_;
  const SolverOptions& o_;
  std::vector<Window> windows_;
  double change_ = std::numeric_limits<double>::infinity();
  double residual_ = std::numeric_limits<double>::infinity();
};

/// Cycles from warm_start (or rest) until periodic or options.max_cycles. With
/// stop_when_never_repeats, stops as soon as a full CycleWindow shows a state
/// that more cycles will not make periodic.
/// With quasi_periodic (drives with no common period, options.cycle_period the
/// window) the drives run on from window to window and RunningMean judges the
/// flows instead of the periodicity criterion.
OperatingPoint cycle_to_periodic(const Compressor& compressor, double back_pressure,
                                 const SolverOptions& options, const PeriodicState* warm_start,
                                 bool stop_when_never_repeats = false,
                                 bool quasi_periodic = false) {
  Built b = build(compressor, back_pressure, options);
  detail::Network& net = b.net;
  detail::Integrator integ(net, settings_for(options, b));
  const std::size_t nl = net.links().size(), ni = b.internal.size();
  const double p0 = compressor.gas.ambient_pressure;
  // the cycle-to-cycle change has a noise floor: integration errors, amplified by
  // the event timing of bouncing plates, scatter the cycle means by ~10-100 rtol
  const double noise_tol = kNoiseFloor * settings_for(options, b).relative_tolerance;
  const double periodic_tol = options.periodic_tolerance;
  int in_noise_band = 0;  // consecutive cycles with change below the noise floor
  bool noise_limited = false;

  std::vector<double> y = initial_state(b, compressor, warm_start);
  if (warm_start && warm_start->seated.size() == nl)
    for (std::size_t k = 0; k < nl; ++k) net.seated[k] = warm_start->seated[k];

  OperatingPoint res;
  res.back_pressure = back_pressure;
  res.pressure_ratio = (p0 + back_pressure) / p0;
  res.cycle_period = b.period;

  CycleRecord rec;
  CycleObserver observer(b, rec);
  PlenumAccelerator plenums(b);
  CycleWindow window;
  RunningMean running(b, options);
  std::vector<double> prev_net(nl, std::numeric_limits<double>::quiet_NaN());
  bool converged = false;
  double change = std::numeric_limits<double>::infinity();
  int cycle = 0;
  for (; cycle < options.max_cycles; ++cycle) {
    if (interrupt_requested())
      throw Interrupted("periodic solve at back pressure " + format_number(back_pressure) +
                        " Pa after " + std::to_string(cycle) + " cycles");
    const std::vector<double> y_start = y;
    std::vector<double> m_start(ni);
    for (std::size_t i = 0; i < ni; ++i) m_start[i] = net.mass(b.internal[i], 0.0, y.data());
    observer.start(y);
    const detail::Network::StoredEnergy stored_start = net.stored_energy(0.0, y.data());
    const std::vector<long> impacts_before = integ.events().impacts;
    const std::vector<long> stops_before = integ.events().stop_impacts;
    integ.run(0.0, b.period, y, rec.forward, rec.reverse, std::ref(observer),
              "cycle " + std::to_string(cycle + 1) + " of max " +
                  std::to_string(options.max_cycles) + ", back pressure " +
                  format_number(back_pressure) + " Pa");
    const CycleBalance balance = balance_cycle(b, rec, y, y_start, m_start, prev_net, options);
    change = balance.change;
    prev_net = balance.netflow;
    const auto impacts = counted_since(integ.events().impacts, impacts_before);
    store_cycle(b, rec, balance, impacts, counted_since(integ.events().stop_impacts, stops_before),
                integ, stored_start, net.stored_energy(b.period, y.data()), res);
    window.add(balance, nl - 1, std::accumulate(impacts.begin(), impacts.end(), 0L));
    if (quasi_periodic) {
      net.shift_drive_time(b.period);  // the next window continues the drives
      if (running.add(cycle, rec, balance)) {
        converged = true;
        ++cycle;
        break;
      }
      if (options.accelerate_plenums &&
          plenums.after_cycle(cycle, balance, periodic_tol, b, y, y_start, res.plenum_jumps))
        running.restart();
      continue;
    }

    in_noise_band = change <= noise_tol ? in_noise_band + 1 : 0;
    // However small the change per cycle, a node that still gains (or loses) gas
    // against its through-flow is not periodic yet.
    if (cycle + 1 >= options.min_cycles &&
        balance.mass_residual <= options.mass_balance_tolerance &&
        (change <= periodic_tol || in_noise_band >= kNoiseCycles)) {
      noise_limited = change > periodic_tol;
      converged = true;
      ++cycle;
      break;
    }
    if (stop_when_never_repeats && window.never_repeats(b.flow_scale, options)) {
      ++cycle;
      break;
    }
    if (options.accelerate_plenums &&
        plenums.after_cycle(cycle, balance, periodic_tol, b, y, y_start, res.plenum_jumps))
      prev_net.assign(nl, std::numeric_limits<double>::quiet_NaN());
  }
  if (quasi_periodic) running.report(converged, res);  // before Eq. 4-3 reads the valves
  const std::string message = res.message;
  finish_periodic(
      b, integ, y, cycle, converged, noise_limited, change, noise_tol, options,
      converged || quasi_periodic ? std::string() : window.diagnosis(b.flow_scale, options), res);
  if (quasi_periodic) {
    res.message = message;
    res.cycles = cycle * options.running_mean_window;  // strokes of stage 1
  }
  return res;
}

}  // namespace

OperatingPoint solve_periodic(const Compressor& compressor, double back_pressure,
                              const SolverOptions& options, const PeriodicState* warm_start) {
  compressor.validate();
  options.validate();
  MICROCOMP_REQUIRE(
      std::isfinite(back_pressure) && compressor.gas.ambient_pressure + back_pressure > 0.0,
      "back_pressure",
      "must give a positive absolute outlet pressure, got " + format_number(back_pressure) + " Pa");
  if (options.cycle_period <= 0.0 && !find_common_period(compressor.stages)) {
    SolverOptions o = options;
    o.cycle_period = options.running_mean_window / compressor.stages.front().frequency;
    return cycle_to_periodic(compressor, back_pressure, o, warm_start, false, true);
  }
  if (options.cycle_period > 0.0 || options.subharmonic_orders <= 1 ||
      options.max_cycles <= kSubharmonicProbe)
    return cycle_to_periodic(compressor, back_pressure, options, warm_start);
  // Bouncing plates can lock into a response that repeats only every k drive
  // periods. Try the drive period first; if it does not settle within the probe
  // budget, try k = 2, 3, ... periods from where it got to, then carry on with the
  // drive period for the rest of the budget. Deterministic; cycles are summed.
  SolverOptions o = options;
  o.max_cycles = kSubharmonicProbe;
  OperatingPoint r = cycle_to_periodic(compressor, back_pressure, o, warm_start);
  if (r.converged) return r;
  const double t1 = common_period(compressor.stages);
  int used = r.cycles;
  SolverStats stats = r.stats;
  for (int k = 2; k <= options.subharmonic_orders; ++k) {
    SolverOptions ok = options;
    ok.cycle_period = k * t1;
    ok.max_cycles = std::max(kSubharmonicProbe / k, options.min_cycles);
    OperatingPoint rk = cycle_to_periodic(compressor, back_pressure, ok, &r.state);
    used += rk.cycles * k;
    stats += rk.stats;
    if (rk.converged) {
      rk.cycles = used;
      rk.stats = stats;
      rk.message += " (subharmonic: period " + std::to_string(k) + " x the drive period)";
      return rk;
    }
  }
  o.max_cycles = std::max(options.max_cycles - used, options.min_cycles);
  // By now the drive period and its multiples have had hundreds of cycles each:
  // a state whose cycle means scatter steadily will not become periodic.
  OperatingPoint rest = cycle_to_periodic(compressor, back_pressure, o, &r.state, true);
  rest.cycles += used;
  rest.stats += stats;
  return rest;
}

Trace simulate(const Compressor& compressor, double back_pressure, const SolverOptions& options,
               const TraceOptions& trace) {
  compressor.validate();
  options.validate();
  MICROCOMP_REQUIRE(trace.cycles >= 1, "trace.cycles",
                    "must be >= 1, got " + std::to_string(trace.cycles));
  MICROCOMP_REQUIRE(trace.samples_per_cycle >= 2, "trace.samples_per_cycle",
                    "must be >= 2, got " + std::to_string(trace.samples_per_cycle));
  Trace out;
  const PeriodicState* warm = trace.from_periodic_state ? nullptr : trace.initial_state;
  SolverOptions o = options;
  if (trace.from_periodic_state) {
    out.periodic = solve_periodic(compressor, back_pressure, options);
    warm = &out.periodic.state;
    o.cycle_period = out.periodic.cycle_period;  // a subharmonic period if one was found
  }
  Built b = build(compressor, back_pressure, o);
  detail::Network& net = b.net;
  detail::Integrator integ(net, settings_for(o, b));
  std::vector<double> y = initial_state(b, compressor, warm);
  if (warm)
    for (std::size_t k = 0; k < net.links().size(); ++k) net.seated[k] = warm->seated[k];
  const auto& nodes = net.nodes();
  const auto& links = net.links();
  const std::size_t ni = b.internal.size(), nl = links.size();
  for (int idx : b.internal) out.node_names.push_back(nodes[idx].name);
  out.node_pressures.assign(ni, {});
  out.node_volumes.assign(ni, {});
  out.drive_voltages.assign(ni, {});
  out.valve_lifts.assign(nl, {});
  out.valve_mass_flows.assign(nl, {});
  const double period = b.period;
  // quasi-periodic drives: the solve ended with the drives moved on by its
  // windows; the trace continues from there, window after window
  const bool quasi_periodic = trace.from_periodic_state && out.periodic.averaging_time > 0.0;
  if (quasi_periodic)
    net.shift_drive_time(period * (out.periodic.cycles / options.running_mean_window));
  const int ns = trace.samples_per_cycle;
  std::vector<double> ys(y.size());
  auto record = [&](double ts, double tcycle, const double* state) {
    out.time.push_back(ts);
    for (std::size_t i = 0; i < ni; ++i) {
      const double p = net.pressure(b.internal[i], tcycle, state);
      out.node_pressures[i].push_back(p);
      out.node_volumes[i].push_back(net.volume(b.internal[i], tcycle, p, state));
      const detail::Node& n = nodes[b.internal[i]];
      out.drive_voltages[i].push_back(n.kind == detail::Node::Kind::chamber &&
                                              n.stage.stroke_model != StrokeModel::constant
                                          ? n.stage.drive_voltage(tcycle)
                                          : 0.0);
    }
    for (std::size_t k = 0; k < nl; ++k) {
      out.valve_lifts[k].push_back(net.lift(int(k), state));
      out.valve_mass_flows[k].push_back(net.flow(int(k), tcycle, state));
    }
  };
  std::vector<double> fw, rv;
  for (int c = 0; c < trace.cycles; ++c) {
    int next = 0;  // next sample index within the cycle
    if (c == 0) {
      record(0.0, 0.0, y.data());
      next = 1;
    } else {
      next = 1;  // sample 0 of this cycle = last sample of the previous one
    }
    auto observer = [&](double ta, double tb, const double*) {
      while (next <= ns) {
        const double ts = period * next / ns;
        if (ts > tb + 1e-15 * period) break;
        if (ts < ta) {
          ++next;
          continue;
        }
        integ.interpolate(std::min(ts, tb), ys.data());
        record(c * period + ts, ts, ys.data());
        ++next;
      }
    };
    integ.run(0.0, period, y, fw, rv, observer, "trace cycle " + std::to_string(c + 1));
    if (quasi_periodic) net.shift_drive_time(period);
  }
  out.stats = integ.stats();
  for (std::size_t k = 0; k < nl; ++k) {
    out.stats.impacts += integ.events().impacts[k];
    out.stats.lift_offs += integ.events().lift_offs[k];
  }
  return out;
}

}  // namespace microcomp::lumped
