// The lumped compressor: the model extract builds, one operating point, the
// performance curve, the maximum pressure rise, frequency sweeps and time traces.
#include <pybind11/stl.h>

#include <optional>

#include "bindings.hpp"
#include "microcomp/lumped/performance.hpp"
#include "microcomp/pipeline/simulate.hpp"
#include "microcomp/pipeline/stages.hpp"

namespace microcomp::python {
namespace {

namespace mp = microcomp::pipeline;
namespace ml = microcomp::lumped;

/// One operating point with its time traces as NumPy arrays.
struct Simulation {
  py::dict trace;  // {"time": array, "chamber1_pressure": array, ...}
  py::dict units;  // {name: SI unit}
  ml::OperatingPoint periodic;
  std::string summary;
  std::vector<std::string> warnings;
};

Simulation simulation_of(const mp::Table& table, const ml::OperatingPoint& periodic) {
  Simulation s;
  std::tie(s.trace, s.units) = columns_of(table);
  s.periodic = periodic;
  return s;
}

/// The model at the asked drive (None: as the device drives it).
ml::Compressor at(const mp::LumpedModel& model, std::optional<double> frequency) {
  return frequency ? ml::driven_at(model.compressor, *frequency) : model.compressor;
}

ml::SolverOptions options_or_default(const std::optional<ml::SolverOptions>& options) {
  return options ? *options : ml::SolverOptions{};
}

void bind_model(py::module_& m) {
  py::class_<mp::LumpedInput>(m, "LumpedInput",
                              "One input of the lumped model and where it came from.")
      .def_readonly("component", &mp::LumpedInput::component, "e.g. 'valve 1 (stage 1 inlet, ...)'")
      .def_readonly("quantity", &mp::LumpedInput::quantity, "e.g. 'stiffness'")
      .def_readonly("value", &mp::LumpedInput::value, "in `unit` (SI)")
      .def_readonly("unit", &mp::LumpedInput::unit, "SI unit")
      .def_readonly("source", &mp::LumpedInput::source,
                    "'derived: valve.stiffness', 'device: file:line:col' or 'default'")
      .def_readonly("reason", &mp::LumpedInput::reason, "Why this source")
      .def("__repr__", [](const mp::LumpedInput& i) {
        return "<LumpedInput " + i.component + " " + i.quantity + " = " +
               py::repr(py::float_(i.value)).cast<std::string>() + " " + i.unit + ">";
      });
  py::class_<ml::Valve>(m, "LumpedValve", "A valve of the lumped model (Eq. 4-12..4-20).")
      .def_readonly("stiffness", &ml::Valve::stiffness, "k_v, N/m")
      .def_readonly("effective_mass", &ml::Valve::effective_mass, "m_v, kg")
      .def_readonly("damping_ratio", &ml::Valve::damping_ratio, "zeta, -")
      .def_readonly("restitution", &ml::Valve::restitution, "r, -")
      .def_readonly("initial_gap", &ml::Valve::initial_gap, "h0, m")
      .def_readonly("discharge_coefficient", &ml::Valve::discharge_coefficient, "C_d, -")
      .def_readonly("face_area", &ml::Valve::face_area, "A_v, m^2")
      .def_readonly("flow_coefficient", &ml::Valve::flow_coefficient, "C_f, - (Bernoulli)")
      .def_readonly("xi1", &ml::Valve::xi1, "-, lubrication model")
      .def_readonly("xi2", &ml::Valve::xi2, "-, lubrication model")
      .def_readonly("reverse_leak_coefficient", &ml::Valve::reverse_leak_coefficient,
                    "beta, kg/(s Pa)");
  py::class_<ml::Stage>(m, "LumpedStage", "A pump chamber of the lumped model (Eq. 4-9..4-11).")
      .def_readonly("frequency", &ml::Stage::frequency, "Hz")
      .def_readonly("drive_phase", &ml::Stage::drive_phase, "rad")
      .def_readonly("dead_volume", &ml::Stage::dead_volume, "V_d, m^3")
      .def_readonly("stroke_volume", &ml::Stage::stroke_volume,
                    "V_s, m^3 peak-to-peak (constant model)")
      .def_readonly("drive_amplitude", &ml::Stage::drive_amplitude, "U_a, V");
  py::class_<mp::LumpedModel>(m, "LumpedModel",
                              "The lumped compressor extract integrates, with where each input "
                              "came from.")
      .def_readonly("inputs", &mp::LumpedModel::inputs,
                    "LumpedInput list (parameters.json's "
                    "lumped_inputs)")
      .def_property_readonly(
          "stages", [](const mp::LumpedModel& l) { return l.compressor.stages; },
          "LumpedStage list, in flow order")
      .def_property_readonly(
          "valves",
          [](const mp::LumpedModel& l) {
            std::vector<ml::Valve> v;
            for (std::size_t i = 0; i < l.compressor.valve_count(); ++i)
              v.push_back(l.compressor.valve_at(i));
            return v;
          },
          "LumpedValve list, in flow order");
  m.def(
      "lumped_model",
      [](const mp::Device& d, bool navier_stokes, bool fluid_structure) {
        return solve([&] {
          mp::Progress quiet(false);
          return mp::derive_lumped_model(d, extract_options(navier_stokes, fluid_structure, true),
                                         quiet);
        });
      },
      py::arg("device"), py::arg("navier_stokes") = true, py::arg("fluid_structure") = true,
      "The lumped compressor as extract builds it from the stages' results (each input's\n"
      "source in .inputs). Build it once, then solve operating points on it.");
}

void bind_results(py::module_& m) {
  py::class_<ml::SolverOptions>(m, "SolverOptions",
                                "Integration and periodic-steady-state controls.")
      .def(py::init<>())
      .def_readwrite("relative_tolerance", &ml::SolverOptions::relative_tolerance, "CVODE rtol")
      .def_readwrite("periodic_tolerance", &ml::SolverOptions::periodic_tolerance,
                     "cycle-to-cycle change accepted as periodic")
      .def_readwrite("min_cycles", &ml::SolverOptions::min_cycles, "cycles always run")
      .def_readwrite("max_cycles", &ml::SolverOptions::max_cycles,
                     "cycles after which the solve stops, not converged");
  py::class_<ml::ValveResult>(m, "ValveResult", "One valve over the periodic cycle.")
      .def_readonly("forward_mass_flow", &ml::ValveResult::forward_mass_flow, "kg/s")
      .def_readonly("reverse_mass_flow", &ml::ValveResult::reverse_mass_flow, "kg/s")
      .def_readonly("net_mass_flow", &ml::ValveResult::net_mass_flow, "kg/s")
      .def_readonly("max_lift", &ml::ValveResult::max_lift, "m")
      .def_readonly("min_lift", &ml::ValveResult::min_lift, "m")
      .def_readonly("open_fraction", &ml::ValveResult::open_fraction, "-")
      .def_readonly("impacts", &ml::ValveResult::impacts, "seat impacts per cycle")
      .def_readonly("flow_dissipation", &ml::ValveResult::flow_dissipation,
                    "W, mean m (h(P_up) - h(P_down)) (dynamic model)")
      .def_readonly("plate_damping", &ml::ValveResult::plate_damping, "W (dynamic model)");
  py::class_<ml::EnergyBalance>(m, "EnergyBalance",
                                "Where a periodic cycle's power goes, W (dynamic model).")
      .def_readonly("electrical_input", &ml::EnergyBalance::electrical_input, "W, mean U I")
      .def_readonly("dielectric_loss", &ml::EnergyBalance::dielectric_loss, "W")
      .def_readonly("diaphragm_damping", &ml::EnergyBalance::diaphragm_damping, "W")
      .def_readonly("compression_power", &ml::EnergyBalance::compression_power,
                    "W, m h(P_out) delivered (polytropic head)")
      .def_readonly("flow_dissipation", &ml::EnergyBalance::flow_dissipation,
                    "W, throttling in the valves")
      .def_readonly("residual", &ml::EnergyBalance::residual, "W, what the quadratures leave")
      .def_readonly("plate_pressure_work", &ml::EnergyBalance::plate_pressure_work, "W")
      .def_readonly("plate_damping", &ml::EnergyBalance::plate_damping, "W")
      .def_readonly("impact_loss", &ml::EnergyBalance::impact_loss, "W");
  py::class_<ml::NodeResult>(m, "NodeResult", "One chamber or plenum over the periodic cycle.")
      .def_readonly("is_plenum", &ml::NodeResult::is_plenum)
      .def_readonly("min_pressure", &ml::NodeResult::min_pressure, "Pa abs")
      .def_readonly("max_pressure", &ml::NodeResult::max_pressure, "Pa abs")
      .def_readonly("mean_pressure", &ml::NodeResult::mean_pressure, "Pa abs")
      .def_readonly("electrical_power", &ml::NodeResult::electrical_power, "W (dynamic model)");
  py::class_<ml::OperatingPoint>(m, "OperatingPoint", "One operating point at periodic state.")
      .def_readonly("converged", &ml::OperatingPoint::converged)
      .def_readonly("message", &ml::OperatingPoint::message)
      .def_readonly("back_pressure", &ml::OperatingPoint::back_pressure, "Pa gauge")
      .def_readonly("pressure_ratio", &ml::OperatingPoint::pressure_ratio, "P_out / P_in")
      .def_readonly("outlet_mass_flow", &ml::OperatingPoint::outlet_mass_flow, "kg/s")
      .def_readonly("inlet_mass_flow", &ml::OperatingPoint::inlet_mass_flow, "kg/s")
      .def_readonly("cycles", &ml::OperatingPoint::cycles, "drive periods integrated")
      .def_readonly("cycle_change", &ml::OperatingPoint::cycle_change, "last relative change")
      .def_readonly("mass_residual", &ml::OperatingPoint::mass_residual, "-")
      .def_readonly("rectification_efficiency", &ml::OperatingPoint::rectification_efficiency,
                    "per chamber, Eq. 4-3")
      .def_readonly("electrical_power", &ml::OperatingPoint::electrical_power, "W")
      .def_readonly("pneumatic_power", &ml::OperatingPoint::pneumatic_power, "W")
      .def_readonly("efficiency", &ml::OperatingPoint::efficiency, "-")
      .def_readonly("energy", &ml::OperatingPoint::energy, "EnergyBalance")
      .def_readonly("valves", &ml::OperatingPoint::valves, "ValveResult list, flow order")
      .def_readonly("nodes", &ml::OperatingPoint::nodes, "NodeResult list, flow order")
      .def("__repr__", [](const ml::OperatingPoint& p) {
        return "<OperatingPoint back_pressure " +
               py::repr(py::float_(p.back_pressure)).cast<std::string>() + " Pa, flow " +
               py::repr(py::float_(p.outlet_mass_flow)).cast<std::string>() + " kg/s>";
      });
  py::class_<ml::MaxPressureResult>(m, "MaxPressureResult",
                                    "The zero-flow back pressure (maximum pressure rise).")
      .def_readonly("converged", &ml::MaxPressureResult::converged)
      .def_readonly("message", &ml::MaxPressureResult::message)
      .def_readonly("pumps_forward", &ml::MaxPressureResult::pumps_forward)
      .def_readonly("max_pressure_rise", &ml::MaxPressureResult::max_pressure_rise, "Pa gauge")
      .def_readonly("max_pressure_ratio", &ml::MaxPressureResult::max_pressure_ratio, "-")
      .def_readonly("flow_at_zero_back_pressure",
                    &ml::MaxPressureResult::flow_at_zero_back_pressure, "kg/s")
      .def_readonly("further_crossings", &ml::MaxPressureResult::further_crossings, "Pa gauge")
      .def_readonly("evaluations", &ml::MaxPressureResult::evaluations, "periodic solves");
  py::class_<ml::FrequencyPoint>(m, "FrequencyPoint", "One drive frequency of a sweep.")
      .def_readonly("frequency", &ml::FrequencyPoint::frequency, "Hz, stage 1")
      .def_readonly("result", &ml::FrequencyPoint::result, "MaxPressureResult");
  py::class_<Simulation>(m, "Simulation",
                         "One lumped operating point at its periodic state, with time traces.")
      .def_readonly("trace", &Simulation::trace,
                    "{name: NumPy array} over the recorded cycles: time, each node's pressure, "
                    "volume and drive voltage, each valve's lift and flow (SI, see units)")
      .def_readonly("units", &Simulation::units, "{name: SI unit} of each trace")
      .def_readonly("periodic", &Simulation::periodic, "The OperatingPoint it started from")
      .def_readonly("summary", &Simulation::summary, "The operating point, as simulate prints it")
      .def_readonly("warnings", &Simulation::warnings, "Warnings, one line each");
}

void bind_solves(py::module_& m) {
  m.def(
      "operating_point",
      [](const mp::LumpedModel& model, double back_pressure, std::optional<double> frequency,
         std::optional<ml::SolverOptions> options) {
        return solve([&] {
          return ml::solve_periodic(at(model, frequency), back_pressure,
                                    options_or_default(options));
        });
      },
      py::arg("model"), py::arg("back_pressure") = 0.0, py::arg("frequency") = py::none(),
      py::arg("options") = py::none(),
      "One operating point at periodic steady state (cold start).\n\n"
      "model: a LumpedModel (lumped_model). back_pressure: outlet gauge pressure, Pa.\n"
      "frequency: stage 1's drive, Hz (None: the device's; the other stages keep their\n"
      "ratio). options: SolverOptions. Returns an OperatingPoint; converged says whether\n"
      "the periodic state was reached.");
  m.def(
      "performance_curve",
      [](const mp::LumpedModel& model, const std::vector<double>& back_pressures,
         std::optional<double> frequency, std::optional<ml::SolverOptions> options, int threads) {
        return solve([&] {
          return ml::performance_curve(at(model, frequency), back_pressures,
                                       options_or_default(options), threads);
        });
      },
      py::arg("model"), py::arg("back_pressures"), py::arg("frequency") = py::none(),
      py::arg("options") = py::none(), py::arg("threads") = 0,
      "Flow against back pressure: one OperatingPoint per back pressure (Pa gauge), in\n"
      "order, solved in parallel (threads 0: all cores) with results identical to a serial run.");
  m.def(
      "max_pressure_rise",
      [](const mp::LumpedModel& model, std::optional<double> frequency,
         std::optional<ml::SolverOptions> options) {
        return solve([&] {
          return ml::max_pressure_rise(at(model, frequency), options_or_default(options));
        });
      },
      py::arg("model"), py::arg("frequency") = py::none(), py::arg("options") = py::none(),
      "The lowest back pressure (Pa gauge) where the mean outlet flow falls to zero.");
  m.def(
      "frequency_sweep",
      [](const mp::LumpedModel& model, const std::vector<double>& frequencies,
         std::optional<ml::SolverOptions> options, int threads) {
        return solve([&] {
          return ml::frequency_sweep(model.compressor, frequencies, options_or_default(options), {},
                                     threads);
        });
      },
      py::arg("model"), py::arg("frequencies"), py::arg("options") = py::none(),
      py::arg("threads") = 0,
      "The maximum pressure rise at each stage-1 drive frequency (Hz): FrequencyPoint list.");
  m.def(
      "trace",
      [](const mp::LumpedModel& model, double back_pressure, int cycles, int samples,
         std::optional<double> frequency) {
        const ml::Trace t = solve([&] {
          ml::TraceOptions o;
          o.cycles = cycles;
          o.samples_per_cycle = samples;
          return ml::simulate(at(model, frequency), back_pressure, {}, o);
        });
        return simulation_of(mp::trace_table(t), t.periodic);
      },
      py::arg("model"), py::arg("back_pressure") = 0.0, py::arg("cycles") = 2,
      py::arg("samples") = 400, py::arg("frequency") = py::none(),
      "Time traces over `cycles` cycles at the periodic state, `samples` per cycle:\n"
      "a Simulation with NumPy arrays (trace) and their units.");
  m.def(
      "simulate",
      [](const mp::Device& device, double back_pressure, std::optional<double> frequency,
         int cycles, int samples, bool navier_stokes) {
        mp::SimulateOptions o;
        o.back_pressure = back_pressure;
        o.frequency = frequency;
        o.cycles = cycles;
        o.samples_per_cycle = samples;
        o.navier_stokes = navier_stokes;
        o.quiet = true;
        const mp::SimulateResult r = solve([&] { return mp::run_simulate(device, o); });
        Simulation s = simulation_of(r.trace, r.periodic);
        s.summary = r.summary;
        s.warnings = r.warnings;
        return s;
      },
      py::arg("device"), py::arg("back_pressure") = 0.0, py::arg("frequency") = py::none(),
      py::arg("cycles") = 2, py::arg("samples") = 400, py::arg("navier_stokes") = true,
      "One operating point of the lumped model, as `microcomp simulate` runs it.\n\n"
      "back_pressure: outlet gauge pressure, Pa. frequency: stage 1's drive, Hz (None: the\n"
      "device's; the other stages keep their ratio). cycles, samples: cycles recorded at\n"
      "the periodic state and samples per cycle. navier_stokes: derive C_f / xi by\n"
      "Navier-Stokes as extract does. Returns a Simulation with NumPy traces.");
}

}  // namespace

void bind_lumped(py::module_& m) {
  bind_model(m);
  bind_results(m);
  bind_solves(m);
}

}  // namespace microcomp::python
