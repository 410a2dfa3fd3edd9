// Synthetic data for the fit tests: known parameters plus Gaussian noise from a
// fixed seed, so every run sees the same numbers.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "microcomp/physics/gas.hpp"

namespace microcomp::fit::test {

/// Appendix B air: mu = 1.983e-5 Pa s, rho = 1.225 kg/m^3 (the physics::Gas defaults).
inline const physics::Gas kAir{};

/// n points evenly spaced on [lo, hi] (n >= 2).
inline std::vector<double> linspace(double lo, double hi, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1);
  return v;
}

/// Gaussian noise source with a fixed seed.
class Noise {
 public:
  explicit Noise(unsigned seed) : rng_(seed) {}
  /// A draw from N(0, sigma^2).
  double operator()(double sigma) { return sigma * normal_(rng_); }

 private:
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

/// |got - want| / |want|
inline double rel_err(double got, double want) { return std::abs(got - want) / std::abs(want); }

}  // namespace microcomp::fit::test
