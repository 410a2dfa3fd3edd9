// The steady harmonic response of a linear structure as a sum over its modes:
// one response quantity (a displacement, a displaced volume) per unit of one
// drive load, evaluated at any frequency. Used wherever a response derived by
// a plate model is needed at frequencies other than the one it was derived at.
#pragma once

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace microcomp {

/// H(omega) = r + sum_k a_k / (omega_k^2 - omega^2 + 2 i zeta omega_k omega):
/// modal superposition with the same damping ratio zeta on every mode, and r
/// the static contribution of the modes left out (residual flexibility:
/// the static response minus sum_k a_k / omega_k^2). With mass-normalised
/// modes phi_k and a drive load vector f, a_k = (c^T phi_k)(phi_k^T f) for a
/// response c^T x. For a drive F cos(omega t) the response is Re(H F e^{i omega t}).
struct ModalReceptance {
  double damping_ratio = 0.0;         // zeta, 0 <= zeta < 1
  double residual = 0.0;              // r, response per unit load
  std::vector<double> omega_squared;  // omega_k^2, rad^2/s^2, > 0
  std::vector<double> modal_weight;   // a_k, response per unit load times rad^2/s^2

  /// H at frequency_hz (Hz).
  std::complex<double> at(double frequency_hz) const {
    const double om = 2.0 * std::numbers::pi * frequency_hz;
    std::complex<double> h(residual, 0.0);
    for (std::size_t k = 0; k < omega_squared.size(); ++k) {
      const double omk = std::sqrt(omega_squared[k]);
      h += modal_weight[k] /
           std::complex<double>(omega_squared[k] - om * om, 2.0 * damping_ratio * omk * om);
    }
    return h;
  }
  /// H at zero frequency: the static response per unit load.
  double static_value() const {
    double h = residual;
    for (std::size_t k = 0; k < omega_squared.size(); ++k) h += modal_weight[k] / omega_squared[k];
    return h;
  }
};

}  // namespace microcomp
