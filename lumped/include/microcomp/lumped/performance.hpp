// Performance of a compressor over operating points: flow vs back pressure,
// maximum pressure at zero flow, frequency sweeps, and the stage-1/stage-2
// frequency-ratio and phase map (Figure 4-28). Every point is an independent
// periodic solve (solve_periodic, cold start), so points run in parallel with
// OpenMP and give results identical to a serial run.
#pragma once

#include <functional>
#include <vector>

#include "microcomp/lumped/compressor.hpp"

namespace microcomp::lumped {

/// Called with (points done, points in the sweep) after each point, one call at a
/// time whatever the thread count (progress reporting); empty = no calls.
using PointProgress = std::function<void(int done, int total)>;

/// Flow vs back pressure: one OperatingPoint per entry of back_pressures (Pa
/// gauge), same order. threads <= 0: OpenMP default; 1: serial.
std::vector<OperatingPoint> performance_curve(const Compressor& compressor,
                                              const std::vector<double>& back_pressures,
                                              const SolverOptions& options = {}, int threads = 0,
                                              const PointProgress& progress = {});

struct MaxPressureOptions {
  double pressure_tolerance = 1.0;  // Pa, on the zero-flow back pressure
  int max_iterations = 60;          // Brent iterations per crossing
  double upper_bound = 0.0;         // Pa gauge; 0 = 1.05 x the Eq. 4-5/4-24 theory + 1 kPa
  int scan_intervals = 8;           // equal steps of the scan over [0, upper_bound]
  void validate() const;
};

/// The sign changes of a function g(x) on [0, upper]: g on `intervals` equal
/// steps, scanned upward (while g stays > 0 at the top the range doubles, up to
/// `limit`), and each sign change between two grid points refined by Brent's
/// method to `tolerance`. Two changes inside one step are not seen: the grid is
/// the scan's resolution. g(0) = g0 is given (the caller has it).
struct ZeroCrossingScan {
  bool found = false;           // g falls from > 0 to <= 0 somewhere on the scan
  double first = 0.0;           // the lowest such x
  std::vector<double> further;  // every later sign change (either way), ascending
  bool converged = true;        // every refinement met the tolerance
  double scanned_to = 0.0;      // the top of the scan
};
ZeroCrossingScan scan_zero_crossings(const std::function<double(double)>& g, double g0,
                                     double upper, double limit, int intervals, double tolerance,
                                     int max_iterations);

/// Maximum pressure rise: the lowest back pressure where the cycle-mean outlet
/// flow falls to zero (scan_zero_crossings on g(bp)). g is the mean outlet flow;
/// where the outlet valve neither opens nor leaks (flow exactly 0 on a plateau) g
/// is the deficit -(P_out - max P_upstream) * rho0 V_s f / P0, so g is continuous.
/// The flow may come back above zero at higher back pressures (a multi-valued
/// curve): every further crossing is kept in `further_crossings`. Brent works on
/// cbrt(g / (rho0 V_s f)) (same roots and signs; the flow falls to zero
/// tangentially, which would make Brent crawl). Each evaluation is warm-started
/// from the nearest previous one.
struct MaxPressureResult {
  bool converged = false;
  std::string message = "not solved";
  bool pumps_forward = false;               // g(0) > 0
  double max_pressure_rise = 0.0;           // Pa gauge
  double max_pressure_ratio = 0.0;          // (P0 + rise)/P0
  double flow_at_zero_back_pressure = 0.0;  // kg/s
  std::vector<double> further_crossings;    // Pa gauge: later sign changes of the flow
  int evaluations = 0;                      // periodic solves
  int total_cycles = 0;                     // summed over evaluations
  OperatingPoint at_zero_back_pressure;
  OperatingPoint at_max_pressure;  // last evaluation nearest the root
  SolverStats stats;
};
MaxPressureResult max_pressure_rise(const Compressor& compressor, const SolverOptions& options = {},
                                    const MaxPressureOptions& search = {});

/// One frequency of a sweep: all stage frequencies scaled so stage 1 runs at f
/// (Stage::set_drive).
struct FrequencyPoint {
  double frequency = 0.0;  // Hz, stage 1
  MaxPressureResult result;
};
std::vector<FrequencyPoint> frequency_sweep(const Compressor& compressor,
                                            const std::vector<double>& frequencies,
                                            const SolverOptions& options = {},
                                            const MaxPressureOptions& search = {}, int threads = 0,
                                            const PointProgress& progress = {});

/// What a frequency sweep looks for: the drive frequency of the largest
/// zero-flow pressure rise, or of the largest flow at zero back pressure.
enum class SweepObjective { pressure_rise, free_flow };

/// The objective's value at one point of a sweep (Pa or kg/s); -inf where the
/// point did not converge (a survey leaves it out).
double objective_value(const FrequencyPoint& point, SweepObjective objective);

/// Refines the best point of `grid` (a sweep, ascending frequencies): `rounds`
/// times, `points` new frequencies spread evenly over the bracket between the
/// best point's neighbours are evaluated (in parallel), and the bracket shrinks
/// to the new best point's neighbours; then a parabola through the best point and
/// its neighbours places the peak. Returns every point evaluated, grid included,
/// sorted by frequency, and the peak.
struct FrequencyPeak {
  double frequency = 0.0;  // Hz, the parabola's vertex (or the best point at an end)
  double bracket = 0.0;    // Hz, width of the last bracket: the peak's resolution
  std::vector<FrequencyPoint> points;
};
FrequencyPeak refine_frequency_peak(const Compressor& compressor, std::vector<FrequencyPoint> grid,
                                    SweepObjective objective, int rounds = 2, int points = 6,
                                    const SolverOptions& options = {},
                                    const MaxPressureOptions& search = {}, int threads = 0,
                                    const PointProgress& progress = {});

/// Figure 4-28: two-stage compressor, stage 1 at f1, stage 2 at ratio*f1, its
/// drive voltage `phase` (rad) ahead of stage 1's (Stage::set_drive: a stroke
/// with a volume_per_volt is re-derived at each frequency). Row-major: [ratio][phase].
struct PhaseMapPoint {
  double frequency_ratio = 1.0;  // f2 / f1
  double phase = 0.0;            // rad, stage 2 phase minus stage 1 phase
  MaxPressureResult result;
};
std::vector<PhaseMapPoint> phase_frequency_map(const Compressor& two_stage, double f1,
                                               const std::vector<double>& ratios,
                                               const std::vector<double>& phases,
                                               const SolverOptions& options = {},
                                               const MaxPressureOptions& search = {},
                                               int threads = 0, const PointProgress& progress = {});

}  // namespace microcomp::lumped
