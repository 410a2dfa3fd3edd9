#include "valve_names.hpp"

namespace microcomp::pipeline {

std::string valve_prefix(const Device& device, const Valve& valve) {
  return device.valves.size() == 1 ? std::string("valve.") : "valve." + valve.name + ".";
}

}  // namespace microcomp::pipeline
