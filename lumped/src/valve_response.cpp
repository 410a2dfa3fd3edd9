#include "microcomp/lumped/valve_response.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "network.hpp"

namespace microcomp::lumped {
namespace {

void check_valves(const std::vector<Valve>& valves) {
  MICROCOMP_REQUIRE(!valves.empty(), "valves", "at least one valve is needed");
  for (std::size_t i = 0; i < valves.size(); ++i) {
    const std::string f = "valves[" + std::to_string(i) + "]";
    valves[i].validate(f);
    MICROCOMP_REQUIRE(valves[i].response == ValveResponse::dynamic, f + ".response",
                      "the valve test integrates plate dynamics; it needs a dynamic valve");
  }
}

}  // namespace

void ValveTraceOptions::validate() const {
  MICROCOMP_REQUIRE(std::isfinite(duration) && duration > 0.0, "options.duration",
                    "must be > 0 s, got " + format_number(duration));
  MICROCOMP_REQUIRE(samples >= 2, "options.samples",
                    "must be >= 2, got " + std::to_string(samples));
  MICROCOMP_REQUIRE(relative_tolerance > 0.0 && relative_tolerance < 0.1,
                    "options.relative_tolerance",
                    "must be in (0, 0.1), got " + format_number(relative_tolerance));
  MICROCOMP_REQUIRE(seat_velocity_threshold >= 0.0, "options.seat_velocity_threshold",
                    "must be >= 0 m/s");
  MICROCOMP_REQUIRE(regularization_pressure > 0.0, "options.regularization_pressure",
                    "must be > 0 Pa");
}

ValveTrace valve_response(const std::vector<Valve>& valves, const Gas& gas, const ValveDrive& drive,
                          const ValveTraceOptions& options) {
  check_valves(valves);
  gas.validate();
  options.validate();
  MICROCOMP_REQUIRE(std::isfinite(drive.step) && std::isfinite(drive.amplitude) &&
                        std::isfinite(drive.frequency) && drive.frequency >= 0.0,
                    "drive", "step, amplitude must be finite and frequency >= 0");
  detail::Network net(gas, options.regularization_pressure);
  const int up = net.add_reservoir("upstream", gas.ambient_pressure + drive.step, drive.amplitude,
                                   drive.frequency);
  const int dn = net.add_reservoir("downstream", gas.ambient_pressure);
  for (const Valve& v : valves) net.add_link(v, up, dn);
  detail::IntegratorSettings st;
  st.relative_tolerance = options.relative_tolerance;
  st.seat_velocity_threshold = options.seat_velocity_threshold;
  st.max_steps = 50'000'000;
  st.max_events = 10'000'000;
  st.quadrature_scale = 1e-9;
  st.record_impact_times = true;
  {
    // resolve the plate's natural period and the sine drive with >= 40 steps
    double fn = 0.0;
    for (const Valve& v : valves)
      fn = std::max(fn, std::sqrt(v.stiffness / v.effective_mass) / (2.0 * std::numbers::pi));
    st.max_step = 1.0 / (40.0 * std::max(fn, drive.frequency));
  }
  detail::Integrator integ(net, st);
  std::vector<double> y(net.state_size(), 0.0);
  const std::size_t nl = valves.size();
  ValveTrace out;
  out.lift.assign(nl, {});
  out.velocity.assign(nl, {});
  out.mass_flow.assign(nl, {});
  std::vector<double> ys(y.size());
  auto record = [&](double t, const double* s) {
    out.time.push_back(t);
    out.upstream_pressure.push_back(net.pressure(up, t, s));
    for (std::size_t k = 0; k < nl; ++k) {
      const int i = net.links()[k].state;
      out.lift[k].push_back(net.lift(int(k), s));
      out.velocity[k].push_back(s[i + 1]);
      out.mass_flow[k].push_back(net.flow(int(k), t, s));
    }
  };
  net.settle_modes(0.0, y);
  record(0.0, y.data());
  int next = 1;
  const int ns = options.samples - 1;
  auto observer = [&](double ta, double tb, const double*) {
    while (next <= ns) {
      const double ts = options.duration * next / ns;
      if (ts > tb) break;
      if (ts >= ta) {
        integ.interpolate(ts, ys.data());
        record(ts, ys.data());
      }
      ++next;
    }
  };
  integ.run(0.0, options.duration, y, out.forward_mass, out.reverse_mass, observer, "valve test");
  out.impacts = integ.events().impacts;
  out.lift_offs = integ.events().lift_offs;
  out.impact_times = integ.events().impact_times;
  out.stats = integ.stats();
  for (std::size_t k = 0; k < nl; ++k) {
    out.stats.impacts += out.impacts[k];
    out.stats.lift_offs += out.lift_offs[k];
  }
  return out;
}

std::vector<ValveSinePoint> valve_sine_sweep(const Valve& valve, const Gas& gas, double amplitude,
                                             const std::vector<double>& frequencies, int cycles,
                                             double relative_tolerance) {
  check_valves({valve});
  gas.validate();
  MICROCOMP_REQUIRE(std::isfinite(amplitude) && amplitude > 0.0, "amplitude", "must be > 0 Pa");
  MICROCOMP_REQUIRE(cycles >= 2, "cycles", "must be >= 2, got " + std::to_string(cycles));
  std::vector<ValveSinePoint> out;
  for (std::size_t i = 0; i < frequencies.size(); ++i) {
    const double f = frequencies[i];
    MICROCOMP_REQUIRE(std::isfinite(f) && f > 0.0, "frequencies[" + std::to_string(i) + "]",
                      "must be > 0 Hz, got " + format_number(f));
    detail::Network net(gas, 1.0);
    const int up = net.add_reservoir("upstream", gas.ambient_pressure, amplitude, f);
    const int dn = net.add_reservoir("downstream", gas.ambient_pressure);
    net.add_link(valve, up, dn);
    detail::IntegratorSettings st;
    st.relative_tolerance = relative_tolerance;
    st.max_steps = 10'000'000;
    st.max_events = 1'000'000;
    st.quadrature_scale = 1e-6 / f;
    st.max_step = 1.0 / (40.0 * std::max(f, std::sqrt(valve.stiffness / valve.effective_mass) /
                                                (2.0 * std::numbers::pi)));
    detail::Integrator integ(net, st);
    std::vector<double> y(net.state_size(), 0.0), fw, rv;
    const double period = 1.0 / f;
    integ.run(0.0, (cycles - 1) * period, y, fw, rv, nullptr, "valve sine warm-up");
    double zmax = 0.0;
    auto observer = [&](double, double, const double* s) { zmax = std::max(zmax, net.lift(0, s)); };
    integ.run((cycles - 1) * period, cycles * period, y, fw, rv, observer, "valve sine cycle");
    ValveSinePoint p;
    p.frequency = f;
    p.max_lift = zmax;
    p.forward_mass_flow = fw[0] / period;
    p.reverse_mass_flow = rv[0] / period;
    p.net_mass_flow = (fw[0] - rv[0]) / period;
    out.push_back(p);
  }
  return out;
}

}  // namespace microcomp::lumped
