// Quantity parser: "<number> <unit expression>" -> SI value and dimension.
//
// A unit expression is a left-to-right product/quotient of symbols with
// optional integer powers ("kg*m^2", "kN/mm", "N*s/m", "m/s^2"). The number
// is multiplied (or divided) by each symbol's scale in the order written, so
// "42.35 kgf/mm" is exactly 42.35 * 9.80665 * 1000 and "1435 mm" is exactly
// 1435 / 1000. Numbers are read with std::from_chars (locale independent).
#include "derail/units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <system_error>
#include <utility>
#include <vector>

namespace derail {
namespace {

constexpr double kStandardGravity = 9.80665;  // [m/s^2], also 1 kgf = 9.80665 N

// One unit symbol: SI value = value * mul / div (mul or div of 1 is skipped,
// so decimal sub-multiples divide exactly: 1435 mm = 1435 / 1000 m).
struct UnitSymbol {
  std::string_view name;
  double mul;
  double div;
  Dimension dimension;
};

constexpr Dimension kPower{1, 2, -3, 0};

// The accepted symbols. Case-sensitive; "g" is the gram (see
// parse_quantity_as for standard gravity).
constexpr std::array<UnitSymbol, 28> kSymbols{{
    {"m", 1, 1, dim::length},
    {"mm", 1, 1000, dim::length},
    {"cm", 1, 100, dim::length},
    {"km", 1000, 1, dim::length},
    {"kg", 1, 1, dim::mass},
    {"g", 1, 1000, dim::mass},
    {"t", 1000, 1, dim::mass},
    {"s", 1, 1, dim::time},
    {"ms", 1, 1000, dim::time},
    {"min", 60, 1, dim::time},
    {"h", 3600, 1, dim::time},
    {"N", 1, 1, dim::force},
    {"kN", 1000, 1, dim::force},
    {"MN", 1e6, 1, dim::force},
    {"kgf", kStandardGravity, 1, dim::force},
    {"Pa", 1, 1, dim::pressure},
    {"kPa", 1e3, 1, dim::pressure},
    {"MPa", 1e6, 1, dim::pressure},
    {"GPa", 1e9, 1, dim::pressure},
    {"Hz", 1, 1, dim::frequency},
    {"kHz", 1e3, 1, dim::frequency},
    {"rad", 1, 1, dim::angle},
    {"mrad", 1, 1000, dim::angle},
    {"deg", std::numbers::pi, 180, dim::angle},
    {"J", 1, 1, dim::torque},
    {"kJ", 1e3, 1, dim::torque},
    {"W", 1, 1, kPower},
    {"kW", 1e3, 1, kPower},
}};

// Names of dimensions that have a conventional SI unit and a noun.
struct NamedDimension {
  Dimension dimension;
  std::string_view si_unit;
  std::string_view noun;
};

constexpr std::array<NamedDimension, 22> kNamedDimensions{{
    {dim::none, "", "a plain number"},
    {dim::mass, "kg", "a mass"},
    {dim::length, "m", "a length"},
    {dim::time, "s", "a time"},
    {dim::angle, "rad", "an angle"},
    {dim::velocity, "m/s", "a velocity"},
    {dim::acceleration, "m/s^2", "an acceleration"},
    {dim::frequency, "Hz", "a frequency"},
    {dim::force, "N", "a force"},
    {dim::stiffness, "N/m", "a stiffness"},
    {dim::damping, "N*s/m", "a damping coefficient"},
    {dim::inertia, "kg*m^2", "a moment of inertia"},
    {dim::pressure, "Pa", "a pressure"},
    {dim::torque, "N*m", "a torque or energy"},
    {dim::rotational_damping, "N*m*s/rad", "a rotational damping coefficient"},
    {dim::rotational_stiffness, "N*m/rad", "a rotational stiffness"},
    {dim::hc_damping, "s/m", "an inverse velocity"},
    {dim::impulse, "N*s", "an impulse"},
    {kPower, "W", "a power"},
    {Dimension{0, 0, -1, 1}, "rad/s", "an angular velocity"},
    {Dimension{0, 2, 0, 0}, "m^2", "an area"},
    {dim::density, "kg/m^3", "a density"},
}};

const NamedDimension* find_named(const Dimension& d) {
  for (const auto& n : kNamedDimensions) {
    if (n.dimension == d) return &n;
  }
  return nullptr;
}

const UnitSymbol* find_symbol(std::string_view name) {
  for (const auto& s : kSymbols) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string known_symbols() {
  std::string out;
  for (const auto& s : kSymbols) {
    if (!out.empty()) out += ' ';
    out += s.name;
  }
  return out;
}

// Concatenation by appending (GCC 12's -Wrestrict misfires on
// "literal" + std::string at -O3).
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  (out.append(std::string_view(parts)), ...);
  return out;
}

bool is_space(char c) { return c == ' ' || c == '\t'; }
bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

Dimension scaled_add(Dimension a, const Dimension& b, int power) {
  a.mass += b.mass * power;
  a.length += b.length * power;
  a.time += b.time * power;
  a.angle += b.angle * power;
  return a;
}

// A unit expression, parsed: the factors in order, each with its signed power.
struct UnitFactor {
  const UnitSymbol* symbol;
  int power;  // negative after '/'
};
struct UnitExpression {
  std::vector<UnitFactor> factors;
  Dimension dimension;
};

// "what is wrong (what was expected)" for a malformed unit expression.
std::string bad_unit(std::string_view unit, std::string_view what) {
  return cat("bad unit '", unit, "': ", what,
             " (expected symbols joined by * and /, with optional integer powers, e.g. kN/mm, "
             "N*s/m, kg*m^2)");
}

std::optional<UnitExpression> parse_unit(std::string_view unit, std::string* error) {
  UnitExpression out;
  std::size_t i = 0;
  const std::size_t n = unit.size();
  bool after_divide = false;  // a '/' was seen: only '/' may follow
  int sign = 1;
  bool first = true;
  auto skip_spaces = [&] {
    while (i < n && is_space(unit[i])) ++i;
  };
  while (true) {
    skip_spaces();
    // A factor: a symbol with an optional power, or a leading "1" as in "1/s".
    bool leading_one = false;
    if (first && i < n && unit[i] == '1') {
      std::size_t j = i + 1;
      while (j < n && is_space(unit[j])) ++j;
      if (j < n && unit[j] == '/') {
        leading_one = true;
        i = j;
      }
    }
    if (!leading_one) {
      const std::size_t start = i;
      while (i < n && is_letter(unit[i])) ++i;
      if (i == start) {
        if (error) {
          *error = bad_unit(unit, i < n ? cat("expected a unit symbol at '", unit.substr(i), "'")
                                        : std::string("expected a unit symbol at the end"));
        }
        return std::nullopt;
      }
      const std::string_view name = unit.substr(start, i - start);
      const UnitSymbol* symbol = find_symbol(name);
      if (symbol == nullptr) {
        if (error) {
          *error = cat("unknown unit symbol '", name, "'",
                       name == unit ? std::string() : cat(" in '", unit, "'"),
                       " (known symbols: ", known_symbols(), ")");
        }
        return std::nullopt;
      }
      int power = 1;
      skip_spaces();
      if (i < n && unit[i] == '^') {
        ++i;
        skip_spaces();
        int exponent_sign = 1;
        if (i < n && (unit[i] == '-' || unit[i] == '+')) {
          exponent_sign = unit[i] == '-' ? -1 : 1;
          ++i;
        }
        const std::size_t digits = i;
        while (i < n && is_digit(unit[i])) ++i;
        int value = 0;
        const auto r = std::from_chars(unit.data() + digits, unit.data() + i, value);
        if (i == digits || r.ec != std::errc() || value == 0 || value > 9) {
          if (error) *error = bad_unit(unit, "the power after '^' must be a non-zero integer from -9 to 9");
          return std::nullopt;
        }
        power = exponent_sign * value;
      }
      out.factors.push_back({symbol, sign * power});
      out.dimension = scaled_add(out.dimension, symbol->dimension, sign * power);
    }
    first = false;
    // An operator, or the end.
    skip_spaces();
    if (i == n) break;
    const char op = unit[i];
    if (op == '*') {
      if (after_divide) {
        if (error) {
          *error = bad_unit(unit,
                            "'*' after '/' is ambiguous (write a*c/b or a/b/c)");
        }
        return std::nullopt;
      }
      sign = 1;
    } else if (op == '/') {
      after_divide = true;
      sign = -1;
    } else {
      if (error) {
        *error = bad_unit(unit, cat("expected '*' or '/' before '", unit.substr(i), "'"));
      }
      return std::nullopt;
    }
    ++i;
  }
  return out;
}

// Applies the factors to the number in the order written.
double apply(double value, const UnitExpression& e) {
  for (const auto& f : e.factors) {
    const int count = f.power < 0 ? -f.power : f.power;
    for (int k = 0; k < count; ++k) {
      const double mul = f.power > 0 ? f.symbol->mul : f.symbol->div;
      const double div = f.power > 0 ? f.symbol->div : f.symbol->mul;
      if (mul != 1) value *= mul;
      if (div != 1) value /= div;
    }
  }
  return value;
}

// Splits "<number> <rest>"; the number is read with std::from_chars.
struct NumberAndUnit {
  double number;
  std::string_view unit;  // trimmed, may be empty
};

std::optional<NumberAndUnit> split_number(std::string_view text, std::string* error,
                                          std::string_view expectation) {
  const std::string_view t = trim(text);
  if (t.empty()) {
    if (error) *error = cat("empty value (expected ", expectation, ")");
    return std::nullopt;
  }
  const char* begin = t.data();
  const char* end = t.data() + t.size();
  const char* p = begin;
  if (*p == '+') ++p;  // from_chars does not take a leading '+'
  double number = 0;
  const auto r = std::from_chars(p, end, number, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    if (error) {
      *error = cat("the number in '", t, "' is outside the range of a double (expected ",
                   expectation, ")");
    }
    return std::nullopt;
  }
  if (r.ec != std::errc() || (p != begin && (*p == '-' || *p == '+'))) {
    if (error) {
      *error = cat("'", t, "' does not start with a number (expected ", expectation, ")");
    }
    return std::nullopt;
  }
  if (r.ptr != end && *r.ptr == ',' && r.ptr + 1 != end && is_digit(r.ptr[1])) {
    if (error) {
      *error = cat("'", t, "' has a decimal comma (expected a decimal point, e.g. 0.3)");
    }
    return std::nullopt;
  }
  if (!std::isfinite(number)) {
    if (error) {
      *error = cat("'", t, "' is not a finite number (expected ", expectation, ")");
    }
    return std::nullopt;
  }
  return NumberAndUnit{number, trim(std::string_view(r.ptr, static_cast<std::size_t>(end - r.ptr)))};
}

}  // namespace

std::string dimension_name(const Dimension& d) {
  if (d == dim::none) return "1";
  return si_unit(d);
}

std::string si_unit(const Dimension& d) {
  if (const NamedDimension* n = find_named(d)) return std::string(n->si_unit);
  // Generic: base units, positive powers first, then one '/' per negative one.
  const std::array<std::pair<std::string_view, int>, 4> parts{
      {{"kg", d.mass}, {"m", d.length}, {"s", d.time}, {"rad", d.angle}}};
  auto power = [](std::string_view symbol, int p) {
    std::string s(symbol);
    if (p != 1) {
      s += '^';
      s += std::to_string(p);
    }
    return s;
  };
  std::string out;
  for (const auto& [symbol, p] : parts) {
    if (p <= 0) continue;
    if (!out.empty()) out += '*';
    out += power(symbol, p);
  }
  if (out.empty()) out += '1';
  for (const auto& [symbol, p] : parts) {
    if (p >= 0) continue;
    out += '/';
    out += power(symbol, -p);
  }
  return out;
}

std::string dimension_noun(const Dimension& d) {
  if (const NamedDimension* n = find_named(d)) return std::string(n->noun);
  return cat("a quantity in ", si_unit(d));
}

std::string dimension_expectation(const Dimension& d) {
  if (d == dim::none) return "a plain number";
  return cat(dimension_noun(d), " [", si_unit(d), "]");
}

std::string known_unit_symbols() { return known_symbols(); }

std::optional<Quantity> parse_quantity(std::string_view text, std::string* error) {
  const auto split = split_number(text, error, "a number followed by a unit, e.g. 1435 mm");
  if (!split) return std::nullopt;
  if (split->unit.empty()) return Quantity{split->number, dim::none};
  const auto unit = parse_unit(split->unit, error);
  if (!unit) return std::nullopt;
  const double value = apply(split->number, *unit);
  if (!std::isfinite(value)) {
    if (error) {
      *error = cat("'", trim(text), "' overflows when converted to SI units (expected a finite value)");
    }
    return std::nullopt;
  }
  return Quantity{value, unit->dimension};
}

std::optional<double> parse_quantity_as(std::string_view text, const Dimension& expected,
                                        std::string* error) {
  const std::string expectation = dimension_expectation(expected);
  const auto split = split_number(text, error, expectation);
  if (!split) return std::nullopt;
  if (split->unit.empty()) {
    if (expected == dim::none) return split->number;
    if (error) *error = cat("a bare number needs a unit (expected ", expectation, ")");
    return std::nullopt;
  }
  // "g" alone, where an acceleration is expected, is standard gravity.
  if (expected == dim::acceleration && split->unit == "g") {
    const double value = split->number * kStandardGravity;
    if (!std::isfinite(value)) {
      if (error) {
        *error = cat("'", trim(text), "' overflows when converted to SI units (expected a finite value)");
      }
      return std::nullopt;
    }
    return value;
  }
  const auto unit = parse_unit(split->unit, error);
  if (!unit) return std::nullopt;
  if (!(unit->dimension == expected)) {
    if (error) {
      *error = cat("unit '", split->unit, "' is ", dimension_noun(unit->dimension), " (expected ",
                   expectation, ")");
    }
    return std::nullopt;
  }
  const double value = apply(split->number, *unit);
  if (!std::isfinite(value)) {
    if (error) {
      *error = cat("'", trim(text), "' overflows when converted to SI units (expected a finite value)");
    }
    return std::nullopt;
  }
  return value;
}

}  // namespace derail
