#include "microcomp/pipeline/csv.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/embedded_files.hpp"
#include "microcomp/pipeline/input_file.hpp"

namespace microcomp::pipeline {
namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  fields.push_back(trim(cur));
  return fields;
}

}  // namespace

CsvTable CsvTable::parse(std::string_view text, std::string display_name) {
  CsvTable t;
  t.name_ = std::move(display_name);
  // Encodings: a UTF-8 byte-order mark (Excel writes one) is dropped; UTF-16 and
  // UTF-32 are refused by name rather than read as garbage.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  if (text.starts_with("\xFF\xFE") || text.starts_with("\xFE\xFF") ||
      text.starts_with(std::string_view("\0\0\xFE\xFF", 4)))
    throw InputError("", "is UTF-16 or UTF-32 encoded; save it as UTF-8 (or ASCII) CSV", t.name_);
  if (text.find('\0') != std::string_view::npos)
    throw InputError("", "contains NUL bytes: not a text CSV (UTF-16 without a byte-order mark?)",
                     t.name_);
  std::istringstream in{std::string(text)};
  std::string line;
  bool have_header = false;
  while (std::getline(in, line)) {
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    auto fields = split_line(line);
    if (!have_header) {
      for (auto& f : fields) {
        // The unit bracket opens the cell or follows a space: a name may hold an
        // index ("valves[0].seat_hole_radius [m]", a design study's column).
        auto open = f.find('[');
        while (open != std::string::npos && open > 0 &&
               !std::isspace(static_cast<unsigned char>(f[open - 1])))
          open = f.find('[', open + 1);
        const auto close = open == std::string::npos ? open : f.find(']', open);
        if (open != std::string::npos && close != std::string::npos && close > open) {
          if (!trim(f.substr(close + 1)).empty())
            throw InputError("", "header '" + f + "': text after the [unit]", t.name_ + ":header");
          t.header_units_.push_back(trim(f.substr(open + 1, close - open - 1)));
          f = trim(f.substr(0, open));
        } else {
          t.header_units_.emplace_back();
        }
        t.header_.push_back(f);
      }
      have_header = true;
      continue;
    }
    if (fields.size() > t.header_.size()) {
      for (std::size_t i = t.header_.size(); i < fields.size(); ++i)
        fields[t.header_.size() - 1] += ", " + fields[i];
      fields.resize(t.header_.size());
    }
    if (fields.size() < t.header_.size())
      throw InputError("",
                       "row has " + std::to_string(fields.size()) + " fields, the header has " +
                           std::to_string(t.header_.size()),
                       t.name_ + ":row " + std::to_string(t.cells_.size() + 1));
    t.cells_.push_back(std::move(fields));
  }
  if (!have_header) throw InputError("", "no header row", t.name_);
  return t;
}

CsvTable CsvTable::load(const std::string& path) {
  return parse(read_input_file(path, "CSV file"), path);
}

CsvTable CsvTable::embedded(std::string_view relative_path) {
  const auto text = embedded_file(relative_path);
  if (!text) throw std::logic_error("embedded file missing: " + std::string(relative_path));
  return parse(*text, std::string(relative_path));
}

bool CsvTable::has_column(std::string_view name) const {
  for (const auto& h : header_)
    if (h == name) return true;
  return false;
}

std::size_t CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  throw InputError(std::string(name), "no such column", name_);
}

std::string CsvTable::where(std::size_t row) const {
  return name_ + ":row " + std::to_string(row + 1);
}

const std::string& CsvTable::text(std::size_t row, std::string_view column_name) const {
  if (row >= cells_.size()) throw std::out_of_range(name_ + ": no row " + std::to_string(row + 1));
  return cells_[row][column(column_name)];
}

double CsvTable::number(std::size_t row, std::string_view column_name) const {
  const std::string& s = text(row, column_name);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size())
    throw InputError(std::string(column_name), "expected a number, got '" + s + "'", where(row));
  // strtod reads "inf", "nan" and saturates "1e400" to infinity: none is a measurement.
  if (!std::isfinite(v))
    throw InputError(std::string(column_name), "expected a finite number, got '" + s + "'",
                     where(row));
  return v;
}

double CsvTable::number_as(std::size_t row, std::string_view column_name,
                           const Dimension& expected) const {
  const std::size_t c = column(column_name);
  const std::string& unit = header_units_[c];
  Quantity scale;
  try {
    scale = parse_unit(unit);
  } catch (const InputError& e) {
    throw InputError(std::string(column_name), e.message(), name_ + ":header");
  }
  if (!(scale.dimension == expected))
    throw InputError(std::string(column_name),
                     "column unit '" + unit + "' is not a " + expected.describe(),
                     name_ + ":header");
  const double value = number(row, column_name) * scale.value;
  const PlausibleMagnitude range = plausible_magnitude(expected);
  if (!std::isfinite(value) ||
      (value != 0.0 && (std::abs(value) < range.min || std::abs(value) > range.max)))
    throw InputError(std::string(column_name),
                     fmt::format("'{} {}' is outside the plausible range of a {}: {:g} to {:g} {} "
                                 "in magnitude (docs/device-schema.md)",
                                 text(row, column_name), unit, expected.describe(), range.min,
                                 range.max, named_si_unit(expected)),
                     where(row));
  return value;
}

double CsvTable::lookup(std::string_view key_column, std::string_view key,
                        std::string_view value_column) const {
  for (std::size_t r = 0; r < rows(); ++r)
    if (text(r, key_column) == key) return number(r, value_column);
  throw std::logic_error(name_ + " has no row with " + std::string(key_column) + " = " +
                         std::string(key));
}

int CsvTable::printed_decimals(std::size_t row, std::string_view column_name) const {
  const std::string& s = text(row, column_name);
  const auto dot = s.find('.');
  if (dot == std::string::npos) return 0;
  int n = 0;
  for (std::size_t i = dot + 1; i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); ++i)
    ++n;
  return n;
}

}  // namespace microcomp::pipeline
