// Parameter studies of the lumped compressor model (quasi-static limits, phase maps,
// valve response, fabricated stage), printed as tables next to the dissertation's
// values. Not a test: run by hand (a few minutes on 2 cores).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "microcomp/lumped/compressor.hpp"
#include "microcomp/lumped/performance.hpp"
#include "microcomp/lumped/theory.hpp"
#include "microcomp/lumped/units.hpp"
#include "microcomp/lumped/valve_response.hpp"

namespace ml = microcomp::lumped;

namespace {

ml::Compressor single(double f) {
  ml::Compressor c;
  ml::Stage s;
  s.stroke_volume = 3e-9;
  s.dead_volume = 1e-8;
  s.frequency = f;
  c.stages = {s};
  return c;
}

bool want(int argc, char** argv, const char* name) {
  if (argc < 2) return true;
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return true;
  return false;
}

double secs(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const double pi = std::numbers::pi;
  const double n = 1.401;
  const double th1 = ml::stage_pressure_ratio({3e-9, 1e-8}, n);
  if (argc > 1 && std::strcmp(argv[1], "conv") == 0) {
    // cycle-by-cycle convergence history
    for (double vi : {1e-8, 0.0}) {
      ml::Compressor c = single(1000);
      c.stages.push_back(c.stages[0]);
      c.stages[1].phase = pi;
      c.interconnect_volumes = {vi};
      ml::SolverOptions o;
      o.relative_tolerance = 1e-8;
      o.min_cycles = 1;
      o.max_cycles = 1;
      const ml::PeriodicState* w = nullptr;
      ml::OperatingPoint op;
      for (int k = 0; k < 400; ++k) {
        op = ml::solve_periodic(c, vi > 0 ? 20000.0 : 60000.0, o, w);
        w = &op.state;
        if (k % 20 == 0 || k > 390)
          std::printf("VI %g k %d change %.3e out %.9g  P %.6f %.6f imp %ld %ld %ld\n", vi, k,
                      op.cycle_change, op.outlet_mass_flow, op.state.node_pressures[0],
                      op.state.node_pressures.back(), op.valves[0].impacts, op.valves[1].impacts,
                      op.valves.back().impacts);
      }
    }
    return 0;
  }
  if (argc > 1 && std::strcmp(argv[1], "max1k") == 0) {
    auto t0 = std::chrono::steady_clock::now();
    ml::SolverOptions o;
    if (argc > 2) o.relative_tolerance = std::atof(argv[2]);
    if (argc > 3) o.periodic_tolerance = std::atof(argv[3]);
    auto r = ml::max_pressure_rise(single(1000), o);
    std::printf("max1k: rise %.2f ratio %.5f evals %d cycles %d %s %.3f s\n", r.max_pressure_rise,
                r.max_pressure_ratio, r.evaluations, r.total_cycles, r.message.c_str(), secs(t0));
    return 0;
  }
  if (argc > 1 && std::strcmp(argv[1], "plenum") == 0) {
    const double vi = std::atof(argv[2]);
    const double bp = std::atof(argv[3]);
    ml::Compressor c = single(1000);
    c.stages.push_back(c.stages[0]);
    c.interconnect_volumes = {vi};
    if (argc > 6) c.stages[1].phase = std::atof(argv[6]) * pi / 180.0;
    ml::SolverOptions o;
    o.max_cycles = std::atoi(argv[4]);
    o.accelerate_plenums = argc > 5 && std::strcmp(argv[5], "acc") == 0;
    if (argc > 7) o.cycle_period = std::atof(argv[7]);
    auto t0 = std::chrono::steady_clock::now();
    auto op = ml::solve_periodic(c, bp, o);
    std::printf("plenum %g bp %g: %s jumps %d flow %.4g in %.4g P_I %.1f [%.1f %.1f] %.2f s\n", vi,
                bp, op.message.c_str(), op.plenum_jumps, op.outlet_mass_flow, op.inlet_mass_flow,
                op.nodes[1].mean_pressure, op.nodes[1].min_pressure, op.nodes[1].max_pressure,
                secs(t0));
    return 0;
  }
  if (argc > 1 && std::strcmp(argv[1], "map1") == 0) {
    ml::Compressor c = single(1000);
    c.stages.push_back(c.stages[0]);
    ml::SolverOptions o;
    o.relative_tolerance = std::atof(argv[4]);
    auto m = ml::phase_frequency_map(c, 1000, {std::atof(argv[2])}, {std::atof(argv[3]) * pi / 180},
                                     o, {}, 1);
    std::printf("map1 ratio %s phase %s rtol %s: %.5f (%s)\n", argv[2], argv[3], argv[4],
                m[0].result.max_pressure_ratio, m[0].result.message.c_str());
    return 0;
  }
  if (want(argc, argv, "quasi")) {
    std::printf("== quasi-static limit (Eq. 4-1/4-5: %.5f, %.5f)\n", th1, th1 * th1);
    for (int ideal = 0; ideal < 2; ++ideal) {
      auto t0 = std::chrono::steady_clock::now();
      ml::Compressor c = single(10);
      if (ideal) c.valve.response = ml::ValveResponse::ideal;
      auto r = ml::max_pressure_rise(c);
      std::printf("1 stage %-7s 10 Hz: ratio %.5f (%.3f%%)  evals %d cycles %d  %s  %.2f s\n",
                  ideal ? "ideal" : "dynamic", r.max_pressure_ratio,
                  100 * (r.max_pressure_ratio / th1 - 1), r.evaluations, r.total_cycles,
                  r.message.c_str(), secs(t0));
      for (double ph : {pi, 0.0}) {
        t0 = std::chrono::steady_clock::now();
        ml::Compressor c2 = c;
        c2.stages.push_back(c.stages[0]);
        c2.stages[1].phase = ph;
        auto r2 = ml::max_pressure_rise(c2);
        std::printf(
            "2 stage A %-7s 10 Hz phase %3.0f: ratio %.5f (%.3f%% vs Eq. 4-5)  evals %d "
            "cycles %d  %s  %.2f s\n",
            ideal ? "ideal" : "dynamic", ph * 180 / pi, r2.max_pressure_ratio,
            100 * (r2.max_pressure_ratio / (th1 * th1) - 1), r2.evaluations, r2.total_cycles,
            r2.message.c_str(), secs(t0));
      }
    }
  }
  if (want(argc, argv, "appb")) {
    std::printf("== Appendix B valve, single stage, beta = 0 (Figure 4-22/4-23)\n");
    std::printf("%7s %9s %9s %10s %8s %8s %8s %8s %8s %8s %6s %6s %7s\n", "f_Hz", "ratio",
                "flow_sccm", "flow_kg/s", "zin_um", "zout_um", "open_in", "open_out", "phz_in",
                "phz_out", "eps_f", "cyc", "t_s");
    std::vector<double> fs = {100, 500, 1000, 2000, 5000};
    auto t0 = std::chrono::steady_clock::now();
    auto sw = ml::frequency_sweep(single(1000), fs, {}, {}, 2);
    const double el = secs(t0);
    for (auto& p : sw) {
      const auto& z = p.result.at_zero_back_pressure;
      std::printf("%7.0f %9.5f %9.3f %10.4g %8.2f %8.2f %8.3f %8.3f %8.0f %8.0f %6.3f %6d %7.2f\n",
                  p.frequency, p.result.max_pressure_ratio,
                  ml::kg_per_s_to_sccm(p.result.flow_at_zero_back_pressure),
                  p.result.flow_at_zero_back_pressure, z.valves[0].max_lift * 1e6,
                  z.valves[1].max_lift * 1e6, z.valves[0].open_fraction, z.valves[1].open_fraction,
                  z.valves[0].phase_of_max_lift * 180 / pi,
                  z.valves[1].phase_of_max_lift * 180 / pi, z.rectification_efficiency[0],
                  p.result.total_cycles, el);
      const auto& m = p.result.at_max_pressure;
      std::printf(
          "        at max pressure: Pc [%.0f, %.0f] Pa, zin %.2f um zout %.2f um, "
          "inlet reverse/forward %.3g, %s\n",
          m.nodes[0].min_pressure, m.nodes[0].max_pressure, m.valves[0].max_lift * 1e6,
          m.valves[1].max_lift * 1e6,
          m.valves[0].forward_mass_flow > 0
              ? m.valves[0].reverse_mass_flow / m.valves[0].forward_mass_flow
              : 0.0,
          p.result.message.c_str());
    }
  }
  if (want(argc, argv, "map")) {
    std::printf("== two stages config A, f1 = 1 kHz (Figure 4-28, Table 4-2; Eq. 4-5 %.4f)\n",
                th1 * th1);
    ml::Compressor c = single(1000);
    c.stages.push_back(c.stages[0]);
    std::vector<double> ratios = {1.0 / 3.0, 0.5, 1, 2, 3};
    auto t0 = std::chrono::steady_clock::now();
    auto map = ml::phase_frequency_map(c, 1000, ratios, {0.0, pi}, {}, {}, 2);
    for (auto& p : map)
      std::printf("f2/f1 %.3f phase %3.0f: ratio %.5f  flow(0) %.2f sccm  cycles %d  %s\n",
                  p.frequency_ratio, p.phase * 180 / pi, p.result.max_pressure_ratio,
                  ml::kg_per_s_to_sccm(p.result.flow_at_zero_back_pressure), p.result.total_cycles,
                  p.result.message.c_str());
    std::printf("   %.1f s\n", secs(t0));
  }
  if (want(argc, argv, "configb") || want(argc, argv, "configb180")) {
    std::printf("== config B at 1 kHz (Table 4-3)\n");
    std::vector<double> phases = {0.0, pi};
    if (argc > 1 && std::strcmp(argv[1], "configb180") == 0) phases = {pi};
    for (double ph : phases)
      for (double vi : {0.0, 1e-8, 6.23e-6, 1e-4}) {
        auto t0 = std::chrono::steady_clock::now();
        ml::Compressor c = single(1000);
        c.stages.push_back(c.stages[0]);
        c.stages[1].phase = ph;
        c.interconnect_volumes = {vi};
        ml::SolverOptions o;
        o.max_cycles = 200000;
        auto r = ml::max_pressure_rise(c, o);
        const double eq424 =
            ml::total_pressure_ratio_with_interconnects({{3e-9, 1e-8}, {3e-9, 1e-8}}, {vi}, n);
        std::printf(
            "phase %3.0f V_I %8.3g: ratio %.5f  Eq.4-24 %.4f  flow(0) %.2f sccm  "
            "cycles %d (at max: %d, jumps %d) evals %d  %s  %.1f s\n",
            ph * 180 / pi, vi, r.max_pressure_ratio, eq424,
            ml::kg_per_s_to_sccm(r.flow_at_zero_back_pressure), r.total_cycles,
            r.at_max_pressure.cycles, r.at_max_pressure.plenum_jumps, r.evaluations,
            r.message.c_str(), secs(t0));
        if (vi > 0 && vi < 1e-5) {  // 1e-4 would need ~2e5 cycles (16x the 6.23e-6 case)
          // without acceleration: cycles to the periodic state at the found max pressure
          ml::SolverOptions o2 = o;
          o2.accelerate_plenums = false;
          o2.max_cycles = 100000;
          auto t1 = std::chrono::steady_clock::now();
          auto op = ml::solve_periodic(c, 0.98 * r.max_pressure_rise, o2);
          std::printf(
              "      no acceleration, start-up at 0.98 x max rise: %d cycles, %s, "
              "plenum %.0f Pa  %.1f s\n",
              op.cycles, op.message.c_str(), op.nodes[1].mean_pressure, secs(t1));
        }
      }
  }
  if (want(argc, argv, "mass")) {
    std::printf("== mass conservation over one periodic cycle (1 kHz, bp 20 kPa)\n");
    for (int form = 0; form < 2; ++form)
      for (double rt : {1e-4, 1e-6, 1e-8, 1e-10}) {
        ml::SolverOptions o;
        o.relative_tolerance = rt;
        o.periodic_tolerance = std::max(rt * 1e-2, 1e-11);
        o.max_cycles = 500;
        o.chamber_state = form ? ml::ChamberState::pressure : ml::ChamberState::mass;
        auto op = ml::solve_periodic(single(1000), 20000.0, o);
        std::printf(
            "%s rtol %7.0e: |M_in - M_out|/M_in %.3e  node balance %.3e  cycles %d  "
            "flow %.8g\n",
            form ? "pressure(Eq.4-10)" : "mass(Eq.4-7)    ", rt, op.inlet_outlet_mismatch,
            op.nodes[0].mass_balance_error, op.cycles, op.outlet_mass_flow);
      }
  }
  if (want(argc, argv, "valve")) {
    std::printf("== valve alone (Figures 4-10, 4-16, 4-17)\n");
    ml::Valve v;
    ml::Gas g;
    ml::ValveDrive d;
    d.step = 7000;
    ml::ValveTraceOptions o;
    o.duration = 5e-3;
    o.samples = 20001;
    auto tr = ml::valve_response({v}, g, d, o);
    std::printf(
        "7 kPa step: final lift %.4f um (C_d A_v dp/k = %.4f um), flow %.4g kg/s, "
        "first peak %.3f um\n",
        tr.lift[0].back() * 1e6, v.static_lift(7000) * 1e6, tr.mass_flow[0].back(),
        *std::max_element(tr.lift[0].begin(), tr.lift[0].end()) * 1e6);
    {
      // ring-down: peaks of z(t) (parabolic refinement), spacing and log decrement
      std::vector<double> pt, pz;
      const auto& z = tr.lift[0];
      for (std::size_t i = 1; i + 1 < z.size(); ++i)
        if (z[i] > z[i - 1] && z[i] >= z[i + 1]) {
          const double a = z[i - 1], b = z[i], c = z[i + 1], den = a - 2 * b + c;
          const double off = den != 0.0 ? 0.5 * (a - c) / den : 0.0;
          pt.push_back(tr.time[i] + off * (tr.time[i + 1] - tr.time[i]));
          pz.push_back(b - 0.25 * (a - c) * off);
        }
      const int nn = 10;
      const double zeq = v.static_lift(7000);
      const double fd = nn / (pt[nn] - pt[0]);
      const double delta = std::log((pz[0] - zeq) / (pz[nn] - zeq)) / nn;
      std::printf("ring-down: f_d %.2f Hz (closed form %.2f), zeta %.5f (0.095)\n", fd,
                  std::sqrt(473 / 7.49e-7) / (2 * pi) * std::sqrt(1 - 0.095 * 0.095),
                  delta / std::sqrt(4 * pi * pi + delta * delta));
    }
    auto sw = ml::valve_sine_sweep(
        v, g, 10000, {100, 250, 500, 1000, 2000, 3000, 3500, 4000, 5000, 6000, 8000, 10000});
    std::printf("%8s %9s %12s %12s %12s\n", "f_Hz", "zmax_um", "fwd_kg/s", "rev_kg/s", "net_kg/s");
    for (auto& p : sw)
      std::printf("%8.0f %9.3f %12.4g %12.4g %12.4g\n", p.frequency, p.max_lift * 1e6,
                  p.forward_mass_flow, p.reverse_mass_flow, p.net_mass_flow);
  }
  if (want(argc, argv, "fab")) {
    std::printf("== fabricated single stage (Table 5-1), 5.8 kHz\n");
    for (double beta : {0.0, 0.147, 2.45}) {
      ml::Compressor c;
      ml::Stage s;
      s.stroke_volume = 4.8e-9;
      s.dead_volume = 7.86e-9;
      s.frequency = 5800;
      c.stages = {s};
      c.valve.leak_coefficient = ml::sccm_per_kpa_to_si(beta);
      auto r = ml::max_pressure_rise(c);
      const auto& z = r.at_zero_back_pressure;
      std::printf(
          "beta %.3f sccm/kPa: max rise %.0f Pa (ratio %.4f), flow(0) %.3f sccm, "
          "eps_f %.3f, zin %.2f um zout %.2f um, in rev/fwd %.3f out rev/fwd %.3f, "
          "theory %.3f  %s\n",
          beta, r.max_pressure_rise, r.max_pressure_ratio,
          ml::kg_per_s_to_sccm(r.flow_at_zero_back_pressure), z.rectification_efficiency[0],
          z.valves[0].max_lift * 1e6, z.valves[1].max_lift * 1e6,
          z.valves[0].reverse_mass_flow / std::max(z.valves[0].forward_mass_flow, 1e-30),
          z.valves[1].reverse_mass_flow / std::max(z.valves[1].forward_mass_flow, 1e-30),
          ml::stage_pressure_ratio({4.8e-9, 7.86e-9}, n), r.message.c_str());
    }
  }
  if (want(argc, argv, "fabscan")) {
    std::printf("== fabricated single stage, beta = 2.45 sccm/kPa, frequency scan\n");
    ml::Compressor c;
    ml::Stage s;
    s.stroke_volume = 4.8e-9;
    s.dead_volume = 7.86e-9;
    s.frequency = 1000;
    c.stages = {s};
    c.valve.leak_coefficient = ml::sccm_per_kpa_to_si(2.45);
    auto sw = ml::frequency_sweep(c, {100, 500, 1000, 2000, 3000, 4000, 5000, 5800}, {}, {}, 2);
    for (auto& p : sw) {
      const auto& z = p.result.at_zero_back_pressure;
      std::printf(
          "f %5.0f: max rise %7.0f Pa  flow(0) %8.3f sccm  zin %.1f um (phase %.0f deg) "
          "zout %.1f um (phase %.0f)  in rev/fwd %.3f out rev/fwd %.3f  %s\n",
          p.frequency, p.result.max_pressure_rise,
          ml::kg_per_s_to_sccm(p.result.flow_at_zero_back_pressure), z.valves[0].max_lift * 1e6,
          z.valves[0].phase_of_max_lift * 180 / pi, z.valves[1].max_lift * 1e6,
          z.valves[1].phase_of_max_lift * 180 / pi,
          z.valves[0].reverse_mass_flow / std::max(z.valves[0].forward_mass_flow, 1e-30),
          z.valves[1].reverse_mass_flow / std::max(z.valves[1].forward_mass_flow, 1e-30),
          p.result.message.c_str());
    }
  }
  if (want(argc, argv, "curve")) {
    std::vector<double> bps;
    for (int i = 0; i < 16; ++i) bps.push_back(i * 44000.0 / 15);
    for (int th : {1, 2}) {
      auto t0 = std::chrono::steady_clock::now();
      auto cv = ml::performance_curve(single(1000), bps, {}, th);
      long rhs = 0, cyc = 0;
      for (auto& p : cv) {
        rhs += p.stats.rhs_evaluations;
        cyc += p.cycles;
      }
      std::printf("16-point curve, %d thread(s): %.3f s, cycles/point %.1f, RHS/cycle %.0f\n", th,
                  secs(t0), double(cyc) / 16, double(rhs) / cyc);
      if (th == 2)
        for (auto& p : cv)
          std::printf("   bp %7.0f Pa: %.3f sccm\n", p.back_pressure,
                      ml::kg_per_s_to_sccm(p.outlet_mass_flow));
    }
  }
  return 0;
}
