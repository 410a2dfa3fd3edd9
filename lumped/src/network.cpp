#include "network.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "microcomp/physics/radial_gap.hpp"

namespace microcomp::lumped::detail {
namespace {

constexpr double kPi = std::numbers::pi;

/// sqrt(|dp|) sign(dp), smoothed below the regularisation pressure:
/// dp / (dp^2 + p_r^2)^(1/4) (finite slope at dp = 0; 0.25% low at 10 p_r).
double signed_root(double dp, double rp) { return dp / std::sqrt(std::sqrt(dp * dp + rp * rp)); }

}  // namespace

Network::Network(Gas gas, double regularization_pressure, bool mass_states)
    : gas_(std::move(gas)), rp_(regularization_pressure), mass_states_(mass_states) {}

double Network::pressure_from_mass(const Node& n, double t, double m, const double* y) const {
  // Eq. 4-8/4-9: m = rho0 (P/P0)^(1/n) V  =>  P = P0 (m/(rho0 V))^n
  const double n_poly = gas_.polytropic_index;
  const auto from_volume = [&](double v) {
    return gas_.ambient_pressure * std::pow(m / (gas_.density * v), n_poly);
  };
  if (n.kind == Node::Kind::plenum) return from_volume(n.volume);
  if (n.dynamic()) return from_volume(volume(int(&n - nodes_.data()), t, 0.0, y));
  const Stage& s = n.stage;
  // constant stroke, or no pressure compliance: V = V(t) does not depend on P
  double p = from_volume(s.volume(t, s.reference_pressure));
  if (s.stroke_model == StrokeModel::constant || s.pressure_compliance == 0.0) return p;
  // diaphragm compliance: V depends on P; Newton on g(P) = rho(P) V(t, P) - m
  // (g increasing in P, convex enough that Newton from this start converges)
  for (int it = 0; it < 50; ++it) {
    const double rho = gas_.density_at(p);
    const double v = s.volume(t, p);
    const double g = rho * v - m;
    const double dg = rho / (n_poly * p) * v + rho * s.pressure_compliance;
    const double step = g / dg;
    p = std::max(p - step, 0.5 * p);
    if (std::abs(step) <= 1e-14 * p) break;
  }
  return p;
}

void Network::set_pressure(int node, double t, double p, double* y) const {
  const Node& n = nodes_[node];
  y[n.state] = mass_states_ ? gas_.density_at(p) * volume(node, t, p, y) : p;
}

double Network::state_scale(int node) const {
  const Node& n = nodes_[node];
  if (!mass_states_) return gas_.ambient_pressure;
  double v = n.volume;
  if (n.kind == Node::Kind::chamber)
    v = n.stage.dead_volume +
        (n.stage.stroke_model == StrokeModel::constant
             ? n.stage.stroke_volume
             : 2.0 *
                   std::abs(n.dynamic() ? n.stage.modal_electrical_compliance()
                                        : n.stage.electrical_compliance) *
                   n.stage.drive_amplitude);
  return gas_.density * v;
}

int Network::add_reservoir(const std::string& name, double pressure, double sine_amplitude,
                           double sine_frequency) {
  Node n;
  n.kind = Node::Kind::reservoir;
  n.name = name;
  n.base_pressure = pressure;
  n.sine_amplitude = sine_amplitude;
  n.sine_frequency = sine_frequency;
  nodes_.push_back(n);
  return static_cast<int>(nodes_.size()) - 1;
}

int Network::add_chamber(const std::string& name, const Stage& stage) {
  Node n;
  n.kind = Node::Kind::chamber;
  n.name = name;
  n.stage = stage;
  n.state = n_states_++;
  if (stage.stroke_model == StrokeModel::dynamic) {
    n.mode_state = n_states_;
    n_states_ += 2 * static_cast<int>(stage.diaphragm_modes.size());
    n.rest_volume = stage.rest_volume();
    dynamic_chambers_.push_back(static_cast<int>(nodes_.size()));
  }
  nodes_.push_back(n);
  return static_cast<int>(nodes_.size()) - 1;
}

int Network::add_plenum(const std::string& name, double volume) {
  Node n;
  n.kind = Node::Kind::plenum;
  n.name = name;
  n.volume = volume;
  n.state = n_states_++;
  nodes_.push_back(n);
  return static_cast<int>(nodes_.size()) - 1;
}

int Network::add_link(const Valve& valve, int up, int down) {
  Link l;
  l.valve = valve;
  l.up = up;
  l.down = down;
  l.damping = valve.damping();
  l.open_area = valve.ideal_open_area > 0.0
                    ? valve.ideal_open_area
                    : kPi * valve.orifice_diameter * valve.orifice_diameter / 4.0;
  if (valve.response == ValveResponse::dynamic) {
    l.state = n_states_;
    n_states_ += 2;
    ++n_dynamic_;
  }
  links_.push_back(l);
  seated.push_back(valve.initial_gap > 0.0 ? 0 : 1);  // a plate with a rest gap starts open
  return static_cast<int>(links_.size()) - 1;
}

double Network::pressure(int node, double t, const double* y) const {
  const Node& n = nodes_[node];
  if (n.kind != Node::Kind::reservoir)
    return mass_states_ ? pressure_from_mass(n, t, y[n.state], y) : y[n.state];
  double p = n.base_pressure;
  if (n.sine_amplitude != 0.0 && n.sine_frequency > 0.0)
    p += n.sine_amplitude * std::sin(2.0 * kPi * n.sine_frequency * t);
  return p;
}

double Network::volume(int node, double t, double p, const double* y) const {
  const Node& n = nodes_[node];
  if (n.kind == Node::Kind::plenum) return n.volume;
  if (n.kind != Node::Kind::chamber) return 0.0;
  if (!n.dynamic()) return n.stage.volume(t, p);
  double v = n.rest_volume;  // V = V_rest + sum Gamma_k q_k
  const auto& modes = n.stage.diaphragm_modes;
  for (std::size_t k = 0; k < modes.size(); ++k)
    v += modes[k].volume_per_coordinate * y[n.mode_state + 2 * k];
  return v;
}

double Network::volume_rate(int node, const double* y) const {
  const Node& n = nodes_[node];
  double dv = 0.0;
  const auto& modes = n.stage.diaphragm_modes;
  for (std::size_t k = 0; k < modes.size(); ++k)
    dv += modes[k].volume_per_coordinate * y[n.mode_state + 2 * k + 1];
  return dv;
}

void Network::work_rates(int node, double t, const double* y, double* rates) const {
  const Node& n = nodes_[node];
  const Stage& s = n.stage;
  const double u = s.drive_voltage(t);
  double drive = 0.0, damping = 0.0, charge = 0.0;
  for (std::size_t k = 0; k < s.diaphragm_modes.size(); ++k) {
    const DiaphragmMode& m = s.diaphragm_modes[k];
    const double q = y[n.mode_state + 2 * k], qd = y[n.mode_state + 2 * k + 1];
    drive += u * m.force_per_volt * qd;
    damping += 2.0 * m.damping_ratio * std::sqrt(m.modal_stiffness * m.modal_mass) * qd * qd;
    charge += u * m.force_per_volt * q;
  }
  rates[0] = drive;
  rates[1] = damping;
  // the plate compresses the gas: -(P - P_ref) dV/dt (P_ref acts on its other face)
  rates[2] = -(pressure(node, t, y) - s.reference_pressure) * volume_rate(node, y);
  rates[3] = charge;
}

void Network::valve_energy_rates(int link, double t, const double* y, double* rates) const {
  const Link& l = links_[link];
  const double p_up = pressure(l.up, t, y), p_dn = pressure(l.down, t, y);
  const double m = flow_between(link, p_up, p_dn, y);
  const double h_up = gas_.polytropic_head(p_up), h_dn = gas_.polytropic_head(p_dn);
  rates[0] = m * (h_up - h_dn);
  rates[1] = 0.0;
  if (nodes_[l.down].kind == Node::Kind::reservoir) rates[1] += m * h_dn;
  if (nodes_[l.up].kind == Node::Kind::reservoir) rates[1] -= m * h_up;
  const bool moving = l.state >= 0 && !seated[link];
  const double zd = moving ? y[l.state + 1] : 0.0;
  // the force of Eq. 4-18/4-19, C_d A_v (P_up - P_down), on the moving plate
  rates[2] = l.valve.discharge_coefficient * l.valve.face_area * (p_up - p_dn) * zd;
  rates[3] = l.damping * zd * zd;
}

Network::StoredEnergy Network::stored_energy(double t, const double* y) const {
  StoredEnergy e;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    if (n.state < 0) continue;
    const int node = static_cast<int>(i);
    const double p = pressure(node, t, y);
    const double v = volume(node, t, p, y);
    const double p_ref = n.kind == Node::Kind::chamber ? n.stage.reference_pressure : 0.0;
    e.gas_and_diaphragms += gas_.density_at(p) * v * gas_.polytropic_head(p) - (p - p_ref) * v;
    if (!n.dynamic()) continue;
    for (std::size_t k = 0; k < n.stage.diaphragm_modes.size(); ++k) {
      const DiaphragmMode& m = n.stage.diaphragm_modes[k];
      const double q = y[n.mode_state + 2 * k], qd = y[n.mode_state + 2 * k + 1];
      e.gas_and_diaphragms += 0.5 * (m.modal_mass * qd * qd + m.modal_stiffness * q * q);
    }
  }
  for (const Link& l : links_) {
    if (l.state < 0) continue;
    const double z = y[l.state] - l.valve.initial_gap, zd = y[l.state + 1];
    e.plates += 0.5 * (l.valve.effective_mass * zd * zd + l.valve.stiffness * z * z);
  }
  return e;
}

void Network::shift_drive_time(double dt) {
  for (Node& n : nodes_)
    if (n.kind == Node::Kind::chamber) {
      const double cycles = n.stage.frequency * dt;
      n.stage.phase =
          std::fmod(n.stage.phase + 2.0 * kPi * (cycles - std::floor(cycles)), 2.0 * kPi);
    }
}

double Network::motional_current(int node, const double* y) const {
  const Node& n = nodes_[node];
  double i = 0.0;
  for (std::size_t k = 0; k < n.stage.diaphragm_modes.size(); ++k)
    i += n.stage.diaphragm_modes[k].force_per_volt * y[n.mode_state + 2 * k + 1];
  return i;
}

void Network::set_harmonic_diaphragms(double t, double* y) const {
  for (int node : dynamic_chambers_) {
    const Node& n = nodes_[node];
    const Stage& s = n.stage;
    const double omega = 2.0 * kPi * s.frequency;
    // the chamber gas at rest as a spring on the plate: C_gas = V_rest / (n P0)
    const double c_gas = n.rest_volume / (gas_.polytropic_index * gas_.ambient_pressure);
    const double theta = omega * t + s.phase;
    for (std::size_t k = 0; k < s.diaphragm_modes.size(); ++k) {
      const DiaphragmMode& m = s.diaphragm_modes[k];
      const double gamma = m.volume_per_coordinate;
      const double c = 2.0 * m.damping_ratio * std::sqrt(m.modal_stiffness * m.modal_mass);
      // m q'' + c q' + k_eff q = -theta U_a cos(theta): q = A cos(theta - lag)
      const double re = m.modal_stiffness + gamma * gamma / c_gas - m.modal_mass * omega * omega;
      const double im = c * omega;
      const double amplitude = -m.force_per_volt * s.drive_amplitude / std::hypot(re, im);
      const double lag = std::atan2(im, re);
      y[n.mode_state + 2 * k] = amplitude * std::cos(theta - lag);
      y[n.mode_state + 2 * k + 1] = -amplitude * omega * std::sin(theta - lag);
    }
  }
}

double Network::mass(int node, double t, const double* y) const {
  const double p = pressure(node, t, y);
  return gas_.density_at(p) * volume(node, t, p, y);  // Eq. 4-8
}

double Network::force(int link, double t, const double* y) const {
  const Link& l = links_[link];
  // Eq. 4-18/4-19: C_d A_v (P_up - P_down)
  return l.valve.discharge_coefficient * l.valve.face_area *
         (pressure(l.up, t, y) - pressure(l.down, t, y));
}

double Network::lift(int link, const double* y) const {
  const Link& l = links_[link];
  if (l.state < 0) return 0.0;
  return std::max(y[l.state], 0.0);
}

double Network::flow(int link, double t, const double* y) const {
  const Link& l = links_[link];
  return flow_between(link, pressure(l.up, t, y), pressure(l.down, t, y), y);
}

double Network::flow_between(int link, double p_up, double p_dn, const double* y) const {
  const Link& l = links_[link];
  const Valve& v = l.valve;
  const double dp = p_up - p_dn;
  // upstream density: the side the gas comes from (Eq. 4-12..4-15)
  const double rho_up = gas_.density_at(dp >= 0.0 ? p_up : p_dn);
  if (v.response == ValveResponse::ideal) {
    if (dp > 0.0)
      return v.flow_coefficient * l.open_area * std::sqrt(2.0 * rho_up) * signed_root(dp, rp_);
    return v.reverse_leak_coefficient * dp;  // sealed-reverse leak (Eq. 5-1)
  }
  if (seated[link]) return dp < 0.0 ? v.reverse_leak_coefficient * dp : 0.0;  // Eq. 5-2/5-3
  const double z = std::max(y[l.state], 0.0);
  if (z <= 0.0) return 0.0;
  if (v.flow_model == ValveFlowModel::bernoulli) {
    return physics::curtain_mass_flow(v.flow_coefficient, v.orifice_diameter, z, rho_up,
                                      signed_root(dp, rp_));  // Eq. 4-12..4-17
  }
  const double sign = dp >= 0.0 ? 1.0 : -1.0;
  if (v.flow_model == ValveFlowModel::flow_table)
    return sign * rho_up * v.flow_table.volume_flow(z, std::abs(dp), rho_up, gas_.viscosity);
  // Eq. 3-14 solved for Q: dp = a Q + b Q^2 (see Valve in compressor.hpp)
  double xi1 = v.xi1, xi2 = v.xi2;
  if (v.flow_model == ValveFlowModel::loss_table) {
    const auto& tab = v.loss_table;
    if (z <= tab.front().gap) {
      xi1 = tab.front().xi1;
      xi2 = tab.front().xi2;
    } else if (z >= tab.back().gap) {
      xi1 = tab.back().xi1;
      xi2 = tab.back().xi2;
    } else {
      auto it = std::upper_bound(tab.begin(), tab.end(), z,
                                 [](double h, const LossFactorPoint& p) { return h < p.gap; });
      MICROCOMP_ASSERT(it != tab.begin() && it != tab.end());  // z is inside the table here
      const LossFactorPoint& b = *it;
      const LossFactorPoint& a = *(it - 1);
      const double w = (z - a.gap) / (b.gap - a.gap);
      xi1 = a.xi1 + w * (b.xi1 - a.xi1);
      xi2 = a.xi2 + w * (b.xi2 - a.xi2);
    }
  }
  const physics::RadialGapGeometry gap{v.inner_radius, v.outer_radius};
  const double a = xi1 * physics::viscous_coefficient(gap, gas_.viscosity, z);
  const double b = xi2 * physics::inertial_coefficient(gap, rho_up, z);
  const double q = physics::quadratic_loss_flow(a, b, std::abs(dp));
  return sign * rho_up * q;
}

void Network::rhs(double t, const double* y, double* ydot) const {
  const double n_poly = gas_.polytropic_index;
  std::fill(ydot, ydot + n_states_, 0.0);
  // net mass inflow per internal node, accumulated into ydot slots first
  for (std::size_t k = 0; k < links_.size(); ++k) {
    const Link& l = links_[k];
    const double m = flow(static_cast<int>(k), t, y);
    if (nodes_[l.up].state >= 0) ydot[nodes_[l.up].state] -= m;
    if (nodes_[l.down].state >= 0) ydot[nodes_[l.down].state] += m;
    if (l.state >= 0) {
      if (seated[k]) {
        ydot[l.state] = 0.0;
        ydot[l.state + 1] = 0.0;
      } else {
        const double z = y[l.state], zd = y[l.state + 1];
        ydot[l.state] = zd;
        // Eq. 4-18 about the rest gap h0: m_v z'' = C_d A_v dP - c z' - k_v (z - h0)
        ydot[l.state + 1] = (force(static_cast<int>(k), t, y) - l.damping * zd -
                             l.valve.stiffness * (z - l.valve.initial_gap)) /
                            l.valve.effective_mass;
      }
    }
  }
  for (const Node& node : nodes_) {
    if (node.state < 0) continue;
    if (node.dynamic()) diaphragm_rhs(node, t, y, ydot);
    const double net = ydot[node.state];
    if (mass_states_) continue;  // Eq. 4-7: dm/dt = m_in - m_out (already in ydot)
    const double p = y[node.state];
    const double rho = gas_.density_at(p);
    if (node.kind == Node::Kind::plenum) {
      ydot[node.state] = n_poly * p / (rho * node.volume) * net;  // Eq. 4-22/4-23
      continue;
    }
    const Stage& s = node.stage;
    const int index = int(&node - nodes_.data());
    const double v = volume(index, t, p, y);
    double dv_drive = 0.0, compliance = 0.0;
    if (node.dynamic()) {
      dv_drive = volume_rate(index, y);
    } else {
      const double omega = 2.0 * kPi * s.frequency;
      const double theta = omega * t + s.phase;
      if (s.stroke_model == StrokeModel::constant) {
        dv_drive = 0.5 * s.stroke_volume * omega * std::sin(theta);  // d/dt of Eq. 4-11
      } else {
        dv_drive = s.electrical_compliance * s.drive_amplitude * omega * std::sin(theta);
        compliance = s.pressure_compliance;
      }
    }
    // Eq. 4-10 with V = V_drive(t) + C_P (P - P_ref):
    // dP/dt (1 + n P C_P / V) = -n P/V dV_drive/dt + n P/(rho V) (m_in - m_out)
    ydot[node.state] = (n_poly * p / (rho * v) * net - n_poly * p / v * dv_drive) /
                       (1.0 + n_poly * p * compliance / v);
  }
}

void Network::diaphragm_rhs(const Node& node, double t, const double* y, double* ydot) const {
  const Stage& s = node.stage;
  const double u = s.drive_voltage(t);
  const double load = pressure(int(&node - nodes_.data()), t, y) - s.reference_pressure;
  for (std::size_t k = 0; k < s.diaphragm_modes.size(); ++k) {
    const DiaphragmMode& m = s.diaphragm_modes[k];
    const int i = node.mode_state + 2 * static_cast<int>(k);
    const double c = 2.0 * m.damping_ratio * std::sqrt(m.modal_stiffness * m.modal_mass);
    // m q'' + c q' + k q = theta U(t) + Gamma (P - P_ref)
    ydot[i] = y[i + 1];
    ydot[i + 1] = (m.force_per_volt * u + m.volume_per_coordinate * load - c * y[i + 1] -
                   m.modal_stiffness * y[i]) /
                  m.modal_mass;
  }
}

void Network::roots(double t, const double* y, double* g) const {
  int k = 0;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const Link& l = links_[i];
    if (l.state < 0) continue;
    // seated: lift-off when the force exceeds what holds it down (a root exactly
    // at the restart time would not be reported, so the threshold is slightly
    // positive); free: the seat at z = 0 and the stop at z = lift_stop
    g[k++] = seated[i] ? unseating_force(static_cast<int>(i), t, y) : y[l.state];
    g[k++] = !seated[i] && l.valve.lift_stop > 0.0 ? l.valve.lift_stop - y[l.state] : 1.0;
  }
}

double Network::unseating_force(int link, double t, const double* y) const {
  // pressure plus the spring's pull towards the rest gap, k_v h0, less the threshold
  const Link& l = links_[link];
  return force(link, t, y) + l.valve.stiffness * l.valve.initial_gap - lift_force(link);
}

std::vector<int> Network::root_directions() const {
  std::vector<int> d;
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].state >= 0) {
      d.push_back(seated[i] ? +1 : -1);
      d.push_back(-1);  // stop: lift_stop - z falls through zero
    }
  return d;
}

void Network::settle_modes(double t, std::vector<double>& y) {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const Link& l = links_[i];
    if (l.state < 0) continue;
    if (y[l.state] <= 0.0 && y[l.state + 1] <= 0.0) {
      y[l.state] = 0.0;
      y[l.state + 1] = 0.0;
      seated[i] = unseating_force(static_cast<int>(i), t, y.data()) > 0.0 ? 0 : 1;
    } else {
      seated[i] = 0;
    }
  }
}

std::string Network::describe_state(double t, const double* y) const {
  std::ostringstream s;
  s.precision(8);
  s << "t = " << t << " s";
  for (const Node& n : nodes_)
    if (n.state >= 0)
      s << ", P[" << n.name << "] = " << pressure(int(&n - nodes_.data()), t, y) << " Pa";
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].state >= 0)
      s << ", z[valve" << i << "] = " << y[links_[i].state] << " m, z'[valve" << i
        << "] = " << y[links_[i].state + 1] << " m/s" << (seated[i] ? " (seated)" : "");
  return s.str();
}

// ---------------------------------------------------------------------------

struct Integrator::Impl {
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  N_Vector atol = nullptr;
  N_Vector yq = nullptr;  // work quadratures (CVODES: outside the Newton system)
  N_Vector atolq = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  bool initialized = false;
  std::string last_error;
  Network* net = nullptr;
  int n = 0;   // network states
  int nq = 0;  // quadrature states appended: forward, reverse mass per link
  // CVODES quadratures: Network::kWorkRates per dynamic chamber, then
  // Network::kValveEnergyRates per valve (only with a dynamic chamber)
  int nw = 0;
  bool valve_energy = false;  // the valve block is integrated
  mutable std::vector<double> dky_buffer;

  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (a) SUNMatDestroy(a);
    if (y) N_VDestroy(y);
    if (atol) N_VDestroy(atol);
    if (yq) N_VDestroy(yq);
    if (atolq) N_VDestroy(atolq);
    if (ctx) SUNContext_Free(&ctx);
  }

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    const double* yy = N_VGetArrayPointer(y);
    for (const Node& nd : self->net->nodes())
      if (nd.state >= 0 && !(yy[nd.state] > 0.0)) return 1;  // recoverable: P <= 0 or NaN
    double* yd = N_VGetArrayPointer(ydot);
    self->net->rhs(t, yy, yd);
    // cumulative forward and reverse mass through each link, in the BDF system
    // itself: with mass states, sum(m) + the integrated flows is a linear
    // invariant that BDF keeps to round-off
    double* q = yd + self->n;
    for (std::size_t k = 0; k < self->net->links().size(); ++k) {
      const double m = self->net->flow(static_cast<int>(k), t, yy);
      q[2 * k] = std::max(m, 0.0);
      q[2 * k + 1] = std::max(-m, 0.0);
    }
    for (int i = 0; i < self->n + self->nq; ++i)
      if (!std::isfinite(yd[i])) return 1;
    return 0;
  }
  /// The work rates of each dynamic chamber's diaphragm: CVODES quadratures,
  /// outside the Newton system (they feed nothing back).
  static int work_rhs(sunrealtype t, N_Vector y, N_Vector wdot, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    const double* yy = N_VGetArrayPointer(y);
    double* w = N_VGetArrayPointer(wdot);
    for (int node : self->net->dynamic_chambers()) {
      self->net->work_rates(node, t, yy, w);
      w += Network::kWorkRates;
    }
    if (self->valve_energy)
      for (std::size_t k = 0; k < self->net->links().size(); ++k) {
        self->net->valve_energy_rates(static_cast<int>(k), t, yy, w);
        w += Network::kValveEnergyRates;
      }
    for (int i = 0; i < self->nw; ++i)
      if (!std::isfinite(N_VGetArrayPointer(wdot)[i])) return 1;
    return 0;
  }
  static int root(sunrealtype t, N_Vector y, sunrealtype* g, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    self->net->roots(t, N_VGetArrayPointer(y), g);
    return 0;
  }
  static void err(int, const char*, const char* function, char* msg, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    self->last_error = std::string(function) + ": " + msg;
  }
};

namespace {
void check(int flag, const char* call) {
  if (flag < 0)
    throw SolverError(std::string("CVODE setup call ") + call + " failed",
                      "flag " + std::to_string(flag));
}
/// Absolute tolerances of a diaphragm's modal states: the coordinate of its
/// static deflection at the drive amplitude, floored at the coordinate that
/// changes the chamber volume by 1e-3 of its rest volume (a drive of 0 V).
void set_modal_tolerances(const Node& nd, double rtol, double* at) {
  const Stage& s = nd.stage;
  for (std::size_t k = 0; k < s.diaphragm_modes.size(); ++k) {
    const DiaphragmMode& mode = s.diaphragm_modes[k];
    const double driven = std::abs(mode.force_per_volt) * s.drive_amplitude / mode.modal_stiffness;
    const double gamma = std::abs(mode.volume_per_coordinate);
    const double floor = gamma > 0.0 ? 1e-3 * nd.rest_volume / gamma : driven;
    const double q = std::max(driven, floor) > 0.0 ? std::max(driven, floor) : 1.0;
    const double omega = std::sqrt(mode.modal_stiffness / mode.modal_mass);
    at[nd.mode_state + 2 * k] = rtol * q;
    at[nd.mode_state + 2 * k + 1] = rtol * q * omega;
  }
}
}  // namespace

Integrator::Integrator(Network& network, const IntegratorSettings& settings)
    : impl_(std::make_unique<Impl>()), net_(network), settings_(settings) {
  Impl& m = *impl_;
  m.net = &net_;
  m.n = net_.state_size();
  m.nq = 2 * static_cast<int>(net_.links().size());
  const std::size_t nl = net_.links().size();
  const std::size_t n_dynamic = net_.dynamic_chambers().size();
  work_.assign(Network::kWorkRates * n_dynamic, 0.0);
  valve_energy_.assign(n_dynamic > 0 ? Network::kValveEnergyRates * nl : 0, 0.0);
  impact_losses_.assign(nl, 0.0);
  m.nw = static_cast<int>(work_.size() + valve_energy_.size());
  m.valve_energy = !valve_energy_.empty();
  events_.impacts.assign(nl, 0);
  events_.lift_offs.assign(nl, 0);
  events_.stop_impacts.assign(nl, 0);
  events_.impact_times.assign(nl, {});
  if (m.n == 0) return;  // reservoirs only with ideal valves: nothing to integrate
  const int nt = m.n + m.nq;
  m.dky_buffer.assign(nt, 0.0);
  check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = N_VNew_Serial(nt, m.ctx);
  m.atol = N_VNew_Serial(nt, m.ctx);
  if (m.nw > 0) {
    m.yq = N_VNew_Serial(m.nw, m.ctx);
    m.atolq = N_VNew_Serial(m.nw, m.ctx);
  }
  double* at = N_VGetArrayPointer(m.atol);
  const double rtol = settings_.relative_tolerance;
  for (const Node& nd : net_.nodes())
    if (nd.state >= 0) at[nd.state] = rtol * net_.state_scale(int(&nd - net_.nodes().data()));
  for (const Link& l : net_.links())
    if (l.state >= 0) {
      at[l.state] = rtol * 1e-5;     // 10 um lift scale
      at[l.state + 1] = rtol * 0.1;  // 0.1 m/s velocity scale
    }
  for (const Node& nd : net_.nodes())
    if (nd.dynamic()) set_modal_tolerances(nd, rtol, at);
  for (int i = 0; i < m.nq; ++i) at[m.n + i] = rtol * settings_.quadrature_scale;
  if (m.nw > 0) {
    double* atq = N_VGetArrayPointer(m.atolq);
    for (int i = 0; i < m.nw; ++i) atq[i] = rtol * settings_.work_scale;
  }
  m.mem = CVodeCreate(CV_BDF, m.ctx);
  if (!m.mem) throw SolverError("CVodeCreate failed", "setup");
  N_VConst(0.0, m.y);
  check(CVodeInit(m.mem, Impl::rhs, 0.0, m.y), "CVodeInit");
  check(CVodeSetUserData(m.mem, &m), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(m.mem, Impl::err, &m), "CVodeSetErrHandlerFn");
  check(CVodeSVtolerances(m.mem, rtol, m.atol), "CVodeSVtolerances");
  if (m.nw > 0) {
    N_VConst(0.0, m.yq);
    check(CVodeQuadInit(m.mem, Impl::work_rhs, m.yq), "CVodeQuadInit");
    check(CVodeQuadSVtolerances(m.mem, rtol, m.atolq), "CVodeQuadSVtolerances");
    check(CVodeSetQuadErrCon(m.mem, SUNTRUE), "CVodeSetQuadErrCon");
  }
  m.a = SUNDenseMatrix(nt, nt, m.ctx);
  m.ls = SUNLinSol_Dense(m.y, m.a, m.ctx);
  check(CVodeSetLinearSolver(m.mem, m.ls, m.a), "CVodeSetLinearSolver");
  check(CVodeSetMaxNumSteps(m.mem, -1), "CVodeSetMaxNumSteps");  // we count steps
  check(CVodeSetMaxHnilWarns(m.mem, -1), "CVodeSetMaxHnilWarns");
  if (net_.dynamic_link_count() > 0) {
    check(CVodeRootInit(m.mem, 2 * net_.dynamic_link_count(), Impl::root), "CVodeRootInit");
    check(CVodeSetNoInactiveRootWarn(m.mem), "CVodeSetNoInactiveRootWarn");
  }
}

Integrator::~Integrator() = default;

void Integrator::reset_events() {
  for (auto& v : events_.impacts) v = 0;
  for (auto& v : events_.lift_offs) v = 0;
  for (auto& v : events_.stop_impacts) v = 0;
  for (auto& v : events_.impact_times) v.clear();
}

SolverStats Integrator::stats() const {
  SolverStats s = base_;
  const Impl& m = *impl_;
  if (!m.mem || !m.initialized) return s;
  long v = 0;
  CVodeGetNumSteps(m.mem, &v);
  s.steps += v;
  CVodeGetNumRhsEvals(m.mem, &v);
  s.rhs_evaluations += v;
  CVodeGetNumLinRhsEvals(m.mem, &v);
  s.rhs_evaluations += v;
  CVodeGetNumJacEvals(m.mem, &v);
  s.jacobian_evaluations += v;
  CVodeGetNumNonlinSolvIters(m.mem, &v);
  s.nonlinear_iterations += v;
  CVodeGetNumErrTestFails(m.mem, &v);
  s.error_test_failures += v;
  return s;
}

void Integrator::interpolate(double t, double* out) const {
  const Impl& m = *impl_;
  N_Vector dky = N_VMake_Serial(m.n + m.nq, m.dky_buffer.data(), m.ctx);
  const int flag = CVodeGetDky(m.mem, t, 0, dky);
  N_VDestroy(dky);
  if (flag < 0)
    throw SolverError("CVodeGetDky (trace interpolation) failed", "t = " + format_number(t));
  std::copy(m.dky_buffer.begin(), m.dky_buffer.begin() + m.n, out);
}

int Integrator::apply_events(double t, const std::vector<int>& found, std::vector<double>& y) {
  const std::size_t nl = net_.links().size();
  int k = 0, events = 0;
  for (std::size_t i = 0; i < nl; ++i) {
    const Link& l = net_.links()[i];
    if (l.state < 0) continue;
    const bool seat_root = found[k++] != 0, stop_root = found[k++] != 0;
    if (stop_root && !net_.seated[i]) {
      // the plate hits its lift stop: z'(t+) = -r z'(t-), as at the seat
      const double v_before = std::max(y[l.state + 1], 0.0);
      y[l.state] = l.valve.lift_stop;
      y[l.state + 1] = -l.valve.restitution * v_before;
      impact_losses_[i] +=
          0.5 * l.valve.effective_mass * (v_before * v_before - y[l.state + 1] * y[l.state + 1]);
      ++events_.stop_impacts[i];
      ++events;
    }
    if (!seat_root) continue;
    if (!net_.seated[i]) {
      // seat impact, Eq. 4-20: z'(t+) = -r z'(t-)
      const double v_before = y[l.state + 1];
      const double v_after = -l.valve.restitution * v_before;
      y[l.state] = 0.0;
      ++events_.impacts[i];
      if (settings_.record_impact_times) events_.impact_times[i].push_back(t);
      if (v_after < settings_.seat_velocity_threshold) {
        y[l.state + 1] = 0.0;
        net_.seated[i] = net_.unseating_force(static_cast<int>(i), t, y.data()) > 0.0 ? 0 : 1;
      } else {
        y[l.state + 1] = v_after;
      }
      impact_losses_[i] +=
          0.5 * l.valve.effective_mass * (v_before * v_before - y[l.state + 1] * y[l.state + 1]);
    } else {
      // lift-off: the net force on the seated plate turned positive
      net_.seated[i] = 0;
      y[l.state] = 0.0;
      y[l.state + 1] = 0.0;
      ++events_.lift_offs[i];
    }
    ++events;
  }
  return events;
}

void Integrator::run(double t0, double t1, std::vector<double>& y, std::vector<double>& forward,
                     std::vector<double>& reverse, const Observer& observer,
                     const std::string& context) {
  Impl& m = *impl_;
  const std::size_t nl = net_.links().size();
  forward.assign(nl, 0.0);
  reverse.assign(nl, 0.0);
  std::fill(work_.begin(), work_.end(), 0.0);
  std::fill(valve_energy_.begin(), valve_energy_.end(), 0.0);
  std::fill(impact_losses_.begin(), impact_losses_.end(), 0.0);
  if (m.n == 0) return;
  double* yy = N_VGetArrayPointer(m.y);
  double* ww = m.nw > 0 ? N_VGetArrayPointer(m.yq) : nullptr;
  // quadratures start at zero and run through event restarts
  std::fill(yy + m.n, yy + m.n + m.nq, 0.0);
  if (ww) std::fill(ww, ww + m.nw, 0.0);
  auto restart = [&](double t) {
    if (m.initialized) base_ = stats();
    std::copy(y.begin(), y.end(), yy);
    check(CVodeReInit(m.mem, t, m.y), "CVodeReInit");
    if (ww) check(CVodeQuadReInit(m.mem, m.yq), "CVodeQuadReInit");
    m.initialized = true;
    if (net_.dynamic_link_count() > 0) {
      std::vector<int> dirs = net_.root_directions();
      check(CVodeSetRootDirection(m.mem, dirs.data()), "CVodeSetRootDirection");
    }
    check(CVodeSetStopTime(m.mem, t1), "CVodeSetStopTime");
    if (settings_.max_step > 0.0) {
      check(CVodeSetMaxStep(m.mem, settings_.max_step), "CVodeSetMaxStep");
      check(CVodeSetInitStep(m.mem, settings_.max_step * 1e-3), "CVodeSetInitStep");
    }
  };
  auto harvest = [&]() {
    for (std::size_t k = 0; k < nl; ++k) {
      forward[k] = yy[m.n + 2 * k];
      reverse[k] = yy[m.n + 2 * k + 1];
    }
    if (!ww) return;
    double tq = 0.0;
    check(CVodeGetQuad(m.mem, &tq, m.yq), "CVodeGetQuad");
    std::copy(ww, ww + work_.size(), work_.begin());
    std::copy(ww + work_.size(), ww + m.nw, valve_energy_.begin());
  };
  net_.settle_modes(t0, y);
  restart(t0);
  double t = t0;
  long steps = 0;
  int events = 0;
  std::vector<int> found(std::max(2 * net_.dynamic_link_count(), 1));
  while (true) {
    double tret = t;
    m.last_error.clear();
    const int flag = CVode(m.mem, t1, m.y, &tret, CV_ONE_STEP);
    if (flag < 0) {
      std::copy(yy, yy + m.n, y.begin());
      throw SolverError("CVODE step failed in lumped integration (flag " + std::to_string(flag) +
                            (m.last_error.empty() ? "" : ": " + m.last_error) + ")",
                        context + ", " + net_.describe_state(tret, yy));
    }
    if (++steps > settings_.max_steps)
      throw SolverError("CVODE step budget exceeded in lumped integration (max_steps_per_cycle = " +
                            std::to_string(settings_.max_steps) + ")",
                        context + ", " + net_.describe_state(tret, yy));
    if (observer) observer(t, tret, yy);
    t = tret;
    if (flag == CV_ROOT_RETURN) {
      harvest();
      check(CVodeGetRootInfo(m.mem, found.data()), "CVodeGetRootInfo");
      std::copy(yy, yy + m.n, y.begin());
      events += apply_events(t, found, y);
      if (events > settings_.max_events)
        throw SolverError("too many valve events (chattering) in lumped integration (max " +
                              std::to_string(settings_.max_events) + ")",
                          context + ", " + net_.describe_state(t, y.data()));
      base_.root_events += 1;
      if (t >= t1) return;  // quadratures harvested; y holds the post-event state
      restart(t);
      continue;
    }
    if (flag == CV_TSTOP_RETURN || t >= t1) break;
  }
  harvest();
  std::copy(yy, yy + m.n, y.begin());
}

}  // namespace microcomp::lumped::detail
