// Devices: read from a file, from a dict (the same YAML schema as a device
// file, docs/device-schema.md) or the built-in one, with the program's checks
// and located messages.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <string>

#include "bindings.hpp"
#include "microcomp/pipeline/device.hpp"

namespace microcomp::python {
namespace {

namespace mp = microcomp::pipeline;

/// A YAML scalar as Python reads it: an integer or a number where the whole text
/// is one, true/false as bool, anything else ("20 um") as text.
py::object scalar_of(const std::string& text) {
  long long i = 0;
  const char* end = text.data() + text.size();
  if (auto [p, ec] = std::from_chars(text.data(), end, i); ec == std::errc() && p == end)
    return py::int_(i);
  double d = 0.0;
  if (auto [p, ec] = std::from_chars(text.data(), end, d); ec == std::errc() && p == end)
    return py::float_(d);
  if (text == "true") return py::bool_(true);
  if (text == "false") return py::bool_(false);
  return py::str(text);
}

py::object python_of(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      py::dict d;
      for (const auto& kv : node) d[py::str(kv.first.as<std::string>())] = python_of(kv.second);
      return d;
    }
    case YAML::NodeType::Sequence: {
      py::list l;
      for (const auto& item : node) l.append(python_of(item));
      return l;
    }
    case YAML::NodeType::Scalar:
      return scalar_of(node.Scalar());
    default:
      return py::none();
  }
}

/// A dict of the device schema as YAML; `where` is the dotted path for errors.
YAML::Node yaml_of(const py::handle& value, const std::string& where) {
  if (py::isinstance<py::dict>(value)) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& [key, item] : value.cast<py::dict>()) {
      const std::string name = py::str(key);
      map[name] = yaml_of(item, where.empty() ? name : where + "." + name);
    }
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const auto& item : value)
      seq.push_back(yaml_of(item, where + "[" + std::to_string(i++) + "]"));
    return seq;
  }
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(value)) return YAML::Node(py::str(value).cast<std::string>());
  if (py::isinstance<py::float_>(value))  // repr: the shortest text that reads back exactly
    return YAML::Node(py::repr(value).cast<std::string>());
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  throw InputError(where,
                   "must be a dict, list, number, bool or text, got " +
                       py::str(py::type::of(value)).cast<std::string>(),
                   "dict");
}

mp::Device device_from_dict(const py::dict& spec, const std::string& name) {
  YAML::Emitter out;
  out << yaml_of(spec, "");
  return mp::parse_device(out.c_str(), name, std::filesystem::current_path());
}

}  // namespace

void bind_devices(py::module_& m) {
  py::class_<mp::Device>(m, "Device", "A device file as read and checked (docs/device-schema.md).")
      .def_readonly("name", &mp::Device::name, "The device's name")
      .def_readonly("source", &mp::Device::source, "The file it was read from")
      .def_readonly("text", &mp::Device::text, "The YAML it was read from")
      .def_property_readonly(
          "stage_count", [](const mp::Device& d) { return d.stages.size(); },
          "Number of compressor stages")
      .def_property_readonly(
          "valve_names",
          [](const mp::Device& d) {
            std::vector<std::string> names;
            for (const auto& v : d.valves) names.push_back(v.name);
            return names;
          },
          "Names of the device's valves, in device order")
      .def(
          "to_dict", [](const mp::Device& d) { return python_of(YAML::Load(d.text)); },
          "The device file as a dict (values with units stay text, '20 um'): change it and\n"
          "read it back with device_from_dict.")
      .def("__repr__",
           [](const mp::Device& d) { return "<Device '" + d.name + "' from " + d.source + ">"; });

  m.def("load_device", &mp::load_device, py::arg("path"),
        "Reads and checks a device file; raises InputError naming every problem with its "
        "file:line:col.");
  m.def("device_from_dict", &device_from_dict, py::arg("spec"), py::arg("name") = "<dict>",
        "A device from a dict of the device-file schema (docs/device-schema.md): values\n"
        "with units as text ('20 um', '3.5 GPa'). Checked as a file is; InputError\n"
        "messages name the field and its place in the YAML the dict reads as ('name').");
  m.def("default_device", &mp::default_device, "The built-in device (le-single-stage).");
}

}  // namespace microcomp::python
