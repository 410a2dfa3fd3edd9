// What `microcomp extract` produces and how it reaches the disk:
//  - ParameterSet: the named numbers of parameters.json, each with unit, model,
//    uncertainty and the settings that produced it;
//  - Table: a CSV table with units in its header ("r [m]").
// Where they are written, and how safely, is output.hpp.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace microcomp::pipeline {

struct Parameter {
  double value = 0.0;
  std::string unit;             // SI, e.g. "m^3/V"; "-" for dimensionless
  std::string model;            // the model and equation it comes from
  std::optional<double> sigma;  // one standard deviation, where a fit gave one
  nlohmann::ordered_json settings = nlohmann::ordered_json::object();  // mesh, tolerance, ...
};

/// Named parameters in insertion order; names are dotted ("stage1.theoretical_pressure_ratio").
class ParameterSet {
 public:
  /// Adds a parameter. Throws std::logic_error on a duplicate name or a
  /// non-finite value: a NaN never reaches parameters.json.
  void add(const std::string& name, Parameter parameter);
  bool contains(const std::string& name) const;
  const Parameter& at(const std::string& name) const;
  const std::vector<std::pair<std::string, Parameter>>& entries() const { return entries_; }

  /// The parameters.json document:
  /// {"device": ..., "version": ..., "parameters": {NAME: {value, unit, model, sigma, settings}}}
  nlohmann::ordered_json to_json(const std::string& device, const std::string& version) const;

 private:
  std::vector<std::pair<std::string, Parameter>> entries_;
};

/// A CSV table. Column names carry their unit in brackets: "back_pressure [Pa]".
struct Table {
  std::string file_name;  // e.g. "performance_curve.csv"
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

/// A column name or axis label "name [unit]" -> {"name", "unit"}; without
/// brackets -> {label, ""}.
std::pair<std::string, std::string> split_label(const std::string& label);

/// Writes a Table as CSV (10 significant digits, '.' decimal point). Throws
/// WriteError naming the file if it cannot be written to the end.
void write_csv(const Table& table, const std::filesystem::path& path);

/// A text cell of a CSV file: quoted (RFC 4180) if it holds a comma, a quote or
/// a line break; a line break becomes a space, so a row stays one line.
std::string csv_field(const std::string& text);

/// A name as part of a file name: "performance.max_pressure_rise" ->
/// "performance_max_pressure_rise" (letters and digits kept, all else '_').
std::string file_stem(const std::string& name);

}  // namespace microcomp::pipeline
