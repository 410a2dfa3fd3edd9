// A valve (or several identical-or-not valves in parallel) alone between two
// reservoirs with prescribed pressures: the step test of Figure 4-10 and the
// sine test of Figures 4-16/4-17. Same plate dynamics, seat events and flow
// models as the compressor (Eq. 4-12..4-20).
#pragma once

#include <vector>

#include "microcomp/lumped/compressor.hpp"

namespace microcomp::lumped {

/// Upstream gauge pressure p_up(t) = step + amplitude sin(2 pi f t) for t >= 0,
/// downstream at the gas inlet pressure. Valves start seated and at rest.
struct ValveDrive {
  double step = 0.0;       // Pa gauge
  double amplitude = 0.0;  // Pa
  double frequency = 0.0;  // Hz (0: no sine)
};

struct ValveTraceOptions {
  double duration = 2e-3;  // s
  int samples = 2000;      // uniform samples over [0, duration]
  double relative_tolerance = 1e-8;
  double seat_velocity_threshold = 1e-4;  // m/s
  double regularization_pressure = 1.0;   // Pa
  void validate() const;
};

struct ValveTrace {
  std::vector<double> time;                       // s
  std::vector<double> upstream_pressure;          // Pa abs
  std::vector<std::vector<double>> lift;          // [valve][sample] m
  std::vector<std::vector<double>> velocity;      // [valve][sample] m/s
  std::vector<std::vector<double>> mass_flow;     // [valve][sample] kg/s, forward > 0
  std::vector<double> forward_mass;               // kg per valve over the run
  std::vector<double> reverse_mass;               // kg per valve over the run
  std::vector<long> impacts;                      // per valve
  std::vector<long> lift_offs;                    // per valve
  std::vector<std::vector<double>> impact_times;  // [valve] s
  SolverStats stats;
};

/// Integrates the valves (in parallel between the two reservoirs).
ValveTrace valve_response(const std::vector<Valve>& valves, const Gas& gas, const ValveDrive& drive,
                          const ValveTraceOptions& options = {});

/// Sine test summary at one frequency: cycle means over the last of `cycles`.
struct ValveSinePoint {
  double frequency = 0.0;          // Hz
  double max_lift = 0.0;           // m
  double forward_mass_flow = 0.0;  // kg/s, mean of max(m, 0)
  double reverse_mass_flow = 0.0;  // kg/s, mean of max(-m, 0)
  double net_mass_flow = 0.0;      // kg/s
};
/// Figures 4-16/4-17: upstream gauge pressure amplitude*sin(2 pi f t).
std::vector<ValveSinePoint> valve_sine_sweep(const Valve& valve, const Gas& gas, double amplitude,
                                             const std::vector<double>& frequencies, int cycles = 6,
                                             double relative_tolerance = 1e-7);

}  // namespace microcomp::lumped
