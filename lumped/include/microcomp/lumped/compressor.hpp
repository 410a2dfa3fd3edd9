// Lumped model of an M-stage piezo micro gas compressor (dissertation Ch. 4,
// Section 5.3). SI units everywhere; pressures absolute
// unless a name says "gauge" ("back pressure" and "pressure rise" are gauge,
// relative to the inlet reservoir).
//
// Topology: inlet reservoir -> valve -> chamber 1 -> [valve | valve -> plenum ->
// valve] -> chamber 2 -> ... -> chamber M -> valve -> outlet reservoir. Between
// two stages, configuration A is one valve (interconnect volume 0) and
// configuration B an interconnect chamber (plenum) of volume V_I with a valve on
// each side. Valves are numbered in flow order.
//
// Equations implemented:
//   chamber   dP/dt = -n P/V dV/dt + n P/(rho V) (m_in - m_out)        Eq. 4-10
//             rho = rho0 (P/P0)^(1/n)                                   Eq. 4-9
//             V = V_d + V_s/2 (1 - cos(omega t + phase))                Eq. 4-11
//             or the diaphragm as modal oscillators in the chamber gas:
//             m_k q_k'' + c_k q_k' + k_k q_k = theta_k U(t) + Gamma_k (P - P_ref)
//             V = V_rest + sum_k Gamma_k q_k                (see DiaphragmMode)
//   plenum    dP/dt = n P/(rho V_I) (m_in - m_out)                      Eq. 4-22/4-23
//   valve     m_v z'' + c z' + k_v z = C_d A_v (P_up - P_down)          Eq. 4-18/4-19
//             z >= 0; impact at z = 0: z'(t+) = -r z'(t-)               Eq. 4-20
//             (seat impact and lift-off are CVODE root-finding events)
//   flow      Bernoulli: m = C_f pi D z sqrt(2 rho_up |dP|)             Eq. 4-12..4-17
//             lubrication / loss table: Eq. 3-14 solved for Q           (see Valve)
//             flow table: Q(h, dp) interpolated                         (see FlowTable)
//             sealed-reverse leak when seated: m = beta dP (dP < 0)     Eq. 5-1..5-3
// The gas flows from high to low pressure; rho_up is the density on the side it
// comes from.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "microcomp/core/modal_receptance.hpp"
#include "microcomp/lumped/flow_table.hpp"
#include "microcomp/physics/gas.hpp"

namespace microcomp::lumped {

/// The working gas; its ambient_pressure P0 is the inlet reservoir and the
/// density reference of Eq. 4-9 (physics::Gas::density_at).
using physics::Gas;

/// How a valve responds to the pressure across it.
enum class ValveResponse {
  dynamic,  // spring-mass-damper plate with seat events (Eq. 4-18..4-20)
  ideal     // instant check valve: open (area ideal_open_area) iff P_up > P_down
};

/// How the flow through an open valve depends on its gap z and pressure drop.
enum class ValveFlowModel {
  bernoulli,    // m = C_f pi D z sqrt(2 rho_up |dP|)             (Eq. 4-12..4-17)
  lubrication,  // Eq. 3-14 with constant xi1, xi2 (radial gap r1 -> r2, gap h = z)
  loss_table,   // Eq. 3-14 with xi1(h), xi2(h) interpolated linearly in h (clamped)
  flow_table    // Q(h, dp) interpolated in a computed table (FlowTable, flow_table.hpp)
};

/// One row of a loss-factor table (Table 3-7 form).
struct LossFactorPoint {
  double gap = 0.0;  // m, h
  double xi1 = 1.0;  // -, viscous loss factor
  double xi2 = 0.0;  // -, quadratic loss factor (sign convention: see Valve)
};

/// A passive check valve (tethered plate over a seat hole). Defaults are the
/// Appendix B / Table 3-10 valve.
///
/// Lubrication flow (Eq. 3-14), solved for the volume flow Q at a given gap h
/// and drop dp = |P_up - P_down|:
///   dp = a Q + b Q^2,  a = xi1 6 mu ln(r2/r1)/(pi h^3),
///                      b = xi2 rho_up/(4 pi^2 h^2 (r2 + r1)^2)
///   Q  = 2 dp / (a + sqrt(a^2 + 4 b dp))   (the root continuous with Q = dp/a).
/// Sign convention: xi2 > 0 is a net quadratic LOSS (the fitted p_L = a1 Q + a2 Q^2
/// of Eq. 3-22, Table 3-7); the pure radial-inertia pressure recovery printed in
/// Eq. 3-14 ("- xi2 ...") is xi2 < 0. For xi2 < 0 the discriminant is clamped at
/// zero (past dp = a^2/(4|b|) the quadratic law has no root; the flow is held at
/// the largest value it allows). m = rho_up Q.
struct Valve {
  ValveResponse response = ValveResponse::dynamic;
  // plate dynamics (dynamic response)
  double effective_mass = 7.49e-7;  // kg, m_v (Table 3-10, corrected unit)
  double stiffness = 473.0;         // N/m, k_v
  double damping_ratio = 0.095;     // -, zeta; c = 2 zeta sqrt(k_v m_v)
  double restitution = 0.2;         // -, r in [0, 1] (Eq. 4-20), at the seat and the stop
  // Rest position: the plate rests h0 above the seat (an adhesive bond's gap) and
  // the spring pulls it back there: m z'' = F - c z' - k_v (z - h0), z the flow
  // gap, seated at z = 0 (where the sealed-reverse leak applies). Open at rest, it
  // leaks both ways until the pressure closes it. 0: rests on the seat.
  double initial_gap = 0.0;  // m, h0 >= 0
  // Lift stop (a chamber ceiling or a limiter) at gap lift_stop > h0, impact with
  // the restitution; 0: none.
  double lift_stop = 0.0;              // m
  double discharge_coefficient = 0.7;  // -, C_d (Eq. 4-18)
  double face_area = 2.01e-6;          // m^2, A_v (pi r2^2)
  // flow
  ValveFlowModel flow_model = ValveFlowModel::bernoulli;
  double flow_coefficient = 0.7;            // -, C_f (Bernoulli)
  double orifice_diameter = 0.5e-3;         // m, D: curtain area pi D z (Eq. 4-16/17)
  double inner_radius = 0.5e-3;             // m, r1 seat hole (Table 3-6; lubrication)
  double outer_radius = 0.8e-3;             // m, r2 plate (Table 3-6; lubrication)
  double xi1 = 1.0;                         // -, lubrication model
  double xi2 = 0.0;                         // -, lubrication model
  std::vector<LossFactorPoint> loss_table;  // loss_table model, gaps increasing
  FlowTable flow_table;                     // flow_table model: Q(h, dp) for this r1, r2
  double reverse_leak_coefficient = 0.0;    // kg/(s Pa), beta (Eq. 5-1); sccm_per_kpa()
  // ideal response: open area when P_up > P_down; 0 means the port area pi D^2/4
  double ideal_open_area = 0.0;  // m^2

  void validate(const std::string& field = "valve") const;
  /// c = 2 zeta sqrt(k_v m_v), N s/m.
  double damping() const;
  /// Static lift C_d A_v dp / k_v (m) for a pressure difference dp (Pa).
  double static_lift(double pressure_difference) const;
};

/// How the chamber volume follows the drive.
enum class StrokeModel {
  constant,   // V = V_d + V_s/2 (1 - cos(theta))                       (Eq. 4-11)
  diaphragm,  // V = V_d + C_E U_a (1 - cos(theta)) + C_P (P_c - P_ref): the
              // diaphragm volume C_E U(t) + C_P (P_c - P_ref) with a bipolar
              // drive U(t) = -U_a cos(theta); chamber pressure above P_ref bulges
              // the diaphragm out, so the stroke falls with back pressure.
  dynamic     // the diaphragm's modes as oscillators driven by U(t) and loaded by
              // the chamber pressure (DiaphragmMode): inertia, resonance and the
              // gas spring of the chamber come out of the integration.
};

/// One mode of the diaphragm as an oscillator in modal coordinate q (any
/// normalisation: the products below do not depend on it):
///   m q'' + 2 zeta sqrt(k m) q' + k q = theta U(t) + Gamma (P_c - P_ref),
/// the chamber volume grows by Gamma q. The pressure term is the virtual work of
/// the chamber pressure on the chamber face, (P_c - P_ref) dV = (P_c - P_ref)
/// Gamma dq, so Gamma carries the chamber side: for a chamber on the face the
/// mode bulges towards Gamma > 0, on the other face Gamma < 0 with theta unchanged.
/// Quasi-statically the mode adds Gamma theta / k to C_E and Gamma^2 / k to C_P.
struct DiaphragmMode {
  double modal_mass = 1.0;                        // m, kg per (unit of q)^2
  double modal_stiffness = 0.0;                   // k = m omega_k^2
  double damping_ratio = 0.02;                    // zeta
  double force_per_volt = 0.0;                    // theta, modal force per volt of the drive
  double volume_per_coordinate = 0.0;             // Gamma, m^3 of chamber volume per unit q
  double center_deflection_per_coordinate = 0.0;  // m per unit q (reported only)
  double natural_frequency() const;               // Hz, sqrt(k/m)/(2 pi)
};

/// One pump chamber, theta = 2 pi f t + phase.
struct Stage {
  double stroke_volume = 3.0e-9;  // m^3, V_s peak-to-peak (constant model)
  double dead_volume = 1.0e-8;    // m^3, V_d > 0
  double frequency = 1000.0;      // Hz, f > 0
  // rad: the phase of the chamber volume (constant and diaphragm models), or of
  // the drive voltage (dynamic model)
  double phase = 0.0;
  double drive_phase = 0.0;  // rad, the drive voltage's own phase
  // Kinematic models whose stroke comes from the diaphragm's harmonic response:
  // the displaced volume per volt S(f), m^3/V. With it set_drive moves the stroke
  // and the volume's phase lag with the frequency; without it they stay fixed.
  std::optional<ModalReceptance> volume_per_volt;
  StrokeModel stroke_model = StrokeModel::constant;
  double electrical_compliance = 0.0;  // m^3/V, C_E (diaphragm model)
  double drive_amplitude = 0.0;        // V, U_a (half of Vpp) (diaphragm model)
  double pressure_compliance = 0.0;    // m^3/Pa, C_P >= 0 (diaphragm model)
  double reference_pressure = 101325;  // Pa abs, P_ref (diaphragm and dynamic models)
  // dynamic model: the chamber volume at rest is V_rest = V_d + |C_E,q| U_a
  // (C_E,q = sum Gamma theta / k, the modes' quasi-static compliance), so that in
  // the quasi-static limit at P_ref the chamber shrinks to V_d as with the other
  // models; the drive is the same bipolar U(t) = -U_a cos(theta).
  std::vector<DiaphragmMode> diaphragm_modes;
  // electrical side (dynamic model): the electrode current is
  // I = C0 dU/dt + sum theta_k q_k' (the charge is C0 U + sum theta_k q_k)
  double clamped_capacitance = 0.0;      // F, C0 of the piezo at zero strain
  double dielectric_loss_tangent = 0.0;  // -, tan delta: C0 dissipates omega C0 U_a^2 tan_d / 2

  void validate(const std::string& field = "stage") const;
  /// Chamber volume (m^3) at time t and chamber pressure p (constant and
  /// diaphragm models; the dynamic model's volume is a state, see Network).
  double volume(double t, double pressure) const;
  /// Drive voltage U(t) = -U_a cos(2 pi f t + phase), V (diaphragm and dynamic).
  double drive_voltage(double t) const;
  /// sum_k Gamma_k theta_k / k_k, m^3/V: the dynamic model's C_E at zero frequency.
  double modal_electrical_compliance() const;
  /// sum_k Gamma_k^2 / k_k, m^3/Pa: the dynamic model's C_P at zero frequency.
  double modal_pressure_compliance() const;
  /// V_rest = V_d + |C_E,q| U_a (dynamic model), m^3.
  double rest_volume() const;
  /// The first mode's resonance in the sealed chamber (dynamic model), Hz: the
  /// gas at rest is a spring of compliance C_gas = V_rest / (n P0) in series with
  /// nothing, so k -> k + Gamma^2 / C_gas: f1 sqrt(1 + Gamma^2 / (k C_gas)).
  double sealed_chamber_frequency(const Gas& gas) const;
  /// Scales the drive's stroke by `factor`: the constant stroke, C_E of the
  /// diaphragm model, or every mode's force per volt of the dynamic model (the
  /// piezo's effectiveness; the plate's compliance to pressure is kept).
  void scale_stroke(double factor);
  /// Drives the stage at `frequency` (Hz) with the voltage's phase `drive_phase`
  /// (rad). A kinematic stroke with volume_per_volt scales by |S(f)| / |S(f_old)|
  /// and its phase lag follows arg S; otherwise stroke and lag are kept.
  void set_drive(double frequency, double drive_phase);
};

/// The whole machine.
struct Compressor {
  Gas gas;
  std::vector<Stage> stages;                 // M >= 1, in flow order
  std::vector<double> interconnect_volumes;  // m^3, empty or M-1 entries; 0 = config A
  Valve valve;                               // used for every valve when `valves` is empty
  std::vector<Valve> valves;                 // else one per valve, in flow order

  /// M + 1 + (number of interconnects with V_I > 0).
  std::size_t valve_count() const;
  /// The valve with index i in flow order (from `valves` or the default).
  const Valve& valve_at(std::size_t i) const;
  void validate() const;
};

/// Which variable each chamber/plenum carries in the ODE state.
enum class ChamberState {
  mass,     // m (Eq. 4-7), P from Eq. 4-8/4-9: conservative; BDF keeps the linear
            // invariant sum(m) + integrated flows exactly, so mass is conserved to
            // round-off and Newton tolerance at any rtol
  pressure  // P (Eq. 4-10, the dissertation's form): mass conserved only to the
            // integration error (improves with rtol)
};

/// Integration and periodic-steady-state controls.
struct SolverOptions {
  ChamberState chamber_state = ChamberState::mass;
  // CVODE rtol; atol = rtol * (rho0 V or P0, 10 um, 0.1 m/s). With an ideal valve
  // the flow is set by pressure differences below 1 Pa across it, so rtol is
  // capped at 1e-8 (at 1e-6 the cycle means scatter by several per cent).
  double relative_tolerance = 1e-6;
  // Periodic state: the largest of the cycle-to-cycle change of the cycle-mean
  // valve flows and of the per-node mass accumulation (both relative to the flow
  // scale rho0 V_s f) and of the node pressures at the cycle start (relative to
  // P0) must fall below periodic_tolerance. The cycle means scatter with the
  // integration error (seat-event timing amplifies it to up to ~100 rtol), so a
  // change that stays below 100 rtol for 10 consecutive cycles is accepted too
  // (OperatingPoint::message says which).
  double periodic_tolerance = 1e-5;
  // ... and no node may still fill or empty: its net mass change over the cycle
  // must be below mass_balance_tolerance of its through-flow (half its gross
  // exchange with the neighbours) or periodic_tolerance of the flow scale,
  // whichever is larger (the latter where a node hardly exchanges gas), also on
  // the noise-floor path. A slow fill that changes little per cycle but still
  // takes in gas that never leaves is not a periodic state.
  double mass_balance_tolerance = 1e-3;
  int min_cycles = 3;     // cycles always run
  int max_cycles = 5000;  // stop (converged = false) after this many
  // Plenums > 10x the upstream chamber relax over thousands of cycles: when a
  // plenum's mass accumulation keeps its sign for 8 cycles, its pressure is
  // probed (+-1% P0) and moved by a secant step to zero accumulation (at most 40
  // times per solve). Convergence is still judged on integrated cycles only.
  bool accelerate_plenums = true;
  double regularization_pressure = 1.0;   // Pa: sqrt(|dp|) -> dp/(dp^2+p_r^2)^(1/4)
  double seat_velocity_threshold = 1e-4;  // m/s: slower rebounds come to rest
  long max_steps_per_cycle = 200000;      // CVODE step budget per cycle
  int max_events_per_cycle = 20000;       // seat impacts + lift-offs per cycle
  double cycle_period = 0.0;              // s; 0 = smallest common period of the stage drives
  // Stage drives with no common period within 1000 strokes of stage 1 (and
  // cycle_period 0) never repeat: the state is quasi-periodic. The flows are
  // then running means, each "cycle" a window of running_mean_window strokes of
  // stage 1 (max_cycles counts windows), averaged from min_cycles windows on (and
  // afresh after a plenum jump) and grown until the two halves of the averaging
  // time give every valve's net flow to running_mean_tolerance of the flow scale
  // (the mean over the whole is then closer than that) and no node gains or
  // loses mass_balance_tolerance of its through-flow over it. A quasi-periodic
  // mean converges as 1/(averaging time), so 1e-3 takes some hundreds of strokes.
  int running_mean_window = 20;
  double running_mean_tolerance = 1e-3;
  // If the drive period does not settle within 400 cycles, periods of k = 2..this
  // many drive periods are tried (bouncing plates can respond subharmonically);
  // OperatingPoint::cycle_period and message then say which. 1 disables it.
  int subharmonic_orders = 3;
  void validate() const;
};

/// CVODE counters, summed over all cycles run.
struct SolverStats {
  long steps = 0;
  long rhs_evaluations = 0;  // including those of the finite-difference Jacobian
  long jacobian_evaluations = 0;
  long nonlinear_iterations = 0;
  long error_test_failures = 0;
  long root_events = 0;  // root returns (an event instant may hold several valves)
  long impacts = 0;
  long lift_offs = 0;
  SolverStats& operator+=(const SolverStats& o);
};

/// Per-valve cycle results (of the last, periodic cycle).
struct ValveResult {
  double forward_mass_flow = 0.0;  // kg/s, cycle mean of max(m, 0) (phi+)
  double reverse_mass_flow = 0.0;  // kg/s, cycle mean of max(-m, 0) (phi-)
  double net_mass_flow = 0.0;      // kg/s, forward - reverse
  double max_lift = 0.0;           // m
  double min_lift = 0.0;           // m (0 if it seats)
  long stop_impacts = 0;           // impacts on the lift stop in the cycle
  double open_fraction = 0.0;      // -, fraction of the cycle with z > 0 (or open)
  double phase_of_max_lift = 0.0;  // rad, of the cycle (2 pi t/T) at max lift
  long impacts = 0;                // seat impacts in the cycle
  // energy (dynamic diaphragm; 0 otherwise), cycle means, W:
  double flow_dissipation = 0.0;     // mean m (h(P_up) - h(P_down)): throttling in the gap
  double plate_pressure_work = 0.0;  // mean F z': the pressure's work on the plate
  double plate_damping = 0.0;        // mean c z'^2
  double impact_loss = 0.0;          // kinetic energy lost at seat and stop impacts / period
};

/// Where the energy of a periodic cycle goes (dynamic diaphragm on every
/// chamber; all 0 otherwise), cycle means in W. h is the gas's polytropic head
/// (physics::Gas::polytropic_head), the specific enthalpy of the model's gas.
///
/// The electrical energy drives the plate, which compresses the gas; the gas
/// delivers it to the outlet or throttles it away in the valves:
///   electrical = dielectric loss + diaphragm damping + compression + flow
///                dissipation + stored change
/// The valve plates balance on their own: the pressure force C_d A_v dP of Eq.
/// 4-18 is not drawn from the gas (the plate's swept volume is not part of a
/// chamber's volume), so their damping is not a share of the electrical power:
///   plate pressure work = plate damping + impact loss + stored change
/// The stored changes are the energies at the cycle's end less those at its
/// start (Network's modes, gas and plates), zero in an exact periodic state; the
/// residuals are what the quadratures leave.
struct EnergyBalance {
  double electrical_input = 0.0;     // mean U I over the stages
  double dielectric_loss = 0.0;      // omega C0 U_a^2 tan_d / 2 per stage
  double diaphragm_damping = 0.0;    // mean sum c_k q_k'^2
  double compression_power = 0.0;    // mean m h(P_res) delivered into the reservoirs
  double flow_dissipation = 0.0;     // sum over valves
  double stored_change = 0.0;        // modes and gas, / period
  double residual = 0.0;             // electrical - all of the above
  double plate_pressure_work = 0.0;  // sum over valves
  double plate_damping = 0.0;
  double impact_loss = 0.0;
  double plate_stored_change = 0.0;  // / period
  double plate_residual = 0.0;       // pressure work - the three above
};

/// Per internal node (chamber or plenum) cycle results.
struct NodeResult {
  bool is_plenum = false;
  double min_pressure = 0.0;                 // Pa abs
  double max_pressure = 0.0;                 // Pa abs
  double mean_pressure = 0.0;                // Pa abs (time mean over sampled steps)
  double mass_balance_error = 0.0;           // |dm_node - int(m_in - m_out) dt| / gross inflow
  double min_volume = 0.0;                   // m^3, over the steps of the cycle
  double max_volume = 0.0;                   // m^3 (max - min: the stroke the gas saw)
  double center_deflection_amplitude = 0.0;  // m, half the peak-to-peak w(0) (dynamic model)
  // dynamic diaphragm, cycle means (0 otherwise):
  double drive_power = 0.0;    // W, mean of U(t) sum theta_k q_k': the piezo's work on the plate
  double damping_power = 0.0;  // W, mean of sum c_k q_k'^2: dissipated in the diaphragm
  double gas_power = 0.0;      // W, mean of -(P - P_ref) dV/dt: work of the plate on the gas
  // electrical side (dynamic diaphragm), cycle means:
  double electrical_power = 0.0;   // W, mean U I: drive_power + dielectric loss
  double reactive_power = 0.0;     // var, omega mean(U Q): capacitive > 0 (Q the charge)
  double current_amplitude = 0.0;  // A, max |I| over the cycle's steps
};

/// Warm start: the state at a cycle start (t = 0 of the drive), e.g. from a
/// previous result.
struct PeriodicState {
  std::vector<double> node_pressures;  // Pa, internal nodes in flow order
  std::vector<double> lifts;           // m, per valve (0 for ideal)
  std::vector<double> velocities;      // m/s
  std::vector<int> seated;             // per valve, 1 if resting on the seat
  // dynamic diaphragm: per chamber with the dynamic model, its modes in order
  std::vector<double> modal_coordinates;  // q_k
  std::vector<double> modal_velocities;   // q_k'
};

/// One operating point at periodic steady state.
struct OperatingPoint {
  bool converged = false;
  std::string message = "not solved";
  double back_pressure = 0.0;     // Pa gauge (outlet - inlet)
  double pressure_ratio = 0.0;    // P_out / P_in
  double outlet_mass_flow = 0.0;  // kg/s, cycle-mean net flow into the outlet
  double inlet_mass_flow = 0.0;   // kg/s, cycle-mean net flow out of the inlet
  double cycle_period = 0.0;      // s, of the periodic state (k x drive if subharmonic)
  // s, quasi-periodic drives (SolverOptions::running_mean_window): the time the
  // flows are averaged over (0 for a periodic state); cycle_period is the window
  double averaging_time = 0.0;
  int cycles = 0;             // drive periods integrated (all attempts)
  int plenum_jumps = 0;       // accelerations applied
  double cycle_change = 0.0;  // last relative change (criterion value)
  // largest node |net mass change| / through-flow, the through-flow floored at
  // periodic_tolerance / mass_balance_tolerance x the flow scale (the criterion)
  double mass_residual = 0.0;
  double inlet_outlet_mismatch = 0.0;  // |M_in - M_out| / max(|M_in|, gross) over the cycle
  std::vector<double> rectification_efficiency;  // per chamber, Eq. 4-3
  // Energy (dynamic diaphragm; 0 otherwise). The pneumatic power is the
  // isothermal compression power of the delivered gas,
  //   m_out (P0/rho0) ln(P_out/P0)   (0 when no gas is delivered),
  // the least work any compressor needs to deliver that flow at that ratio.
  double electrical_power = 0.0;  // W, summed over the stages
  double pneumatic_power = 0.0;   // W
  double efficiency = 0.0;        // -, pneumatic / electrical (0 without electrical power)
  EnergyBalance energy;
  std::vector<ValveResult> valves;
  std::vector<NodeResult> nodes;  // internal nodes: chambers and plenums in flow order
  PeriodicState state;            // at the end of the last cycle (= next start)
  SolverStats stats;
};

/// Integrates cycle after cycle until the periodic state is reached (or
/// options.max_cycles), starting from rest (all nodes at the inlet pressure,
/// valves seated) unless warm-started. Throws InputError for bad input, SolverError (with time,
/// cycle and state) when a CVODE step fails. `warm_start` may be null.
/// @param back_pressure  Pa gauge, P_out = P0 + back_pressure
OperatingPoint solve_periodic(const Compressor& compressor, double back_pressure,
                              const SolverOptions& options = {},
                              const PeriodicState* warm_start = nullptr);

/// Sampled time traces (for `simulate`).
struct TraceOptions {
  int cycles = 1;                   // cycles to record
  int samples_per_cycle = 400;      // uniform samples per cycle (CVODE interpolant)
  bool from_periodic_state = true;  // first reach the periodic state, then record
  // start here instead (from_periodic_state = false): e.g. a displaced diaphragm
  const PeriodicState* initial_state = nullptr;
};
struct Trace {
  std::vector<double> time;                           // s, from the recording start
  std::vector<std::string> node_names;                // "chamber1", "plenum1", ...
  std::vector<std::vector<double>> node_pressures;    // [node][sample] Pa abs
  std::vector<std::vector<double>> node_volumes;      // [node][sample] m^3
  std::vector<std::vector<double>> drive_voltages;    // [node][sample] V (0 for a plenum)
  std::vector<std::vector<double>> valve_lifts;       // [valve][sample] m
  std::vector<std::vector<double>> valve_mass_flows;  // [valve][sample] kg/s, forward > 0
  OperatingPoint periodic;  // the periodic solve used to start (if requested)
  SolverStats stats;        // of the recorded cycles
};
Trace simulate(const Compressor& compressor, double back_pressure,
               const SolverOptions& options = {}, const TraceOptions& trace = {});

/// Frequency of a sampled free oscillation (Hz): the mean spacing of its upward
/// crossings of the middle of its range, each placed by linear interpolation
/// between samples. Throws SolverError with fewer than two crossings.
double oscillation_frequency(const std::vector<double>& time, const std::vector<double>& signal);

/// The compressor with every stage's drive scaled so that stage 1 runs at
/// `stage1_frequency` (Hz): the stages keep their frequency ratios and drive
/// phases (Stage::set_drive re-derives a stroke with a volume_per_volt).
Compressor driven_at(const Compressor& compressor, double stage1_frequency);

/// Smallest T with f_j T integer for all stages (ratios with denominator <= 1000),
/// or nothing: the drives are then quasi-periodic (see SolverOptions).
std::optional<double> find_common_period(const std::vector<Stage>& stages);
/// find_common_period, or InputError naming the stage frequencies.
double common_period(const std::vector<Stage>& stages);

}  // namespace microcomp::lumped
