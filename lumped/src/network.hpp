// Internal: the lumped network (nodes joined by valves) and its CVODE
// integrator with seat-impact / lift-off events. Not installed; SUNDIALS stays
// behind network.cpp.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "microcomp/lumped/compressor.hpp"

namespace microcomp::lumped::detail {

/// A node: a reservoir with prescribed pressure, a pump chamber or a plenum.
struct Node {
  enum class Kind { reservoir, chamber, plenum } kind = Kind::reservoir;
  std::string name;
  // reservoir: p(t) = base + step (t >= 0) + amplitude sin(2 pi f t)
  double base_pressure = 0.0;
  double sine_amplitude = 0.0;
  double sine_frequency = 0.0;
  // chamber
  Stage stage;
  // plenum
  double volume = 0.0;
  int state = -1;  // index of P in the state vector (chamber, plenum)
  // dynamic diaphragm: q_k at mode_state + 2k, q_k' at mode_state + 2k + 1
  int mode_state = -1;
  double rest_volume = 0.0;
  bool dynamic() const { return mode_state >= 0; }
};

/// A valve joining node `up` (forward side) to node `down`.
struct Link {
  Valve valve;
  int up = 0;
  int down = 0;
  int state = -1;  // index of z (z' at state + 1); -1 for an ideal valve
  double damping = 0.0;
  double open_area = 0.0;  // ideal valve
};

class Network {
 public:
  /// mass_states: internal nodes carry their gas mass (Eq. 4-7, P from Eq. 4-9)
  /// instead of their pressure (Eq. 4-10).
  Network(Gas gas, double regularization_pressure, bool mass_states = true);
  bool mass_states() const { return mass_states_; }
  /// Writes the state of internal node `node` so that its pressure is p at t.
  void set_pressure(int node, double t, double p, double* y) const;
  /// Absolute tolerance scale of a node state (Pa or kg).
  double state_scale(int node) const;

  int add_reservoir(const std::string& name, double pressure, double sine_amplitude = 0.0,
                    double sine_frequency = 0.0);
  int add_chamber(const std::string& name, const Stage& stage);
  int add_plenum(const std::string& name, double volume);
  int add_link(const Valve& valve, int up, int down);

  const Gas& gas() const { return gas_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Link>& links() const { return links_; }
  int state_size() const { return n_states_; }
  int dynamic_link_count() const { return n_dynamic_; }

  /// Seated flags per link (mode of the hybrid system); ideal links ignore it.
  std::vector<int> seated;

  double pressure(int node, double t, const double* y) const;
  /// Volume of an internal node at pressure p: the dynamic diaphragm's from its
  /// modal coordinates in y, the kinematic models' from t and p.
  double volume(int node, double t, double p, const double* y) const;
  /// dV/dt of a dynamic chamber: sum Gamma_k q_k'.
  double volume_rate(int node, const double* y) const;
  /// Work rates of a dynamic chamber's diaphragm (kWorkRates of them): the
  /// drive's U sum theta_k q_k', the damping's sum c_k q_k'^2 and the plate's on
  /// the gas -(P - P_ref) dV/dt, W; and U sum theta_k q_k, the motional charge's
  /// part of the reactive power over omega, V C.
  static constexpr int kWorkRates = 4;
  void work_rates(int node, double t, const double* y, double* rates) const;
  /// Energy rates of a valve (kValveEnergyRates of them), W:
  ///   [0] flow dissipation m (h(P_up) - h(P_down)), h the gas's polytropic head:
  ///       what throttling through the gap costs the gas (>= 0, the flow runs
  ///       down the pressure);
  ///   [1] compression power delivered: m h(P_res) into a reservoir at either
  ///       end (out of it counts negative);
  ///   [2] the pressure's work on the plate F z'; [3] the plate's damping c z'^2.
  static constexpr int kValveEnergyRates = 4;
  void valve_energy_rates(int link, double t, const double* y, double* rates) const;
  /// Stored energy at (t, y), J, split as the two balances need it:
  ///   gas_and_diaphragms: sum over the diaphragms' modes of (m q'^2 + k q^2)/2,
  ///     plus per internal node m h(P) - (P - P_ref) V (P_ref of the chamber's
  ///     diaphragm, 0 for a plenum): with dE = h dm - P dV of the polytropic gas
  ///     its rate is the net enthalpy inflow less the plate's work on the gas;
  ///   plates: sum over valves of (m_v z'^2 + k_v (z - h0)^2)/2.
  struct StoredEnergy {
    double gas_and_diaphragms = 0.0;
    double plates = 0.0;
  };
  StoredEnergy stored_energy(double t, const double* y) const;
  /// Motional current sum theta_k q_k' of a dynamic chamber's piezo, A.
  double motional_current(int node, const double* y) const;
  /// Moves every chamber's drive on by dt (its phase by 2 pi f dt, kept in
  /// [0, 2 pi)): integrating from t = 0 afterwards continues the drives of
  /// t = dt, for drives that share no period to restart on.
  void shift_drive_time(double dt);
  /// Internal nodes with a dynamic diaphragm, in node order.
  const std::vector<int>& dynamic_chambers() const { return dynamic_chambers_; }
  /// Puts the diaphragm of each dynamic chamber on its steady harmonic motion
  /// under U(t) with the chamber sealed (each mode on the gas spring of the
  /// chamber at rest, Gamma^2 / C_gas added to k): a start near the periodic
  /// state, whose transient would otherwise decay only at the modal damping.
  void set_harmonic_diaphragms(double t, double* y) const;
  /// Mass in an internal node, rho(P) V.
  double mass(int node, double t, const double* y) const;
  /// Net force on a plate C_d A_v (P_up - P_down), N.
  double force(int link, double t, const double* y) const;
  /// Mass flow through a link, forward (up -> down) positive, kg/s.
  double flow(int link, double t, const double* y) const;
  double lift(int link, const double* y) const;
  /// Pressure force plus the spring's k_v h0 towards the rest gap, less
  /// lift_force: a seated plate lifts off when this turns positive.
  double unseating_force(int link, double t, const double* y) const;
  /// Force above which a seated plate lifts off: C_d A_v * 1e-3 Pa (negligible,
  /// but keeps the lift-off root away from a restart at exactly zero force).
  double lift_force(int link) const {
    return links_[link].valve.discharge_coefficient * links_[link].valve.face_area * 1e-3;
  }

  void rhs(double t, const double* y, double* ydot) const;
  /// Two root functions per dynamic link: z (free) or the unseating force
  /// (seated); lift_stop - z (free, with a stop; else the constant 1).
  void roots(double t, const double* y, double* g) const;
  /// Root directions matching the current modes (-1 impact, +1 lift-off).
  std::vector<int> root_directions() const;

  /// Sets modes from the state at t: a link at z <= 0 is seated unless pushed open.
  void settle_modes(double t, std::vector<double>& y);
  std::string describe_state(double t, const double* y) const;

 private:
  double pressure_from_mass(const Node& n, double t, double m, const double* y) const;
  /// flow() with the pressures on the two sides given.
  double flow_between(int link, double p_up, double p_dn, const double* y) const;
  /// The modal equations of a dynamic chamber's diaphragm into ydot.
  void diaphragm_rhs(const Node& node, double t, const double* y, double* ydot) const;
  Gas gas_;
  double rp_;
  bool mass_states_ = true;
  std::vector<Node> nodes_;
  std::vector<Link> links_;
  int n_states_ = 0;
  int n_dynamic_ = 0;
  std::vector<int> dynamic_chambers_;
};

/// Counters for one integration run.
struct EventCounts {
  std::vector<long> impacts;
  std::vector<long> lift_offs;
  std::vector<long> stop_impacts;
  std::vector<std::vector<double>> impact_times;
};

/// Integrator settings.
struct IntegratorSettings {
  double relative_tolerance = 1e-6;
  double seat_velocity_threshold = 1e-4;
  long max_steps = 200000;
  int max_events = 20000;
  double quadrature_scale = 1e-9;  // kg, absolute mass scale for quadrature atol
  double work_scale = 1e-9;        // J, absolute scale of the diaphragm work quadratures
  bool record_impact_times = false;
  double max_step = 0.0;  // s; > 0 caps the step so no drive feature is stepped over
};

/// CVODE (BDF, Newton, dense direct linear solver with difference-quotient
/// Jacobian) on a Network, with seat events handled by root finding and
/// reinitialisation. Quadratures: forward and reverse mass per link.
class Integrator {
 public:
  Integrator(Network& network, const IntegratorSettings& settings);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// Observer called after every accepted step and before every event
  /// reinitialisation: (t_previous, t_now, state at t_now). Between the two
  /// times interpolate() is valid.
  using Observer = std::function<void(double, double, const double*)>;

  /// Integrates y from t0 to t1 (y updated in place). Forward/reverse masses of
  /// this interval are written to forward/reverse (per link). `context` goes into
  /// a SolverError message (e.g. "cycle 4").
  void run(double t0, double t1, std::vector<double>& y, std::vector<double>& forward,
           std::vector<double>& reverse, const Observer& observer, const std::string& context);
  /// State at time t inside the last step.
  void interpolate(double t, double* out) const;

  SolverStats stats() const;  // accumulated over all runs
  const EventCounts& events() const { return events_; }
  /// Work of the last run per dynamic chamber (Network::dynamic_chambers order),
  /// Network::kWorkRates entries each: drive, damping, gas (J), U Q (V C s).
  const std::vector<double>& diaphragm_work() const { return work_; }
  /// Energies of the last run per valve, Network::kValveEnergyRates entries
  /// each (J); integrated only when the network has a dynamic diaphragm (else 0).
  const std::vector<double>& valve_energy() const { return valve_energy_; }
  /// Kinetic energy the valve plates lost in seat and stop impacts during the
  /// last run, J per valve: m_v (v_before^2 - v_after^2) / 2.
  const std::vector<double>& impact_losses() const { return impact_losses_; }
  void reset_events();

 private:
  /// The valve events CVODE located at t (`found`: two roots per dynamic link)
  /// applied to y: seat and stop impacts (Eq. 4-20, with their kinetic energy
  /// lost), rest on the seat, lift-off. Returns how many.
  int apply_events(double t, const std::vector<int>& found, std::vector<double>& y);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Network& net_;
  IntegratorSettings settings_;
  EventCounts events_;
  std::vector<double> work_;
  std::vector<double> valve_energy_;
  std::vector<double> impact_losses_;
  SolverStats base_;  // counters before the last CVodeInit
};

}  // namespace microcomp::lumped::detail
