#include "microcomp/pipeline/results.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "microcomp/pipeline/output.hpp"

namespace microcomp::pipeline {

void ParameterSet::add(const std::string& name, Parameter parameter) {
  if (contains(name)) throw std::logic_error("parameter '" + name + "' added twice");
  if (!std::isfinite(parameter.value) || (parameter.sigma && !std::isfinite(*parameter.sigma)))
    throw std::logic_error("parameter '" + name + "' is not finite");
  entries_.emplace_back(name, std::move(parameter));
}

bool ParameterSet::contains(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.first == name) return true;
  return false;
}

const Parameter& ParameterSet::at(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.first == name) return e.second;
  throw std::out_of_range("no parameter '" + name + "'");
}

nlohmann::ordered_json ParameterSet::to_json(const std::string& device,
                                             const std::string& version) const {
  nlohmann::ordered_json doc;
  doc["device"] = device;
  doc["version"] = version;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (const auto& [name, p] : entries_) {
    nlohmann::ordered_json j;
    j["value"] = p.value;
    j["unit"] = p.unit;
    j["model"] = p.model;
    j["sigma"] = p.sigma ? nlohmann::ordered_json(*p.sigma) : nlohmann::ordered_json(nullptr);
    j["settings"] = p.settings;
    params[name] = std::move(j);
  }
  doc["parameters"] = std::move(params);
  return doc;
}

void write_csv(const Table& table, const std::filesystem::path& path) {
  std::string out;
  for (std::size_t c = 0; c < table.columns.size(); ++c) out += (c ? "," : "") + table.columns[c];
  out += '\n';
  for (const auto& row : table.rows) {
    if (row.size() != table.columns.size())
      throw std::logic_error("table " + table.file_name + ": row width differs from header");
    for (std::size_t c = 0; c < row.size(); ++c)
      out += fmt::format("{}{:.10g}", c ? "," : "", row[c]);
    out += '\n';
  }
  write_file(path, out);
}

}  // namespace microcomp::pipeline
