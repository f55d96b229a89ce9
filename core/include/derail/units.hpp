// Quantities with units, as engineers write them: "52 km/h", "1435 mm",
// "42.35 kgf/mm", "5.0 t", "4166 kg*m^2". One parser, one place.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace derail {

// Exponents of the base dimensions; angle is kept as its own dimension so
// that "30 deg" is not accepted where a plain number is meant.
struct Dimension {
  int mass = 0;
  int length = 0;
  int time = 0;
  int angle = 0;
  friend bool operator==(const Dimension&, const Dimension&) = default;
};

namespace dim {
inline constexpr Dimension none{};
inline constexpr Dimension mass{1, 0, 0, 0};
inline constexpr Dimension length{0, 1, 0, 0};
inline constexpr Dimension time{0, 0, 1, 0};
inline constexpr Dimension angle{0, 0, 0, 1};
inline constexpr Dimension velocity{0, 1, -1, 0};
inline constexpr Dimension acceleration{0, 1, -2, 0};
inline constexpr Dimension frequency{0, 0, -1, 0};
inline constexpr Dimension force{1, 1, -2, 0};
inline constexpr Dimension stiffness{1, 0, -2, 0};        // N/m
inline constexpr Dimension damping{1, 0, -1, 0};          // N*s/m
inline constexpr Dimension inertia{1, 2, 0, 0};           // kg*m^2
inline constexpr Dimension pressure{1, -1, -2, 0};        // Pa
inline constexpr Dimension torque{1, 2, -2, 0};           // N*m
inline constexpr Dimension rotational_damping{1, 2, -1, -1};  // N*m*s/rad
inline constexpr Dimension rotational_stiffness{1, 2, -2, -1};  // N*m/rad
inline constexpr Dimension hc_damping{0, -1, 1, 0};       // s/m (Hunt-Crossley alpha)
inline constexpr Dimension impulse{1, 1, -1, 0};          // N*s
inline constexpr Dimension density{1, -3, 0, 0};          // kg/m^3
}  // namespace dim

// "kg*m^2", "N/m", "1" for dimensionless.
std::string dimension_name(const Dimension& d);
// The SI unit written in a resolved scenario for this dimension ("m/s", "N/m").
std::string si_unit(const Dimension& d);

// For error messages: "a length", "a stiffness", "a plain number"; other
// dimensions as "a quantity in kg*m^3".
std::string dimension_noun(const Dimension& d);
// For error messages: "a length [m]", "a velocity [m/s]", "a plain number".
std::string dimension_expectation(const Dimension& d);
// The accepted unit symbols, space separated ("m mm cm km kg g t ...").
std::string known_unit_symbols();

struct Quantity {
  double value = 0;  // in SI units
  Dimension dimension;
};

// Parses "<number> <unit expression>". The unit expression is a product or
// quotient of known symbols with optional integer powers: "kN/mm",
// "kg*m^2", "N*s/m", "m/s^2". Returns nullopt and sets *error on failure.
// Operators bind left to right ("a/b/c" = a/(b*c)); '*' after '/' is
// rejected as ambiguous. The number is multiplied or divided by each
// symbol's scale in the order written ("42.35 kgf/mm" = 42.35*9.80665*1000,
// "1435 mm" = 1435/1000). A bare number is dimensionless. NaN, infinities
// and results that overflow are errors. *error, when set, reads
// "what is wrong (what was expected)".
std::optional<Quantity> parse_quantity(std::string_view text, std::string* error);

// Parses text as a quantity of the expected dimension. A bare number is
// accepted only for dimensionless quantities. "g" means standard gravity
// where an acceleration is expected.
std::optional<double> parse_quantity_as(std::string_view text, const Dimension& expected,
                                        std::string* error);

}  // namespace derail
