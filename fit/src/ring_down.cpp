#include "microcomp/fit/ring_down.hpp"

#include <ceres/autodiff_cost_function.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solve.hpp"

namespace microcomp::fit {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// x(t) = A exp(-zeta omega t) cos(omega_d t + phi) + x_inf, omega_d = omega sqrt(1 - zeta^2)
template <typename T>
T damped_sinusoid_model(double t, const T& a, const T& zeta, const T& f, const T& phi,
                        const T& x_inf) {
  using std::cos;
  using std::exp;
  using std::sqrt;
  const T omega = kTwoPi * f;
  const T omega_d = omega * sqrt(1.0 - zeta * zeta);
  return a * exp(-zeta * omega * t) * cos(omega_d * t + phi) + x_inf;
}

// One sample; u = (A/a_scale, zeta, f/f_scale, phi, x_inf/a_scale); t from the first sample.
struct RingDownResidual {
  double t, x, a_scale, f_scale, inverse_scale;
  template <typename T>
  bool operator()(const T* u, T* r) const {
    r[0] =
        (damped_sinusoid_model(t, u[0] * a_scale, u[1], u[2] * f_scale, u[3], u[4] * a_scale) - x) *
        inverse_scale;
    return true;
  }
};

void check_record(const RingDownRecord& rec) {
  MICROCOMP_REQUIRE(rec.time.size() == rec.displacement.size(), "record.displacement",
                    "has " + std::to_string(rec.displacement.size()) +
                        " samples but record.time has " + std::to_string(rec.time.size()));
  detail::require_enough_points(rec.time.size(), 5, "record.time");
  for (std::size_t i = 0; i < rec.time.size(); ++i) {
    detail::require_finite(rec.time[i], "record.time[" + std::to_string(i) + "]");
    detail::require_finite(rec.displacement[i], "record.displacement[" + std::to_string(i) + "]");
    if (i > 0)
      MICROCOMP_REQUIRE(rec.time[i] > rec.time[i - 1], "record.time[" + std::to_string(i) + "]",
                        "times must increase strictly (" + std::to_string(rec.time[i - 1]) +
                            " then " + std::to_string(rec.time[i]) + " s)");
  }
  detail::require_finite(rec.sigma, "record.sigma");
  MICROCOMP_REQUIRE(rec.sigma >= 0.0, "record.sigma", "must be >= 0 (0 = unknown)");
}

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

struct Extremum {
  double t, x;
};

// Interior extrema, one per half-cycle lobe: the lobes are delimited by sign
// changes of x - median(x) with a hysteresis of 10% of the largest excursion
// (noise of a few % cannot fake a crossing); each extremum is refined by a
// parabola through its sample and the two neighbours.
std::vector<Extremum> find_extrema(const RingDownRecord& rec) {
  const auto& t = rec.time;
  const auto& x = rec.displacement;
  const double x0 = median(x);
  double y_max = 0.0;
  for (double v : x) y_max = std::max(y_max, std::abs(v - x0));
  const double threshold = 0.1 * y_max;
  std::vector<Extremum> out;
  int state = 0;  // +1 above, -1 below, 0 not yet decided
  std::size_t best = 0;
  auto flush = [&](std::size_t j) {
    if (j == 0 || j + 1 >= x.size()) return;  // at the record's edge: not a true extremum
    const double ym = x[j - 1], y0 = x[j], yp = x[j + 1];
    const double den = ym - 2.0 * y0 + yp;
    double off = den != 0.0 ? 0.5 * (ym - yp) / den : 0.0;
    off = std::clamp(off, -0.5, 0.5);
    const double tv = t[j] + (off >= 0.0 ? off * (t[j + 1] - t[j]) : off * (t[j] - t[j - 1]));
    out.push_back({tv, y0 - 0.25 * (ym - yp) * off});
  };
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double y = x[i] - x0;
    const int s = y > threshold ? 1 : (y < -threshold ? -1 : 0);
    if (s != 0 && s != state) {
      if (state != 0) flush(best);
      state = s;
      best = i;
    }
    if (state != 0 && state * (x[i] - x[best]) > 0.0) best = i;
  }
  // The last lobe counts only if the signal turned back before the record ended.
  if (state != 0 && best + 1 < x.size() && state * (x[best] - x.back()) > threshold) flush(best);
  return out;
}

}  // namespace

double damped_sinusoid(double t, double amplitude, double damping_ratio, double natural_frequency,
                       double phase, double offset) {
  return damped_sinusoid_model(t, amplitude, damping_ratio, natural_frequency, phase, offset);
}

LogDecrement log_decrement(const RingDownRecord& record) {
  check_record(record);
  LogDecrement out;
  const auto e = find_extrema(record);
  out.extrema = static_cast<int>(e.size());
  if (e.size() < 3) return out;
  // Peak-to-trough amplitudes D_k = |e_k - e_(k+1)| ~ r^k, r = exp(-delta/2):
  // the unknown x_inf cancels (Eq. 3-34 with the baseline removed exactly).
  std::vector<double> k, ln_d;
  const double d0 = std::abs(e[0].x - e[1].x);
  for (std::size_t i = 0; i + 1 < e.size(); ++i) {
    const double d = std::abs(e[i].x - e[i + 1].x);
    if (d < 0.2 * d0) break;  // below, 1% noise would dominate the tail
    k.push_back(static_cast<double>(i));
    ln_d.push_back(std::log(d));
  }
  if (k.size() < 2) return out;
  const double n = static_cast<double>(k.size());
  double sk = 0, sl = 0, skk = 0, skl = 0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    sk += k[i];
    sl += ln_d[i];
    skk += k[i] * k[i];
    skl += k[i] * ln_d[i];
  }
  const double slope = (n * skl - sk * sl) / (n * skk - sk * sk);  // ln r per half period
  out.delta = -2.0 * slope;                                        // per period, Eq. 3-34
  out.damping_ratio = out.delta / std::sqrt(kTwoPi * kTwoPi + out.delta * out.delta);  // Eq. 3-35
  // Successive extrema are half a damped period apart (Eq. 3-37 over all peaks).
  const std::size_t used = k.size() + 1;
  const double half_period = (e[used - 1].t - e[0].t) / static_cast<double>(used - 1);
  out.damped_frequency = 1.0 / (2.0 * half_period);
  out.natural_frequency =
      out.damped_frequency / std::sqrt(1.0 - out.damping_ratio * out.damping_ratio);
  out.extrema = static_cast<int>(used);
  out.ok = out.damping_ratio > 0.0 && out.damping_ratio < 1.0;
  return out;
}

RingDownFit fit_ring_down(const RingDownRecord& record, const RingDownOptions& options) {
  check_record(record);
  if (options.stiffness)
    MICROCOMP_REQUIRE(std::isfinite(*options.stiffness) && *options.stiffness > 0.0,
                      "options.stiffness",
                      "must be > 0, got " + std::to_string(*options.stiffness));
  RingDownFit out;
  out.log_decrement = log_decrement(record);
  const auto& ld = out.log_decrement;
  const auto e = find_extrema(record);
  const double t0 = record.time.front();

  // First guesses from the extrema (or the options).
  MICROCOMP_REQUIRE(
      e.size() >= 2 || options.frequency_guess.has_value(), "record.displacement",
      "fewer than two oscillation extrema: no ring-down to fit (give a frequency guess?)");
  double zeta = options.damping_ratio_guess.value_or(ld.ok ? ld.damping_ratio : 0.05);
  zeta = std::clamp(zeta, 1e-3, 0.9);
  double f = 0.0;
  if (options.frequency_guess) {
    f = *options.frequency_guess;
  } else {
    const double half = (e.back().t - e.front().t) / static_cast<double>(e.size() - 1);
    f = 1.0 / (2.0 * half * std::sqrt(1.0 - zeta * zeta));
  }
  MICROCOMP_REQUIRE(std::isfinite(f) && f > 0.0, "options.frequency_guess",
                    "must be > 0, got " + std::to_string(f));
  const double omega = kTwoPi * f, omega_d = omega * std::sqrt(1.0 - zeta * zeta);
  double x_inf = median(record.displacement), amplitude = 0.0, phase = 0.0;
  if (e.size() >= 2) {
    const double r = std::exp(-zeta * omega * std::numbers::pi / omega_d);  // per half period
    x_inf = (e[1].x + r * e[0].x) / (1.0 + r);
    const double te = e[0].t - t0, ye = e[0].x - x_inf;
    // At an extremum omega_d t + phi = -asin(zeta) (+ pi below the baseline).
    amplitude = std::abs(ye) / (std::exp(-zeta * omega * te) * std::sqrt(1.0 - zeta * zeta));
    phase = -omega_d * te - std::asin(zeta) + (ye < 0.0 ? std::numbers::pi : 0.0);
    phase = std::remainder(phase, kTwoPi);
  } else {
    double y_max = 0.0;
    for (double v : record.displacement) y_max = std::max(y_max, std::abs(v - x_inf));
    amplitude = y_max;
  }
  const double a_scale = amplitude > 0.0 ? amplitude : 1.0;

  detail::ProblemSpec spec;
  spec.parameters = {
      {"A", "m", amplitude, a_scale},
      {"zeta", "-", zeta, 1.0, 1e-9, 1.0 - 1e-9},  // 0 < zeta < 1 (underdamped)
      {"f", "Hz", f, f, 1e-9 * f},                 // natural frequency > 0
      {"phi", "rad", phase, 1.0},
      {"x_inf", "m", x_inf, a_scale},
  };
  const std::size_t n = record.time.size();
  spec.points = n;
  if (record.sigma > 0.0) spec.sigmas.assign(n, record.sigma);
  spec.data_scale = a_scale;
  spec.residual_unit = "m";
  spec.add_residuals = [&](ceres::Problem& problem, double* u, const std::vector<double>& inv,
                           ceres::LossFunction* loss) {
    for (std::size_t i = 0; i < n; ++i)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<RingDownResidual, 1, 5>(new RingDownResidual{
              record.time[i] - t0, record.displacement[i], a_scale, f, inv[i]}),
          loss, u);
  };
  spec.raw_residuals = [&](const std::vector<double>& x) {
    std::vector<double> r(n);
    for (std::size_t i = 0; i < n; ++i)
      r[i] = damped_sinusoid_model(record.time[i] - t0, x[0], x[1], x[2], x[3], x[4]) -
             record.displacement[i];
    return r;
  };
  out.fit = detail::solve(spec, options.fit);
  auto& fr = out.fit;
  // Canonical form: A > 0 and phi in (-pi, pi] (A -> -A is phi -> phi + pi).
  if (fr.parameters[0].value < 0.0) {
    fr.parameters[0].value = -fr.parameters[0].value;
    fr.parameters[3].value += std::numbers::pi;
    for (std::size_t j = 0; j < 5; ++j)
      if (j != 0) {
        fr.correlation[0][j] = -fr.correlation[0][j];
        fr.correlation[j][0] = -fr.correlation[j][0];
      }
  }
  fr.parameters[3].value = std::remainder(fr.parameters[3].value, kTwoPi);
  out.amplitude = fr.parameters[0];
  out.damping_ratio = fr.parameters[1];
  out.natural_frequency = fr.parameters[2];
  out.phase = fr.parameters[3];
  out.offset = fr.parameters[4];

  const double z = out.damping_ratio.value, fn = out.natural_frequency.value;
  const double s = std::sqrt(1.0 - z * z);
  // f_d = f sqrt(1 - zeta^2), omega = 2 pi f
  fr.derived.push_back(detail::propagate(fr, "f_d", "Hz", fn * s, {0.0, -fn * z / s, s, 0.0, 0.0}));
  fr.derived.push_back(
      detail::propagate(fr, "omega", "rad/s", kTwoPi * fn, {0.0, 0.0, kTwoPi, 0.0, 0.0}));
  if (options.stiffness) {
    const double w = kTwoPi * fn;
    const double m = *options.stiffness / (w * w);  // Eq. 3-36
    out.effective_mass =
        detail::propagate(fr, "m_eff", "kg", m, {0.0, 0.0, -2.0 * m / fn, 0.0, 0.0});
    fr.derived.push_back(*out.effective_mass);
  }
  return out;
}

}  // namespace microcomp::fit
