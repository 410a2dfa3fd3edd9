#include "lumped_inputs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <set>

#include "microcomp/core/errors.hpp"
#include "microcomp/fem/valve_plate.hpp"
#include "model_inputs.hpp"
#include "valve_names.hpp"

namespace microcomp::pipeline {
namespace {

constexpr double kDefaultRestitution = 0.2;  // Section 4.1.2 (SU-8 plate on its seat)

/// One lumped input before its source is chosen: what a solver derived (or, when
/// only checking, whether one will), what the device gives, and the fallback.
struct Candidate {
  std::string quantity;
  std::string unit;
  bool derivable = false;          // a solver derives it for this device
  std::optional<double> derived;   // its value, once derived
  std::string derived_name;        // "valve.stiffness (planform plate FE)"
  std::string not_derived;         // why no solver derives it here
  std::optional<double> given;     // the device's value
  std::string field;               // "valves[0].lumped.stiffness"
  bool pinned = false;             // listed in `use`
  std::optional<double> fallback;  // a documented default
  std::string fallback_reason;
};

struct Choice {
  bool missing = false;
  double value = 0.0;
  std::string source, reason;
  bool derived = false;  // the value is the solver's
};

std::string device_source(const Device& device, const std::string& field) {
  return "device: " + device.location_of(field);
}

/// The rule of lumped_inputs.hpp: pinned, derived, given, default, missing.
Choice choose(const Candidate& c, const Device& device) {
  if (c.pinned && c.given) {
    const std::string beside =
        c.derived ? fmt::format("; derived: {:.6g} {} ({})", *c.derived, c.unit, c.derived_name)
                  : std::string();
    return {false, *c.given, device_source(device, c.field), "pinned by `use`" + beside};
  }
  if (c.derivable)
    return {false, c.derived.value_or(0.0), "derived: " + c.derived_name,
            c.given ? fmt::format("the device's {:.6g} {} is not used (list {} under `use` to "
                                  "pin it)",
                                  *c.given, c.unit, c.quantity)
                    : std::string(),
            true};
  if (c.given) return {false, *c.given, device_source(device, c.field), c.not_derived};
  if (c.fallback) return {false, *c.fallback, "default", c.fallback_reason};
  return {true, 0.0, "", c.not_derived};
}

/// Which of a valve's derivations will exist (before the stages run) or exist.
struct ValveAvailability {
  bool plate = false, film = false, navier_stokes = false;
  DerivationScope scope{};  // what ran (or will): why a derivation is absent
};

ValveAvailability will_derive(const Valve& v, const DerivationScope& scope) {
  return {v.has_planform(), scope.fluid_structure && v.has_planform() && v.initial_gap > 0.0,
          scope.navier_stokes && v.initial_gap > 0.0, scope};
}

/// Reads one derived value of a valve's derivation, if its stage produced it.
using Reader = std::optional<double> (*)(const ValveDerivation&);

/// A valve input a solver derives. With `d` null (only checking) it is derivable
/// where `will` says its stage will run; else where the stage produced a value.
Candidate derived_input(std::string quantity, std::string unit, std::string derived_name,
                        std::string not_derived, std::optional<double> given, std::string field,
                        bool pinned, const ValveDerivation* d, bool will, Reader read) {
  Candidate c{std::move(quantity),
              std::move(unit),
              will,
              std::nullopt,
              std::move(derived_name),
              std::move(not_derived),
              given,
              std::move(field),
              pinned,
              std::nullopt,
              {}};
  if (d) {
    c.derived = read(*d);
    c.derivable = c.derived.has_value();
  }
  return c;
}

/// A valve input no solver derives: the device's value, else a documented default.
Candidate given_input(std::string quantity, std::string unit, std::string why,
                      std::optional<double> given, std::string field, double fallback,
                      std::string fallback_reason) {
  return {std::move(quantity),
          std::move(unit),
          false,
          std::nullopt,
          {},
          std::move(why),
          given,
          std::move(field),
          false,
          fallback,
          std::move(fallback_reason)};
}

/// Why nothing derives a valve's plate, film or flow inputs, in the user's terms.
struct NotDerived {
  std::string plate, film, navier_stokes;
};

NotDerived why_not_derived(const Valve& v, const DerivationScope& scope) {
  const std::string no_planform = "no tether or planform: the plate FE derives nothing";
  const std::string film = !v.has_planform()        ? no_planform
                           : !scope.fluid_structure ? "the valve fluid-structure stage was skipped "
                                                      "(--skip valve-fluid-structure)"
                                                    : "no initial gap: no fluid-structure coupling";
  return {no_planform, film,
          v.initial_gap > 0.0 ? "the Navier-Stokes stage was skipped (--no-navier-stokes)"
                              : "no initial gap: no Navier-Stokes working gap"};
}

/// The plate's dynamics and the force on it: k_v, m_eff, zeta, C_d A_v.
void plate_inputs(const Device& device, std::size_t index, const ValveDerivation* d,
                  const ValveAvailability& will, std::vector<Candidate>& out) {
  const Valve& v = device.valves[index];
  const ValveLumped& l = v.lumped;
  const std::string f = fmt::format("valves[{}].lumped.", index);
  const std::string p = valve_prefix(device, v);
  const NotDerived why = why_not_derived(v, will.scope);
  const std::string model = fem::to_string(v.structure_model) + std::string(" model");
  out.push_back(derived_input("stiffness", "N/m", p + "stiffness (" + model + ")", why.plate,
                              l.stiffness, f + "stiffness", l.pinned("stiffness"), d, will.plate,
                              [](const ValveDerivation& x) {
                                return x.plate ? std::optional(x.plate->stiffness) : std::nullopt;
                              }));
  out.push_back(derived_input(
      "effective_mass", "kg",
      p + "effective_mass (1 / a_p^2 of the piston mode, " + model +
          ": the modal mass the ring-down's zeta belongs to; the Reynolds film adds no mass)",
      why.plate, l.effective_mass, f + "effective_mass", l.pinned("effective_mass"), d, will.plate,
      [](const ValveDerivation& x) {
        return x.plate ? std::optional(x.plate->effective_mass) : std::nullopt;
      }));
  out.push_back(derived_input(
      "damping_ratio", "-", p + "damping_ratio (fluid-structure ring-down)", why.film,
      l.damping_ratio, f + "damping_ratio", l.pinned("damping_ratio"), d, will.film,
      [](const ValveDerivation& x) {
        return x.ring_down ? std::optional(x.ring_down->damping_ratio.value) : std::nullopt;
      }));
  const std::optional<double> given_force =
      l.discharge_coefficient && l.face_area
          ? std::optional(*l.discharge_coefficient * *l.face_area)
          : std::nullopt;
  out.push_back(derived_input(
      "force_area", "m^2",
      p + "film_load_per_pascal (plate FE + Reynolds film; C_d = 1, A_v = this)", why.film,
      given_force, f + (l.discharge_coefficient ? "face_area" : "discharge_coefficient"),
      l.pinned("discharge_coefficient"), d, will.film,
      [](const ValveDerivation& x) { return x.film_load_per_pascal; }));
}

/// The flow through the open valve, by its flow model: C_f, or xi1 and xi2.
void flow_inputs(const Device& device, std::size_t index, const ValveDerivation* d,
                 const ValveAvailability& will, std::vector<Candidate>& out) {
  const Valve& v = device.valves[index];
  const ValveLumped& l = v.lumped;
  const std::string f = fmt::format("valves[{}].lumped.", index);
  const std::string p = valve_prefix(device, v);
  const std::string why = why_not_derived(v, will.scope).navier_stokes;
  switch (l.flow_model) {
    case ValveFlowModel::bernoulli:
      out.push_back(derived_input(
          "flow_coefficient", "-",
          p + "flow_coefficient_navier_stokes (Bernoulli C_f fitted to the Navier-Stokes flow)",
          why, l.flow_coefficient, f + "flow_coefficient", l.pinned("flow_coefficient"), d,
          will.navier_stokes, [](const ValveDerivation& x) -> std::optional<double> {
            return x.flow_coefficient ? std::optional(x.flow_coefficient->value) : std::nullopt;
          }));
      break;
    case ValveFlowModel::lubrication: {
      const std::string from_device = "the lubrication model takes the device's loss factors";
      out.push_back(given_input("xi1", "-", from_device, l.loss_factor_viscous,
                                f + "loss_factor_viscous", 1.0,
                                "Reynolds theory (Eq. 3-14 with xi1 = 1)"));
      out.push_back(given_input("xi2", "-", from_device, l.loss_factor_inertial,
                                f + "loss_factor_inertial", 0.0,
                                "Reynolds theory (no quadratic loss)"));
      break;
    }
    case ValveFlowModel::navier_stokes:
      out.push_back(derived_input(
          "xi1", "-", p + "loss_factor_viscous (Navier-Stokes, Eq. 3-23)", why, std::nullopt,
          f + "flow_model", false, d, will.navier_stokes, [](const ValveDerivation& x) {
            return x.loss_factors ? std::optional(x.loss_factors->xi1.value) : std::nullopt;
          }));
      out.push_back(derived_input(
          "xi2", "-", p + "loss_factor_inertial (Navier-Stokes, Eq. 3-24)", why, std::nullopt,
          f + "flow_model", false, d, will.navier_stokes, [](const ValveDerivation& x) {
            return x.loss_factors ? std::optional(x.loss_factors->xi2.value) : std::nullopt;
          }));
      break;
    case ValveFlowModel::loss_table:
    case ValveFlowModel::flow_table:
      break;  // the table itself is the input (recorded when the model is built)
  }
}

/// Every input of one valve, from its derivation `d` (null when only checking).
std::vector<Candidate> valve_candidates(const Device& device, std::size_t index,
                                        const ValveDerivation* d, const ValveAvailability& will) {
  const Valve& v = device.valves[index];
  const ValveLumped& l = v.lumped;
  const std::string f = fmt::format("valves[{}].lumped.", index);
  std::vector<Candidate> out;
  plate_inputs(device, index, d, will, out);
  flow_inputs(device, index, d, will, out);
  out.push_back(given_input("orifice_diameter", "m", "geometry of the device", l.orifice_diameter,
                            f + "orifice_diameter", 2.0 * v.seat_hole_radius,
                            "the seat hole's diameter 2 r1 (curtain area pi D z)"));
  out.push_back(given_input("restitution", "-", "no solver models the seat impact", l.restitution,
                            f + "restitution", kDefaultRestitution, "Section 4.1.2's value"));
  out.push_back(given_input(
      "rest_gap", "m", "the bond leaves the plate open at rest",
      l.rest_gap ? l.rest_gap : std::optional(v.initial_gap),
      l.rest_gap ? f + "rest_gap" : fmt::format("valves[{}].initial_gap", index), 0.0, ""));
  out.push_back(given_input("lift_stop", "m", "a stop is part of the housing, not of the valve",
                            l.lift_stop, f + "lift_stop", 0.0,
                            "no lift stop in the device: the lift is unbounded"));
  out.push_back(given_input("reverse_leak_coefficient", "kg/(s Pa)",
                            "a measured property of the seat", l.reverse_leak_coefficient,
                            f + "reverse_leak_coefficient", 0.0,
                            "a sealed valve: no reverse leak"));
  return out;
}

/// The dynamic stroke model's inputs: each mode's frequency, modal force per volt
/// and volume per coordinate from the diaphragm FE, with the chamber's sign on the
/// volume (the chamber grows when the plate moves away from it: along +z for a
/// bottom chamber), the modal damping from the device or the documented default,
/// and the drive phase as given (the dynamics make the lag).
void append_mode_candidates(const Device& device, const DiaphragmStroke* d,
                            std::vector<Candidate>& out) {
  const double chamber_sign = device.diaphragm.chamber_face == Face::bottom ? 1.0 : -1.0;
  for (int k = 0; k < device.diaphragm.modes; ++k) {
    const DiaphragmModeShape* m = d ? &d->modes.at(static_cast<std::size_t>(k)) : nullptr;
    auto read = [&](double value) { return m ? std::optional(value) : std::nullopt; };
    const std::string name = fmt::format("diaphragm mode {} (plate FE, mass normalised)", k + 1);
    auto derived = [&](std::string quantity, std::string unit, std::optional<double> value,
                       std::string what) {
      return Candidate{
          std::move(quantity), std::move(unit), true, value, name + ": " + what, "", std::nullopt,
          "diaphragm",         false,           {},   {}};
    };
    const std::string q = fmt::format("mode{}_", k + 1);
    out.push_back(derived(q + "frequency", "Hz", read(m ? m->frequency : 0.0), "f_k"));
    out.push_back(derived(q + "force_per_volt", "N/(V kg^0.5)", read(m ? m->force_per_volt : 0.0),
                          "theta_k = phi_k^T f(1 V)"));
    out.push_back(derived(q + "volume_per_coordinate", "m^2/kg^0.5",
                          read(m ? chamber_sign * m->volume : 0.0),
                          fmt::format("Gamma_k, the mode's volume with the sign of the {} chamber",
                                      chamber_sign > 0.0 ? "bottom" : "top")));
  }
  Candidate c0{"clamped_capacitance",
               "F",
               d ? d->clamped_capacitance.has_value() : true,
               d ? d->clamped_capacitance : std::nullopt,
               "diaphragm.clamped_capacitance (permittivity with the planar coupling)",
               "",
               std::nullopt,
               "diaphragm",
               false,
               0.0,
               "a piezo layer has no permittivity: the current leaves out C0 dU/dt"};
  if (d && !d->clamped_capacitance) c0.not_derived = c0.fallback_reason;
  out.push_back(c0);
  std::optional<double> loss_tangent;
  std::string loss_field = "diaphragm";
  for (std::size_t i = 0; i < device.diaphragm.layers.size(); ++i)
    if (device.diaphragm.layers[i].piezo && !loss_tangent) {
      loss_tangent = device.diaphragm.layers[i].material.loss_tangent;
      loss_field = fmt::format("diaphragm.layers[{}].material", i);
    }
  out.push_back(given_input("dielectric_loss_tangent", "-",
                            "the piezo material's tan delta (its source: the material table)",
                            loss_tangent, loss_field, 0.0,
                            "the piezo material gives no loss tangent: no dielectric loss"));
  out.push_back(given_input(
      "diaphragm_damping_ratio", "-", "modal damping of the diaphragm: a device value, not derived",
      device.diaphragm.damping_ratio, "diaphragm.damping_ratio", kDefaultDiaphragmDamping,
      "assumed default: no measured diaphragm damping in the device"));
}

/// The stroke of stage j from the diaphragm: the peak-to-peak volume 2 |S| U_a,
/// C_E = |S| and the phase the volume has against the drive (see lumped_stage).
std::vector<Candidate> stage_candidates(const Device& device, std::size_t j,
                                        const DiaphragmStroke* d) {
  const Stage& s = device.stages[j];
  const std::string f = fmt::format("stages[{}].", j);
  const bool derivable = d != nullptr;  // the diaphragm stage ran
  const std::complex<double> per_volt = derivable ? d->volume_per_volt.at(s.drive.frequency) : 0.0;
  const double ua = s.drive.voltage_amplitude;
  auto derived = [&](auto value) -> std::optional<double> {
    return derivable ? std::optional<double>(value(per_volt)) : std::nullopt;
  };
  std::vector<Candidate> out;
  const std::string drive_name = fmt::format(
      "stage{}.diaphragm_stroke_volume (diaphragm plate FE, harmonic response at the drive)",
      j + 1);
  if (s.stroke_model == StrokeModel::constant) {
    out.push_back({"stroke_volume",
                   "m^3",
                   derivable,
                   derived([&](std::complex<double> c) { return 2.0 * std::abs(c) * ua; }),
                   drive_name,
                   "",
                   s.stroke_volume,
                   f + "stroke_volume",
                   s.pinned("stroke_volume"),
                   {},
                   {}});
  } else if (s.stroke_model == StrokeModel::dynamic) {
    append_mode_candidates(device, d, out);
    return out;
  } else {
    out.push_back({"electrical_compliance",
                   "m^3/V",
                   derivable,
                   derived([](std::complex<double> c) { return std::abs(c); }),
                   drive_name + ": C_E = |S|",
                   "",
                   {},
                   f + "stroke_model",
                   false,
                   {},
                   {}});
    // The chamber's own pressure always enlarges it (the plate's compliance is
    // positive): the FE value is for a pressure on the opposing (top) face, the
    // chamber side sees its negative, whichever side the chamber is on.
    out.push_back({"pressure_compliance",
                   "m^3/Pa",
                   derivable,
                   d ? std::optional(-d->volume_per_pascal) : std::nullopt,
                   "diaphragm.stroke_volume_per_pascal with the chamber's sign (C_P of Eq. 3-2)",
                   "",
                   {},
                   f + "stroke_model",
                   false,
                   {},
                   {}});
  }
  // The volume lags the drive by arg S; on a top-side chamber it swells when the
  // plate moves down, half a period later.
  out.push_back({"phase",
                 "rad",
                 derivable,
                 derived([&](std::complex<double> c) {
                   return s.drive.phase + std::arg(c) +
                          (device.diaphragm.chamber_face == Face::top ? std::numbers::pi : 0.0);
                 }),
                 "drive phase + arg of the diaphragm's volume response at the drive",
                 "",
                 s.drive.phase,
                 f + "drive.phase",
                 false,
                 {},
                 {}});
  return out;
}

/// The lumped valve's flow law from the device's choice; a table the law
/// interpolates is recorded as an input of its own (its file and range).
void set_flow_law(const std::string& component, const ValveLumped& l,
                  std::map<std::string, double>& x, lumped::Valve& lv,
                  std::vector<LumpedInput>& inputs) {
  switch (l.flow_model) {
    case ValveFlowModel::bernoulli:
      lv.flow_model = lumped::ValveFlowModel::bernoulli;
      lv.flow_coefficient = x["flow_coefficient"];
      return;
    case ValveFlowModel::loss_table:
      lv.flow_model = lumped::ValveFlowModel::loss_table;  // Eq. 3-14 with xi1(h), xi2(h)
      lv.loss_table = l.loss_table;
      inputs.push_back(
          {component, "loss_table_heights", double(lv.loss_table.size()), "-",
           "device: " + l.loss_table_source,
           fmt::format("xi1(h), xi2(h) interpolated linearly in the gap between {:g} and {:g} um, "
                       "held at the end values outside",
                       lv.loss_table.front().gap * 1e6, lv.loss_table.back().gap * 1e6)});
      return;
    case ValveFlowModel::flow_table: {
      lv.flow_model = lumped::ValveFlowModel::flow_table;  // Q(h, dp) interpolated
      lv.flow_table = l.flow_table;
      const auto& rows = lv.flow_table.rows;
      std::size_t points = 0;
      for (const auto& row : rows) points += row.pressure_drop.size();
      inputs.push_back(
          {component, "flow_table_points", double(points), "-", "device: " + l.flow_table_source,
           fmt::format("Q(h, dp) at {} gap heights {:g}..{:g} um, interpolated (Reynolds "
                       "similarity in the gas, the loss law through neighbouring drops, the "
                       "resistance R h^3 linear in h at fixed Q, the end heights' loss factors "
                       "held outside); {} point(s) above their flow tolerance",
                       rows.size(), rows.front().gap * 1e6, rows.back().gap * 1e6,
                       l.flow_table_inaccurate_points)});
      return;
    }
    case ValveFlowModel::lubrication:
    case ValveFlowModel::navier_stokes:
      lv.flow_model = lumped::ValveFlowModel::lubrication;  // Eq. 3-14
      lv.xi1 = x["xi1"];
      lv.xi2 = x["xi2"];
      return;
  }
}

std::string valve_role(std::size_t stage, bool inlet) {
  return fmt::format("stage {} {}", stage + 1, inlet ? "inlet" : "outlet");
}

/// Flow-order valves: (device index, role) for stage 1 inlet, then each
/// stage's outlet and after a config-B plenum the next stage's inlet.
std::vector<std::pair<std::size_t, std::string>> valves_in_flow_order(const Device& device) {
  auto index_of = [&](const std::string& name) {
    return static_cast<std::size_t>(device.find_valve(name) - device.valves.data());
  };
  std::vector<std::pair<std::size_t, std::string>> order;
  order.emplace_back(index_of(device.stages.front().inlet_valve), valve_role(0, true));
  for (std::size_t j = 0; j < device.stages.size(); ++j) {
    order.emplace_back(index_of(device.stages[j].outlet_valve), valve_role(j, false));
    if (j + 1 < device.stages.size() && device.interconnects[j].config == InterconnectConfig::B)
      order.emplace_back(index_of(device.stages[j + 1].inlet_valve), valve_role(j + 1, true));
  }
  return order;
}

[[noreturn]] void throw_missing(const std::vector<std::string>& missing) {
  std::string list;
  for (const std::string& m : missing) list += (list.empty() ? "" : "; ") + m;
  throw InputError("lumped", fmt::format("{} input(s) of the lumped model are neither derived "
                                         "nor given: {}",
                                         missing.size(), list));
}

/// "valves[0].lumped.stiffness at dev.yaml:12:23 (why no solver derives it)",
/// located at the valve's block (a missing key has no place of its own).
std::string missing_entry(const Device& device, const Candidate& c) {
  const std::string valve = c.field.substr(0, c.field.find('.'));
  return fmt::format("{} at {} ({})", c.field, device.location_of(valve + ".plate_radius"),
                     c.not_derived);
}

}  // namespace

void check_lumped_inputs(const Device& device, const DerivationScope& scope) {
  std::vector<std::string> missing;
  for (std::size_t v = 0; v < device.valves.size(); ++v)
    for (const Candidate& c :
         valve_candidates(device, v, nullptr, will_derive(device.valves[v], scope)))
      if (choose(c, device).missing) missing.push_back(missing_entry(device, c));
  if (!missing.empty()) throw_missing(missing);
}

LumpedModel lumped_model_of(const Device& device, const DerivedModel& derived) {
  LumpedModel model;
  lumped::Compressor& c = model.compressor;
  c.gas = device.gas;
  std::vector<std::string> missing;
  std::set<std::string> from_solvers;  // "component/quantity" of every derived input
  auto resolve = [&](const std::string& component, const std::vector<Candidate>& candidates) {
    std::map<std::string, double> values;
    for (const Candidate& cand : candidates) {
      const Choice choice = choose(cand, device);
      if (choice.missing) {
        missing.push_back(missing_entry(device, cand));
        continue;
      }
      values[cand.quantity] = choice.value;
      if (choice.derived) from_solvers.insert(component + "/" + cand.quantity);
      model.inputs.push_back(
          {component, cand.quantity, choice.value, cand.unit, choice.source, choice.reason});
    }
    return values;
  };

  for (const auto& [index, role] : valves_in_flow_order(device)) {
    const Valve& v = device.valves[index];
    const ValveDerivation* d = index < derived.valves.size() ? &derived.valves[index] : nullptr;
    const ValveDerivation none;
    const std::string component =
        fmt::format("valve {} ({}, {})", c.valves.size() + 1, role, v.name);
    auto x = resolve(component, valve_candidates(device, index, d ? d : &none, {}));
    lumped::Valve lv;
    lv.response = lumped::ValveResponse::dynamic;
    lv.stiffness = x["stiffness"];
    lv.effective_mass = x["effective_mass"];
    lv.damping_ratio = x["damping_ratio"];
    lv.discharge_coefficient = 1.0;  // C_d A_v enters Eq. 4-18 as one product
    lv.face_area = x["force_area"];
    lv.restitution = x["restitution"];
    lv.orifice_diameter = x["orifice_diameter"];
    lv.reverse_leak_coefficient = x["reverse_leak_coefficient"];
    lv.initial_gap = x["rest_gap"];
    lv.lift_stop = x["lift_stop"];
    lv.inner_radius = v.seat_hole_radius;
    lv.outer_radius = v.plate_radius;
    set_flow_law(component, v.lumped, x, lv, model.inputs);
    c.valves.push_back(lv);
  }
  if (!missing.empty()) throw_missing(missing);

  for (std::size_t j = 0; j < device.stages.size(); ++j) {
    const Stage& s = device.stages[j];
    const std::string component = fmt::format("stage {}", j + 1);
    auto x = resolve(
        component, stage_candidates(device, j, derived.diaphragm ? &*derived.diaphragm : nullptr));
    lumped::Stage st;
    st.dead_volume = s.dead_volume;
    st.frequency = s.drive.frequency;
    st.phase = x["phase"];
    st.drive_phase = s.drive.phase;
    // A stroke the diaphragm FE derived follows the drive frequency in sweeps.
    if (from_solvers.contains(component + "/stroke_volume") ||
        from_solvers.contains(component + "/electrical_compliance"))
      st.volume_per_volt = derived.diaphragm->volume_per_volt;
    st.drive_amplitude = s.drive.voltage_amplitude;
    st.reference_pressure = device.gas.ambient_pressure;
    if (s.stroke_model == StrokeModel::constant) {
      st.stroke_volume = x["stroke_volume"];
    } else if (s.stroke_model == StrokeModel::dynamic) {
      st.stroke_model = lumped::StrokeModel::dynamic;
      st.phase = s.drive.phase;
      for (int k = 0; k < device.diaphragm.modes; ++k) {
        const std::string q = fmt::format("mode{}_", k + 1);
        lumped::DiaphragmMode m;
        m.modal_mass = 1.0;  // mass-normalised FE modes
        m.modal_stiffness = std::pow(2.0 * std::numbers::pi * x[q + "frequency"], 2);
        m.damping_ratio = x["diaphragm_damping_ratio"];
        m.force_per_volt = x[q + "force_per_volt"];
        m.volume_per_coordinate = x[q + "volume_per_coordinate"];
        if (derived.diaphragm)
          m.center_deflection_per_coordinate =
              derived.diaphragm->modes.at(std::size_t(k)).center_deflection;
        st.diaphragm_modes.push_back(m);
      }
      st.clamped_capacitance = x["clamped_capacitance"];
      st.dielectric_loss_tangent = x["dielectric_loss_tangent"];
      st.stroke_volume = 2.0 * std::abs(st.modal_electrical_compliance()) * st.drive_amplitude;
    } else {
      st.stroke_model = lumped::StrokeModel::diaphragm;
      st.electrical_compliance = x["electrical_compliance"];
      st.pressure_compliance = x["pressure_compliance"];
      st.stroke_volume = 2.0 * st.electrical_compliance * st.drive_amplitude;
    }
    c.stages.push_back(st);
    if (j + 1 < device.stages.size()) {
      const Interconnect& ic = device.interconnects[j];
      c.interconnect_volumes.push_back(ic.config == InterconnectConfig::B ? ic.volume : 0.0);
    }
  }
  return model;
}

nlohmann::ordered_json lumped_inputs_json(const std::vector<LumpedInput>& inputs) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const LumpedInput& i : inputs)
    list.push_back({{"component", i.component},
                    {"quantity", i.quantity},
                    {"value", i.value},
                    {"unit", i.unit},
                    {"source", i.source},
                    {"reason", i.reason}});
  return list;
}

}  // namespace microcomp::pipeline
