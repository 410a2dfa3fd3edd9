// Reading CSV tables at the edge: reference data (validation/data) and measured
// curves. A header cell may carry its unit in brackets ("flow [sccm]"); numbers
// are converted to SI on request. Errors name the file and row.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "microcomp/pipeline/units.hpp"

namespace microcomp::pipeline {

class CsvTable {
 public:
  /// Parses text; display_name appears in errors ("data.csv:row 4").
  /// Fields may be double-quoted; a row with more fields than the header folds
  /// the extra ones into its last column (free-text notes with commas).
  static CsvTable parse(std::string_view text, std::string display_name);
  /// Reads a file; throws InputError if it cannot be opened.
  static CsvTable load(const std::string& path);
  /// A file compiled into the program (validation/data/...).
  static CsvTable embedded(std::string_view relative_path);

  std::size_t rows() const { return cells_.size(); }
  const std::vector<std::string>& header() const { return header_; }
  /// Index of a column by name (the part before any "[unit]"); throws InputError.
  std::size_t column(std::string_view name) const;
  bool has_column(std::string_view name) const;
  const std::string& text(std::size_t row, std::string_view column_name) const;
  /// The cell as a number in the header's unit, converted to SI if the header
  /// has "[unit]" and expected is given. Throws InputError naming file:row.
  double number(std::size_t row, std::string_view column_name) const;
  double number_as(std::size_t row, std::string_view column_name, const Dimension& expected) const;
  /// The number in value_column of the first row whose key_column reads key
  /// (reference tables of "quantity,value,unit,source" rows). Throws
  /// std::logic_error if no row matches: the embedded data is part of the build.
  double lookup(std::string_view key_column, std::string_view key,
                std::string_view value_column = "value") const;
  /// Number of digits after the decimal point as printed ("1.44" -> 2, "3.8" -> 1).
  int printed_decimals(std::size_t row, std::string_view column_name) const;
  /// "file:row N" (1-based data row, header is row 0).
  std::string where(std::size_t row) const;
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::vector<std::string> header_;
  std::vector<std::string> header_units_;
  std::vector<std::vector<std::string>> cells_;
};

}  // namespace microcomp::pipeline
