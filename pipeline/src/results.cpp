#include "microcomp/pipeline/results.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/output.hpp"

namespace microcomp::pipeline {

namespace {

/// The first non-finite number in a settings tree, as "key.key[3]", or "".
std::string non_finite_path(const nlohmann::ordered_json& j, const std::string& path) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return path.empty() ? "." : path;
  if (j.is_object())
    for (const auto& [key, value] : j.items())
      if (auto p = non_finite_path(value, path + "." + key); !p.empty()) return p;
  if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i)
      if (auto p = non_finite_path(j[i], path + "[" + std::to_string(i) + "]"); !p.empty())
        return p;
  return "";
}

}  // namespace

void ParameterSet::add(const std::string& name, Parameter parameter) {
  if (contains(name)) throw std::logic_error("parameter '" + name + "' added twice");
  // A number that reaches a result file is finite: anything else is a failed
  // computation, named (exit 3), never a null or an inf in the file.
  if (!std::isfinite(parameter.value))
    throw SolverError("result " + name, fmt::format("the value is {}", parameter.value));
  if (parameter.sigma && !std::isfinite(*parameter.sigma))
    throw SolverError("result " + name, fmt::format("its sigma is {}", *parameter.sigma));
  if (const std::string at = non_finite_path(parameter.settings, ""); !at.empty())
    throw SolverError("result " + name, "its setting " + at.substr(1) + " is not finite");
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

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text)
    q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' || c == '\r' ? ' ' : c);
  return q + "\"";
}

std::pair<std::string, std::string> split_label(const std::string& label) {
  const auto open = label.rfind('[');
  if (open == std::string::npos || label.back() != ']') return {label, ""};
  std::string name = label.substr(0, open);
  while (!name.empty() && name.back() == ' ') name.pop_back();
  return {name, label.substr(open + 1, label.size() - open - 2)};
}

std::string file_stem(const std::string& name) {
  std::string stem;
  for (char c : name) stem += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return stem;
}

void write_csv(const Table& table, const std::filesystem::path& path) {
  std::string out;
  for (std::size_t c = 0; c < table.columns.size(); ++c)
    out += (c ? "," : "") + csv_field(table.columns[c]);
  out += '\n';
  for (const auto& row : table.rows) {
    if (row.size() != table.columns.size())
      throw std::logic_error("table " + table.file_name + ": row width differs from header");
    for (std::size_t c = 0; c < row.size(); ++c) {
      // NaN marks a value that does not exist (a failed point's fit): an empty
      // cell. An infinity is a failed computation.
      if (std::isinf(row[c]))
        throw SolverError("table " + table.file_name,
                          fmt::format("column '{}' is infinite in row {}", table.columns[c],
                                      &row - table.rows.data() + 1));
      out += c ? "," : "";
      if (!std::isnan(row[c])) out += fmt::format("{:.10g}", row[c]);
    }
    out += '\n';
  }
  write_file(path, out);
}

}  // namespace microcomp::pipeline
