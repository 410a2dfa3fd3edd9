#include "microcomp/lumped/performance.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <sstream>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "microcomp/lumped/theory.hpp"

namespace microcomp::lumped {
namespace {

int thread_count(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

/// Runs body(i) for i in [0, n) with OpenMP; each i writes only its own slot,
/// so the results do not depend on the thread count. The first exception (by
/// index) is rethrown after the loop.
template <class Body>
void parallel_points(std::size_t n, int threads, const PointProgress& progress, Body body) {
  std::vector<std::exception_ptr> errors(n);
  const long nn = static_cast<long>(n);
  int done = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(thread_count(threads))
  for (long i = 0; i < nn; ++i) {
    try {
      body(static_cast<std::size_t>(i));
    } catch (...) {
      errors[static_cast<std::size_t>(i)] = std::current_exception();
    }
    if (progress) {
#pragma omp critical(microcomp_sweep_progress)
      progress(++done, static_cast<int>(nn));
    }
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

double nominal_stroke(const Stage& s) {
  if (s.stroke_model == StrokeModel::constant) return s.stroke_volume;
  if (s.stroke_model == StrokeModel::dynamic)
    return 2.0 * std::abs(s.modal_electrical_compliance()) * s.drive_amplitude;
  return 2.0 * s.electrical_compliance * s.drive_amplitude;
}

}  // namespace

std::vector<OperatingPoint> performance_curve(const Compressor& compressor,
                                              const std::vector<double>& back_pressures,
                                              const SolverOptions& options, int threads,
                                              const PointProgress& progress) {
  compressor.validate();
  options.validate();
  std::vector<OperatingPoint> out(back_pressures.size());
  parallel_points(back_pressures.size(), threads, progress, [&](std::size_t i) {
    out[i] = solve_periodic(compressor, back_pressures[i], options);
  });
  return out;
}

void MaxPressureOptions::validate() const {
  MICROCOMP_REQUIRE(std::isfinite(pressure_tolerance) && pressure_tolerance > 0.0,
                    "search.pressure_tolerance",
                    "must be > 0 Pa, got " + format_number(pressure_tolerance));
  MICROCOMP_REQUIRE(max_iterations >= 1, "search.max_iterations", "must be >= 1");
  MICROCOMP_REQUIRE(std::isfinite(upper_bound) && upper_bound >= 0.0, "search.upper_bound",
                    "must be >= 0 Pa, got " + format_number(upper_bound));
  MICROCOMP_REQUIRE(scan_intervals >= 1, "search.scan_intervals",
                    "must be >= 1, got " + std::to_string(scan_intervals));
}

namespace {

// Brent's method on a bracket fa > 0 >= fb (Brent 1973, zero): b ends at the root
// within tol; returns false if max_iterations ran out first.
bool brent_root(const std::function<double(double)>& g, double& a, double& fa, double& b,
                double& fb, double tol, int max_iterations) {
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < max_iterations; ++it) {
    if ((fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0)) {
      c = a;
      fc = fa;
      d = b - a;
      e = d;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0.0) {
      return true;
    }
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      double p, q;
      const double s = fb / fa;
      if (a == c) {
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {
        const double qq = fa / fc, rr = fb / fc;
        p = s * (2.0 * m * qq * (qq - rr) - (b - a) * (rr - 1.0));
        q = (qq - 1.0) * (rr - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      p = std::abs(p);
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = d;
      }
    } else {
      d = m;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : (m > 0.0 ? tol : -tol);
    fb = g(b);
  }
  return false;
}

}  // namespace

ZeroCrossingScan scan_zero_crossings(const std::function<double(double)>& g, double g0,
                                     double upper, double limit, int intervals, double tolerance,
                                     int max_iterations) {
  MICROCOMP_REQUIRE(intervals >= 1, "search.scan_intervals", "must be >= 1");
  MICROCOMP_REQUIRE(std::isfinite(upper) && upper > 0.0, "search.upper_bound", "must be > 0");
  ZeroCrossingScan scan;
  std::vector<double> x = {0.0}, y = {g0};
  double top = upper;
  for (;;) {
    // [0, upper] in `intervals` steps; a doubled range adds its upper half at
    // the doubled step, so the grid is always about `intervals` steps of its top
    const double from = x.back();
    const int steps = from == 0.0 ? intervals : std::max(1, intervals / 2);
    for (int k = 1; k <= steps; ++k) {
      x.push_back(k == steps ? top : from + (top - from) * k / steps);
      y.push_back(g(x.back()));
    }
    bool falls = false;
    for (std::size_t i = 0; i + 1 < y.size(); ++i) falls = falls || (y[i] > 0.0 && y[i + 1] <= 0.0);
    if (falls || top >= limit) break;
    top = std::min(2.0 * top, limit);
  }
  scan.scanned_to = x.back();
  // Refine every sign change; Brent wants a > 0 >= b, so a rising change is
  // refined on -g.
  for (std::size_t i = 0; i + 1 < y.size(); ++i) {
    const bool falling = y[i] > 0.0 && y[i + 1] <= 0.0;
    const bool rising = y[i] <= 0.0 && y[i + 1] > 0.0;
    if (!falling && !rising) continue;
    if (rising && !scan.found) continue;  // g starts at or below zero: not a crossing of ours
    const double sign = falling ? 1.0 : -1.0;
    auto h = [&](double v) { return sign * g(v); };
    double a = x[i], fa = sign * y[i], b = x[i + 1], fb = sign * y[i + 1];
    if (rising && fa == 0.0) continue;  // the root is the grid point, already counted
    scan.converged = brent_root(h, a, fa, b, fb, tolerance, max_iterations) && scan.converged;
    if (!scan.found) {
      scan.found = true;
      scan.first = b;
    } else {
      scan.further.push_back(b);
    }
  }
  return scan;
}

MaxPressureResult max_pressure_rise(const Compressor& compressor, const SolverOptions& options,
                                    const MaxPressureOptions& search) {
  compressor.validate();
  options.validate();
  search.validate();
  MaxPressureResult r;
  const double p0 = compressor.gas.ambient_pressure;
  double fscale = 0.0;
  for (const Stage& s : compressor.stages)
    fscale = std::max(fscale, compressor.gas.density * nominal_stroke(s) * s.frequency);
  if (!(fscale > 0.0)) fscale = 1e-12;

  struct Eval {
    double bp;
    OperatingPoint op;
  };
  std::vector<Eval> evals;
  bool all_converged = true;
  auto g = [&](double bp) {
    const PeriodicState* warm = nullptr;
    double best = std::numeric_limits<double>::infinity();
    for (const Eval& e : evals)
      if (std::abs(e.bp - bp) < best) {
        best = std::abs(e.bp - bp);
        warm = &e.op.state;
      }
    OperatingPoint op = solve_periodic(compressor, bp, options, warm);
    ++r.evaluations;
    r.total_cycles += op.cycles;
    r.stats += op.stats;
    all_converged = all_converged && op.converged;
    const ValveResult& last = op.valves.back();
    double value = op.outlet_mass_flow;
    if (last.forward_mass_flow == 0.0 && last.reverse_mass_flow == 0.0) {
      // plateau: the outlet valve never opened and nothing leaked; use the deficit
      const double pmax = op.nodes.back().max_pressure;
      value = -(p0 + bp - pmax) / p0 * fscale;
    }
    evals.push_back({bp, std::move(op)});
    // the flow falls to zero tangentially (and may stay a hair below zero over a
    // range where the outlet valve opens but closes late): the cube root keeps the
    // same root and sign but makes the approach near-linear for Brent's steps
    return std::cbrt(value / fscale);
  };

  const double fa = g(0.0);
  r.at_zero_back_pressure = evals.back().op;
  r.flow_at_zero_back_pressure = r.at_zero_back_pressure.outlet_mass_flow;
  if (!(r.flow_at_zero_back_pressure > 0.0)) {
    r.pumps_forward = false;
    r.converged = all_converged;
    r.max_pressure_rise = 0.0;
    r.max_pressure_ratio = 1.0;
    r.at_max_pressure = r.at_zero_back_pressure;
    r.message = "does not pump forward: mean outlet flow " +
                format_number(r.flow_at_zero_back_pressure) + " kg/s <= 0 at zero back pressure";
    return r;
  }
  r.pumps_forward = true;
  double upper = search.upper_bound;
  if (upper <= 0.0) {
    std::vector<ChamberVolumes> ch;
    for (const Stage& s : compressor.stages) ch.push_back({nominal_stroke(s), s.dead_volume});
    const double ratio =
        total_pressure_ratio_with_interconnects(ch, {}, compressor.gas.polytropic_index);
    upper = 1.05 * (ratio - 1.0) * p0 + 1000.0;
  }
  const ZeroCrossingScan scan =
      scan_zero_crossings(g, fa, upper, 50.0 * p0, search.scan_intervals,
                          0.5 * search.pressure_tolerance, search.max_iterations);
  if (!scan.found) {
    r.message = "no sign change of the outlet flow up to " + format_number(scan.scanned_to) + " Pa";
    r.at_max_pressure = evals.back().op;
    return r;
  }
  r.max_pressure_rise = scan.first;
  r.max_pressure_ratio = (p0 + scan.first) / p0;
  r.further_crossings = scan.further;
  double best = std::numeric_limits<double>::infinity();
  for (const Eval& ev : evals)
    if (std::abs(ev.bp - scan.first) < best) {
      best = std::abs(ev.bp - scan.first);
      r.at_max_pressure = ev.op;
    }
  r.converged = scan.converged && all_converged;
  r.message = scan.converged
                  ? (all_converged ? "converged"
                                   : "bracket converged, but some periodic solves hit max_cycles")
                  : "Brent iteration limit reached";
  if (!scan.further.empty()) {
    std::string list;
    for (double x : scan.further) list += (list.empty() ? "" : ", ") + format_number(x);
    r.message += "; the flow changes sign again at " + list + " Pa back pressure";
  }
  return r;
}

std::vector<FrequencyPoint> frequency_sweep(const Compressor& compressor,
                                            const std::vector<double>& frequencies,
                                            const SolverOptions& options,
                                            const MaxPressureOptions& search, int threads,
                                            const PointProgress& progress) {
  compressor.validate();
  for (std::size_t i = 0; i < frequencies.size(); ++i)
    MICROCOMP_REQUIRE(std::isfinite(frequencies[i]) && frequencies[i] > 0.0,
                      "frequencies[" + std::to_string(i) + "]",
                      "must be > 0 Hz, got " + format_number(frequencies[i]));
  std::vector<FrequencyPoint> out(frequencies.size());
  parallel_points(frequencies.size(), threads, progress, [&](std::size_t i) {
    out[i].frequency = frequencies[i];
    out[i].result = max_pressure_rise(driven_at(compressor, frequencies[i]), options, search);
  });
  return out;
}

double objective_value(const FrequencyPoint& point, SweepObjective objective) {
  const MaxPressureResult& r = point.result;
  if (!r.converged && r.pumps_forward) return -std::numeric_limits<double>::infinity();
  return objective == SweepObjective::pressure_rise ? r.max_pressure_rise
                                                    : r.flow_at_zero_back_pressure;
}

namespace {

std::size_t best_index(const std::vector<FrequencyPoint>& points, SweepObjective objective) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < points.size(); ++i)
    if (objective_value(points[i], objective) > objective_value(points[best], objective)) best = i;
  return best;
}

/// Vertex of the parabola through three points (x ascending), clamped to [x0, x2].
double parabola_vertex(double x0, double y0, double x1, double y1, double x2, double y2) {
  const double d = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0);
  if (!(std::abs(d) > 0.0)) return x1;
  const double n = (x1 - x0) * (x1 - x0) * (y1 - y2) - (x1 - x2) * (x1 - x2) * (y1 - y0);
  return std::clamp(x1 - 0.5 * n / d, x0, x2);
}

}  // namespace

FrequencyPeak refine_frequency_peak(const Compressor& compressor, std::vector<FrequencyPoint> grid,
                                    SweepObjective objective, int rounds, int points,
                                    const SolverOptions& options, const MaxPressureOptions& search,
                                    int threads, const PointProgress& progress) {
  MICROCOMP_REQUIRE(!grid.empty(), "grid", "needs at least one evaluated frequency");
  MICROCOMP_REQUIRE(rounds >= 0 && points >= 1, "rounds", "rounds >= 0 and points >= 1 are needed");
  auto by_frequency = [](const FrequencyPoint& a, const FrequencyPoint& b) {
    return a.frequency < b.frequency;
  };
  std::sort(grid.begin(), grid.end(), by_frequency);
  FrequencyPeak peak;
  for (int round = 0; round < rounds && grid.size() >= 2; ++round) {
    const std::size_t i = best_index(grid, objective);
    const double lo = grid[i == 0 ? 0 : i - 1].frequency;
    const double hi = grid[std::min(i + 1, grid.size() - 1)].frequency;
    std::vector<double> fresh;
    for (int k = 1; k <= points; ++k) {
      const double f = lo + (hi - lo) * k / (points + 1);
      const bool known = std::any_of(grid.begin(), grid.end(), [&](const FrequencyPoint& p) {
        return std::abs(p.frequency - f) <= 1e-9 * f;
      });
      if (!known) fresh.push_back(f);
    }
    for (FrequencyPoint& p : frequency_sweep(compressor, fresh, options, search, threads, progress))
      grid.push_back(std::move(p));
    std::sort(grid.begin(), grid.end(), by_frequency);
  }
  const std::size_t i = best_index(grid, objective);
  peak.frequency = grid[i].frequency;
  if (i > 0 && i + 1 < grid.size()) {
    const FrequencyPoint &a = grid[i - 1], &b = grid[i], &c = grid[i + 1];
    peak.bracket = c.frequency - a.frequency;
    if (std::isfinite(objective_value(a, objective)) &&
        std::isfinite(objective_value(c, objective)))
      peak.frequency = parabola_vertex(a.frequency, objective_value(a, objective), b.frequency,
                                       objective_value(b, objective), c.frequency,
                                       objective_value(c, objective));
  } else if (grid.size() >= 2) {
    peak.bracket =
        i == 0 ? grid[1].frequency - grid[0].frequency : grid[i].frequency - grid[i - 1].frequency;
  }
  peak.points = std::move(grid);
  return peak;
}

std::vector<PhaseMapPoint> phase_frequency_map(const Compressor& two_stage, double f1,
                                               const std::vector<double>& ratios,
                                               const std::vector<double>& phases,
                                               const SolverOptions& options,
                                               const MaxPressureOptions& search, int threads,
                                               const PointProgress& progress) {
  two_stage.validate();
  MICROCOMP_REQUIRE(
      two_stage.stages.size() == 2, "stages",
      "the phase map needs exactly 2 stages, got " + std::to_string(two_stage.stages.size()));
  MICROCOMP_REQUIRE(std::isfinite(f1) && f1 > 0.0, "f1",
                    "must be > 0 Hz, got " + format_number(f1));
  for (std::size_t i = 0; i < ratios.size(); ++i)
    MICROCOMP_REQUIRE(std::isfinite(ratios[i]) && ratios[i] > 0.0,
                      "ratios[" + std::to_string(i) + "]",
                      "must be > 0, got " + format_number(ratios[i]));
  std::vector<PhaseMapPoint> out(ratios.size() * phases.size());
  parallel_points(out.size(), threads, progress, [&](std::size_t k) {
    const std::size_t i = k / phases.size(), j = k % phases.size();
    Compressor c = two_stage;
    const double drive_phase = c.stages[0].drive_phase;
    c.stages[0].set_drive(f1, drive_phase);
    c.stages[1].set_drive(ratios[i] * f1, drive_phase + phases[j]);
    out[k].frequency_ratio = ratios[i];
    out[k].phase = phases[j];
    out[k].result = max_pressure_rise(c, options, search);
  });
  return out;
}

}  // namespace microcomp::lumped
