#include "microcomp/pipeline/units.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "microcomp/core/errors.hpp"

namespace microcomp::pipeline {
namespace {

struct UnitSymbol {
  std::string_view symbol;
  double factor;  // SI value of one unit
  Dimension dimension;
  bool prefixable;
};

Dimension dim(int m, int kg, int s, int a = 0, int k = 0, int rad = 0) {
  return {{m, kg, s, a, k, rad}};
}

const std::vector<UnitSymbol>& unit_symbols() {
  static const std::vector<UnitSymbol> table = {
      {"m", 1.0, dim(1, 0, 0), true},
      {"g", 1e-3, dim(0, 1, 0), true},
      {"s", 1.0, dim(0, 0, 1), true},
      {"Hz", 1.0, dim(0, 0, -1), true},
      {"N", 1.0, dim(1, 1, -2), true},
      {"Pa", 1.0, dim(-1, 1, -2), true},
      {"J", 1.0, dim(2, 1, -2), true},
      {"W", 1.0, dim(2, 1, -3), true},
      {"V", 1.0, dim(2, 1, -3, -1), true},
      {"C", 1.0, dim(0, 0, 1, 1), true},
      {"F", 1.0, dim(-2, -1, 4, 2), true},
      {"A", 1.0, dim(0, 0, 0, 1), true},
      {"K", 1.0, dim(0, 0, 0, 0, 1), false},
      {"bar", 1e5, dim(-1, 1, -2), true},
      {"atm", 101325.0, dim(-1, 1, -2), false},
      {"psi", 6894.757293168, dim(-1, 1, -2), true},
      {"L", 1e-3, dim(3, 0, 0), true},
      {"min", 60.0, dim(0, 0, 1), false},
      {"sccm", kSccmInKgPerSecond, dim(0, 1, -1), false},
      {"deg", std::numbers::pi / 180.0, dim(0, 0, 0, 0, 0, 1), false},
      {"rad", 1.0, dim(0, 0, 0, 0, 0, 1), false},
  };
  return table;
}

const std::vector<std::pair<std::string_view, double>>& prefixes() {
  static const std::vector<std::pair<std::string_view, double>> table = {
      {"p", 1e-12}, {"n", 1e-9}, {"u", 1e-6}, {"\xC2\xB5", 1e-6},  // µ (UTF-8)
      {"m", 1e-3},  {"c", 1e-2}, {"k", 1e3},  {"M", 1e6},         {"G", 1e9}};
  return table;
}

const UnitSymbol* find_symbol(std::string_view s) {
  for (const auto& u : unit_symbols())
    if (u.symbol == s) return &u;
  return nullptr;
}

/// One symbol with an optional prefix: exact symbols win ("min", "Pa"), then
/// prefix + symbol ("mm", "kPa", "ms").
Quantity resolve_symbol(std::string_view s, std::string_view whole) {
  if (const UnitSymbol* u = find_symbol(s)) return {u->factor, u->dimension};
  for (const auto& [prefix, scale] : prefixes()) {
    if (s.size() > prefix.size() && s.substr(0, prefix.size()) == prefix) {
      const UnitSymbol* u = find_symbol(s.substr(prefix.size()));
      if (u && u->prefixable) return {scale * u->factor, u->dimension};
    }
  }
  throw InputError("", "unknown unit '" + std::string(s) + "' in '" + std::string(whole) + "'");
}

class UnitParser {
 public:
  explicit UnitParser(std::string_view text) : text_(text) {}

  Quantity parse() {
    Quantity q = product();
    skip_space();
    if (pos_ != text_.size()) fail("unexpected '" + std::string(1, text_[pos_]) + "'");
    return q;
  }

 private:
  Quantity product() {
    Quantity result{1.0, Dimension::none()};
    bool first = true;
    while (true) {
      skip_space();
      if (pos_ >= text_.size() || text_[pos_] == ')') break;
      bool divide = false;
      if (text_[pos_] == '/') {
        divide = true;
        ++pos_;
      } else if (text_[pos_] == '*') {
        if (first) fail("a unit cannot start with '*'");
        ++pos_;
      }
      skip_space();
      Quantity f = factor();
      const Dimension& d = f.dimension;
      const long long sign = divide ? -1 : 1;
      result.value = divide ? result.value / f.value : result.value * f.value;
      result.dimension = checked(result.dimension, [&](int e, std::size_t k) {
        return static_cast<long long>(e) + sign * d.exponent[k];
      });
      first = false;
    }
    return result;
  }

  Quantity factor() {
    if (pos_ < text_.size() && text_[pos_] == '(') {
      // Bounded recursion: no unit a person writes nests deeper.
      if (++depth_ > kMaxNesting)
        fail("parentheses nested deeper than " + std::to_string(kMaxNesting));
      ++pos_;
      Quantity inner = product();
      --depth_;
      if (pos_ >= text_.size() || text_[pos_] != ')') fail("missing ')'");
      ++pos_;
      return power(inner);
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && is_symbol_char(text_[pos_])) ++pos_;
    if (pos_ == start) fail("expected a unit symbol");
    return power(resolve_symbol(text_.substr(start, pos_ - start), text_));
  }

  Quantity power(Quantity q) {
    if (pos_ < text_.size() && text_[pos_] == '^') {
      ++pos_;
      int p = 0;
      const char* begin = text_.data() + pos_;
      const auto [end, ec] = std::from_chars(begin, text_.data() + text_.size(), p);
      if (ec != std::errc() || end == begin) fail("expected an integer power after '^'");
      if (std::abs(p) > kMaxPower)
        fail("power " + std::to_string(p) + " beyond +-" + std::to_string(kMaxPower));
      pos_ += static_cast<std::size_t>(end - begin);
      q.value = std::pow(q.value, p);
      q.dimension =
          checked(q.dimension, [p](int e, std::size_t) { return static_cast<long long>(e) * p; });
    }
    return q;
  }

  /// Nesting, power and exponent limits: far beyond any physical unit, and small
  /// enough that the arithmetic stays in int and the recursion shallow.
  static constexpr int kMaxNesting = 16;
  static constexpr int kMaxPower = 12;
  static constexpr long long kMaxExponent = 64;

  /// Each base exponent through `combine` (in wide integers), refused beyond
  /// +-kMaxExponent.
  template <class Combine>
  Dimension checked(const Dimension& d, Combine combine) const {
    Dimension out;
    for (std::size_t k = 0; k < d.exponent.size(); ++k) {
      const long long e = combine(d.exponent[k], k);
      if (e > kMaxExponent || e < -kMaxExponent)
        fail("a base-unit exponent beyond +-" + std::to_string(kMaxExponent));
      out.exponent[k] = static_cast<int>(e);
    }
    return out;
  }

  static bool is_symbol_char(char c) {
    return std::isalpha(static_cast<unsigned char>(c)) || static_cast<unsigned char>(c) >= 0x80;
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  [[noreturn]] void fail(const std::string& why) const {
    const std::string shown =
        text_.size() <= 60 ? std::string(text_) : std::string(text_.substr(0, 57)) + "...";
    throw InputError("", "bad unit '" + shown + "': " + why);
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

Dimension Dimension::operator*(const Dimension& o) const {
  Dimension d;
  for (std::size_t i = 0; i < exponent.size(); ++i) d.exponent[i] = exponent[i] + o.exponent[i];
  return d;
}

Dimension Dimension::operator/(const Dimension& o) const {
  Dimension d;
  for (std::size_t i = 0; i < exponent.size(); ++i) d.exponent[i] = exponent[i] - o.exponent[i];
  return d;
}

Dimension Dimension::pow(int p) const {
  Dimension d;
  for (std::size_t i = 0; i < exponent.size(); ++i) d.exponent[i] = exponent[i] * p;
  return d;
}

std::string Dimension::si_unit() const {
  static const char* names[] = {"m", "kg", "s", "A", "K", "rad"};
  std::string s;
  for (std::size_t i = 0; i < exponent.size(); ++i) {
    if (exponent[i] == 0) continue;
    if (!s.empty()) s += ' ';
    s += names[i];
    if (exponent[i] != 1) s += "^" + std::to_string(exponent[i]);
  }
  return s.empty() ? "-" : s;
}

std::string Dimension::describe() const {
  static const std::vector<std::pair<Dimension, const char*>> names = {
      {none(), "dimensionless"},
      {length(), "length (m)"},
      {area(), "area (m^2)"},
      {volume(), "volume (m^3)"},
      {mass(), "mass (kg)"},
      {time(), "time (s)"},
      {frequency(), "frequency (Hz)"},
      {pressure(), "pressure (Pa)"},
      {voltage(), "voltage (V)"},
      {angle(), "angle (deg or rad)"},
      {density(), "density (kg/m^3)"},
      {viscosity(), "dynamic viscosity (Pa s)"},
      {stiffness(), "stiffness (N/m)"},
      {mass_flow(), "mass flow (kg/s or sccm)"},
      {leak_coefficient(), "leak coefficient (kg/(s Pa) or sccm/kPa)"},
      {piezo_coefficient(), "piezoelectric coefficient (m/V)"},
      {permittivity(), "permittivity (F/m)"},
  };
  for (const auto& [d, name] : names)
    if (d == *this) return name;
  return si_unit();
}

Quantity parse_unit(std::string_view unit) {
  unit = trim(unit);
  if (unit.empty()) return {1.0, Dimension::none()};
  return UnitParser(unit).parse();
}

Quantity parse_quantity(std::string_view text) {
  const std::string_view t = trim(text);
  if (t.empty()) throw InputError("", "expected a number with a unit, got an empty value");
  // strtod needs a terminated buffer; it also accepts "1e-8", "-0.2", ".5".
  const std::string buffer(t);
  char* end = nullptr;
  const double number = std::strtod(buffer.c_str(), &end);
  if (end == buffer.c_str())
    throw InputError("", "expected a number with a unit (e.g. '0.21 mm'), got '" + buffer + "'");
  if (!std::isfinite(number)) throw InputError("", "value '" + buffer + "' is not finite");
  const Quantity unit = parse_unit(std::string_view(end));
  // Checked after the unit is applied: '1e300 km' overflows, '1e-300 nm' underflows.
  const double si = number * unit.value;
  if (!std::isfinite(si) || !std::isfinite(unit.value))
    throw InputError("", "value '" + buffer + "' overflows in SI units");
  if (number != 0.0 && (si == 0.0 || !std::isnormal(si)))
    throw InputError("", "value '" + buffer + "' underflows in SI units");
  return {si, unit.dimension};
}

double parse_quantity_as(std::string_view text, const Dimension& expected) {
  const Quantity q = parse_quantity(text);
  if (!(q.dimension == expected)) {
    const std::string given = std::string(trim(text));
    if (q.dimension == Dimension::none())
      throw InputError("", "'" + given + "' needs a unit of " + expected.describe());
    throw InputError("", "expected a " + expected.describe() + ", got '" + given + "', a " +
                             q.dimension.describe());
  }
  return q.value;
}

PlausibleMagnitude plausible_magnitude(const Dimension& d) {
  if (d == Dimension::length()) return {1e-9, 10.0};  // 1 nm .. 10 m
  if (d == Dimension::area()) return {1e-18, 100.0};
  if (d == Dimension::volume()) return {1e-24, 1.0};
  if (d == Dimension::mass()) return {1e-15, 1e3};
  if (d == Dimension::time()) return {1e-12, 1e4};
  if (d == Dimension::frequency()) return {1e-3, 1e9};
  if (d == Dimension::pressure()) return {1e-6, 1e13};  // pressures and moduli
  if (d == Dimension::voltage()) return {1e-6, 1e5};
  if (d == Dimension::density()) return {1e-6, 1e5};
  if (d == Dimension::viscosity()) return {1e-8, 1e3};
  if (d == Dimension::stiffness()) return {1e-6, 1e10};
  if (d == Dimension::mass_flow()) return {1e-15, 1.0};
  if (d == Dimension::leak_coefficient()) return {1e-20, 1e-3};
  if (d == Dimension::piezo_coefficient()) return {1e-15, 1e-6};
  if (d == Dimension::permittivity()) return {1e-13, 1e-5};
  if (d == Dimension::edge_rotational_stiffness()) return {1e-9, 1e9};
  if (d == Dimension::angle()) return {1e-9, 1e3};
  return {1e-300, 1e300};  // dimensionless factors: finite is enough
}

std::string named_si_unit(const Dimension& d) {
  for (const char* name : {"m", "m^2", "m^3", "kg", "s", "Hz", "Pa", "V", "rad", "kg/m^3", "Pa s",
                           "N/m", "kg/s", "kg/(s Pa)", "m/V", "F/m"}) {
    const Quantity q = parse_unit(name);
    if (q.dimension == d && q.value == 1.0) return name;
  }
  return d.si_unit();
}

}  // namespace microcomp::pipeline
