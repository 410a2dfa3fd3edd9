// Independent references for the fem tests: homogeneous plates and the Bessel
// frequency equations of circular plates (no code shared with fem/src).
#pragma once

#include <cmath>
#include <functional>

#include "microcomp/fem/laminate.hpp"

namespace microcomp::fem::testing {

struct HomogeneousPlate {
  double E = 70e9, nu = 0.3, rho = 2700.0, t = 0.1e-3, a = 10e-3;  // aluminium-like, t/a = 0.01
  double D() const { return E * t * t * t / (12.0 * (1.0 - nu * nu)); }
  Laminate laminate(EdgeCondition edge) const {
    Laminate lam;
    lam.outer_radius = a;
    lam.edge = edge;
    AnnularLayer L;
    L.name = "plate";
    L.youngs_modulus = E;
    L.poisson_ratio = nu;
    L.density = rho;
    L.thickness = t;
    L.r_outer = a;
    lam.layers = {L};
    return lam;
  }
};

/// Root of f in [lo, hi] by bisection (f changes sign there).
inline double bisect(const std::function<double(double)>& f, double lo, double hi) {
  double flo = f(lo);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi), fm = f(mid);
    if ((fm < 0) == (flo < 0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

/// Axisymmetric frequency parameter lambda^2 (omega = lambda^2/a^2 sqrt(D/(rho t)))
/// of a clamped plate: J0(x) I1(x) + I0(x) J1(x) = 0, root in [lo, hi].
inline double clamped_lambda2(double lo, double hi) {
  const double x = bisect(
      [](double s) {
        return std::cyl_bessel_j(0.0, s) * std::cyl_bessel_i(1.0, s) +
               std::cyl_bessel_i(0.0, s) * std::cyl_bessel_j(1.0, s);
      },
      lo, hi);
  return x * x;
}

/// Simply supported: 2 J0 I0 - (1 - nu)/x (J0 I1 + I0 J1) = 0 (w = M_r = 0 at a).
inline double simply_supported_lambda2(double nu, double lo, double hi) {
  const double x = bisect(
      [nu](double s) {
        const double j0 = std::cyl_bessel_j(0.0, s), j1 = std::cyl_bessel_j(1.0, s);
        const double i0 = std::cyl_bessel_i(0.0, s), i1 = std::cyl_bessel_i(1.0, s);
        return 2.0 * j0 * i0 - (1.0 - nu) / s * (j0 * i1 + i0 * j1);
      },
      lo, hi);
  return x * x;
}

}  // namespace microcomp::fem::testing
