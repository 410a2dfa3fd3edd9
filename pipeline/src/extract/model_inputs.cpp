#include "model_inputs.hpp"

#include <fmt/format.h>

#include "microcomp/core/errors.hpp"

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

lumped::Valve lumped_valve(const Device& device, const std::string& name) {
  std::size_t index = 0;
  while (index < device.valves.size() && device.valves[index].name != name) ++index;
  const Valve& v = device.valves.at(index);
  lumped::Valve out;
  out.response = lumped::ValveResponse::dynamic;
  out.effective_mass = needed(device, index, "effective_mass", v.lumped.effective_mass);
  out.stiffness = needed(device, index, "stiffness", v.lumped.stiffness);
  out.damping_ratio = needed(device, index, "damping_ratio", v.lumped.damping_ratio);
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

lumped::Compressor compressor_of(const Device& device) {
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
    c.stages.push_back(st);
  }
  // Valves in flow order: stage 1 inlet; then per stage its outlet, and after a
  // config-B plenum the next stage's inlet.
  c.valves.push_back(lumped_valve(device, device.stages.front().inlet_valve));
  for (std::size_t j = 0; j < device.stages.size(); ++j) {
    c.valves.push_back(lumped_valve(device, device.stages[j].outlet_valve));
    if (j + 1 < device.stages.size()) {
      const Interconnect& ic = device.interconnects[j];
      c.interconnect_volumes.push_back(ic.config == InterconnectConfig::B ? ic.volume : 0.0);
      if (ic.config == InterconnectConfig::B)
        c.valves.push_back(lumped_valve(device, device.stages[j + 1].inlet_valve));
    }
  }
  return c;
}

}  // namespace microcomp::pipeline
