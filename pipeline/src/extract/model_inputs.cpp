#include "model_inputs.hpp"

#include <fmt/format.h>

#include <cmath>

#include "microcomp/core/errors.hpp"
#include "stages.hpp"

namespace microcomp::pipeline {
namespace {

/// A lumped valve parameter the device must give (until a solver derives it).
double needed(const Device& device, std::size_t valve_index, const char* key,
              const std::optional<double>& value) {
  if (value) return *value;
  const std::string field = fmt::format("valves[{}].lumped.{}", valve_index, key);
  throw InputError(field, "needed by the lumped compressor model and not given",
                   device.location_of(fmt::format("valves[{}].plate_radius", valve_index)));
}

lumped::Valve lumped_valve(const Device& device, const std::string& name,
                           const DerivedModelInputs& derived) {
  std::size_t index = 0;
  while (index < device.valves.size() && device.valves[index].name != name) ++index;
  const Valve& v = device.valves.at(index);
  lumped::Valve out;
  out.response = lumped::ValveResponse::dynamic;
  out.effective_mass = needed(device, index, "effective_mass", v.lumped.effective_mass);
  out.stiffness = needed(device, index, "stiffness", v.lumped.stiffness);
  out.damping_ratio =
      index < derived.valve_damping_ratio.size() && derived.valve_damping_ratio[index]
          ? *derived.valve_damping_ratio[index]
          : needed(device, index, "damping_ratio", v.lumped.damping_ratio);
  out.restitution = needed(device, index, "restitution", v.lumped.restitution);
  out.force_coefficient =
      needed(device, index, "discharge_coefficient", v.lumped.discharge_coefficient);
  out.flow_coefficient = needed(device, index, "flow_coefficient", v.lumped.flow_coefficient);
  out.face_area = needed(device, index, "face_area", v.lumped.face_area);
  out.port_diameter = needed(device, index, "orifice_diameter", v.lumped.orifice_diameter);
  out.inner_radius = v.seat_hole_radius;
  out.outer_radius = v.plate_radius;
  out.leak_coefficient = v.lumped.reverse_leak_coefficient.value_or(0.0);
  out.flow_model = lumped::ValveFlowModel::bernoulli;
  if (v.lumped.flow_model == "lubrication") {
    out.flow_model = lumped::ValveFlowModel::lubrication;  // Eq. 3-14
    out.xi1 = v.lumped.loss_factor_viscous.value_or(1.0);
    out.xi2 = v.lumped.loss_factor_inertial.value_or(0.0);
  } else if (v.lumped.flow_model == "navier_stokes") {
    if (index >= derived.navier_stokes_loss_factors.size() ||
        !(derived.navier_stokes_loss_factors[index].first > 0.0))
      throw InputError(fmt::format("valves[{}].lumped.flow_model", index),
                       "'navier_stokes' needs the Navier-Stokes loss factors at the working gap "
                       "(do not skip that stage)",
                       device.location_of(fmt::format("valves[{}].plate_radius", index)));
    out.flow_model = lumped::ValveFlowModel::lubrication;
    out.xi1 = derived.navier_stokes_loss_factors[index].first;
    out.xi2 = derived.navier_stokes_loss_factors[index].second;
  }
  return out;
}

}  // namespace

fem::Laminate laminate_of(const Device& device) {
  fem::Laminate lam;
  lam.outer_radius = device.diaphragm.plate_radius();
  lam.edge = device.diaphragm.edge == EdgeCondition::clamped ? fem::EdgeSupport::clamped
                                                             : fem::EdgeSupport::simply_supported;
  for (const Layer& l : device.diaphragm.layers) {
    fem::Layer f;
    f.name = l.name;
    f.youngs_modulus = l.material.youngs_modulus;
    f.poisson_ratio = l.material.poisson_ratio;
    f.density = l.material.density;
    f.thickness = l.thickness;
    f.r_inner = 0.0;
    f.r_outer = l.radius;
    f.piezoelectric = l.piezo;
    if (l.piezo) {
      f.d31 = l.material.d31;
      f.permittivity = l.material.permittivity;
    }
    lam.layers.push_back(std::move(f));
  }
  return lam;
}

fem::Face opposing_face() { return fem::Face::top; }

lumped::Compressor compressor_of(const Device& device, const DerivedModelInputs& derived) {
  lumped::Compressor c;
  c.gas.inlet_pressure = device.gas.ambient_pressure;
  c.gas.inlet_density = device.gas.density;
  c.gas.polytropic_index = device.gas.polytropic_index;
  c.gas.viscosity = device.gas.viscosity;
  for (std::size_t j = 0; j < device.stages.size(); ++j) {
    const Stage& s = device.stages[j];
    if (!s.stroke_volume)
      throw InputError(fmt::format("stages[{}].stroke_volume", j),
                       "needed by the lumped compressor model and not given",
                       device.location_of(fmt::format("stages[{}].dead_volume", j)));
    lumped::Stage st;
    st.stroke_volume = *s.stroke_volume;
    st.dead_volume = s.dead_volume;
    st.frequency = s.drive.frequency;
    st.phase = s.drive.phase;
    st.drive_amplitude = s.drive.voltage_amplitude;
    st.reference_pressure = device.gas.ambient_pressure;
    if (s.stroke_model == "diaphragm") {
      if (j >= derived.diaphragm_compliance.size() ||
          !(derived.diaphragm_compliance[j].first > 0.0))
        throw InputError(fmt::format("stages[{}].stroke_model", j),
                         "'diaphragm' needs the diaphragm model's compliances",
                         device.location_of(fmt::format("stages[{}].dead_volume", j)));
      st.stroke_model = lumped::StrokeModel::diaphragm;
      st.electrical_compliance = derived.diaphragm_compliance[j].first;
      st.pressure_compliance = derived.diaphragm_compliance[j].second;
    }
    c.stages.push_back(st);
  }
  // Valves in flow order: stage 1 inlet; then per stage its outlet, and after a
  // config-B plenum the next stage's inlet.
  c.valves.push_back(lumped_valve(device, device.stages.front().inlet_valve, derived));
  for (std::size_t j = 0; j < device.stages.size(); ++j) {
    c.valves.push_back(lumped_valve(device, device.stages[j].outlet_valve, derived));
    if (j + 1 < device.stages.size()) {
      const Interconnect& ic = device.interconnects[j];
      c.interconnect_volumes.push_back(ic.config == InterconnectConfig::B ? ic.volume : 0.0);
      if (ic.config == InterconnectConfig::B)
        c.valves.push_back(lumped_valve(device, device.stages[j + 1].inlet_valve, derived));
    }
  }
  return c;
}

DerivedModelInputs derived_inputs_from(const Device& device, const ParameterSet& parameters) {
  DerivedModelInputs d;
  d.diaphragm_compliance.assign(device.stages.size(), {0.0, 0.0});
  for (std::size_t j = 0; j < device.stages.size(); ++j) {
    const std::string stroke = fmt::format("stage{}.diaphragm_stroke_volume", j + 1);
    const double amplitude = device.stages[j].drive.voltage_amplitude;
    if (device.stages[j].stroke_model == "diaphragm" && parameters.contains(stroke) &&
        amplitude > 0.0)
      d.diaphragm_compliance[j] = {
          parameters.at(stroke).value / (2.0 * amplitude),
          std::abs(parameters.at("diaphragm.stroke_volume_per_pascal").value)};
  }
  d.navier_stokes_loss_factors.assign(device.valves.size(), {0.0, 0.0});
  for (std::size_t v = 0; v < device.valves.size(); ++v) {
    const std::string prefix =
        device.valves.size() == 1 ? std::string("valve.") : "valve." + device.valves[v].name + ".";
    if (device.valves[v].lumped.flow_model == "navier_stokes" &&
        parameters.contains(prefix + "loss_factor_viscous"))
      d.navier_stokes_loss_factors[v] = {parameters.at(prefix + "loss_factor_viscous").value,
                                         parameters.at(prefix + "loss_factor_inertial").value};
  }
  d.valve_damping_ratio.assign(device.valves.size(), std::nullopt);
  for (std::size_t v = 0; v < device.valves.size(); ++v)
    if (parameters.contains(valve_prefix(device, device.valves[v]) + "damping_ratio"))
      d.valve_damping_ratio[v] =
          parameters.at(valve_prefix(device, device.valves[v]) + "damping_ratio").value;
  return d;
}

DerivedModelInputs compute_derived_inputs(const Device& device) {
  bool needs_diaphragm = false, needs_navier_stokes = false;
  for (const Stage& s : device.stages) needs_diaphragm |= s.stroke_model == "diaphragm";
  for (const Valve& v : device.valves)
    needs_navier_stokes |= v.lumped.flow_model == "navier_stokes";
  ExtractOutput scratch;  // the extract stages, kept in memory only
  if (needs_diaphragm) extract_diaphragm(device, scratch);
  if (needs_navier_stokes) extract_loss_factors(device, scratch);
  return derived_inputs_from(device, scratch.parameters);
}

}  // namespace microcomp::pipeline
