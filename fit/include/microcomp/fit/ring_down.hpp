// Damping ratio, frequency and effective mass of the valve plate from a
// ring-down record (Section 3.2.6, Eq. 3-33 to 3-37, Table 3-10).
//
// The plate is m z'' + c z' + k z = F (Eq. 3-33); released from a step it rings
// down as the damped sinusoid
//   x(t) = A exp(-zeta omega t) cos(omega_d t + phi) + x_inf,
//   omega = 2 pi f,  omega_d = omega sqrt(1 - zeta^2),
// fitted to the whole record for A, zeta (0 < zeta < 1), f (> 0), phi, x_inf.
// Given the stiffness k, m_eff = k / omega^2 (Eq. 3-36). Time t in the model
// runs from the record's first sample, so A and phi refer to that instant.
//
// Cross-check from the extrema alone (no fit): log decrement
//   delta = (1/n) ln|x_1 / x_(n+1)|   (Eq. 3-34),  zeta = delta / sqrt(4 pi^2 + delta^2)  (Eq.
//   3-35)
// and f_d = 1 / (t_x2 - t_x1) from the peak spacing (Eq. 3-37). The amplitudes
// are taken as differences of successive extrema (peak minus following trough),
// which removes the unknown x_inf exactly; delta is the least-squares slope of
// ln(amplitude) over the extrema that stand above 20% of the first one.
#pragma once

#include <optional>
#include <vector>

#include "microcomp/fit/fit_result.hpp"

namespace microcomp::fit {

struct RingDownRecord {
  std::vector<double> time;          // t, s, strictly increasing
  std::vector<double> displacement;  // x, any length unit but SI m for m_eff-free use
  double sigma = 0.0;                // 1-sigma of x, m; 0 = unknown
};

struct RingDownOptions {
  FitOptions fit;
  std::optional<double> stiffness;  // k, N/m: gives m_eff = k / omega^2 (Eq. 3-36)
  /// First guesses; default: from zero crossings and the log decrement.
  std::optional<double> frequency_guess;      // f, Hz
  std::optional<double> damping_ratio_guess;  // zeta, -
};

struct LogDecrement {
  bool ok = false;                 // false: fewer than two usable extrema
  int extrema = 0;                 // extrema used
  double delta = 0.0;              // Eq. 3-34, per period
  double damping_ratio = 0.0;      // Eq. 3-35
  double damped_frequency = 0.0;   // f_d, Hz, Eq. 3-37 (mean extremum spacing)
  double natural_frequency = 0.0;  // f = f_d / sqrt(1 - zeta^2), Hz
};

/// The extrema-based cross-check (Eq. 3-34, 3-35, 3-37) on its own.
/// Throws InputError on bad records (see fit_ring_down).
LogDecrement log_decrement(const RingDownRecord& record);

struct RingDownFit {
  FitResult fit;  // parameters A [m], zeta [-], f [Hz], phi [rad], x_inf [m];
                  // derived f_d [Hz], omega [rad/s], m_eff [kg] (if k given)
  Estimate amplitude, damping_ratio, natural_frequency, phase, offset;
  std::optional<Estimate> effective_mass;  // k / omega^2, kg
  LogDecrement log_decrement;              // the cross-check
};

/// x(t) of the model above (shared by fit and tests).
double damped_sinusoid(double t, double amplitude, double damping_ratio, double natural_frequency,
                       double phase, double offset);

/// Fits the damped sinusoid. Throws InputError for fewer than 5 samples,
/// non-finite or non-increasing times ("record.time[i]"), size mismatch, or a
/// record without at least two zero crossings (no oscillation to fit).
RingDownFit fit_ring_down(const RingDownRecord& record, const RingDownOptions& options = {});

}  // namespace microcomp::fit
