#pragma once
#include <array>
#include <optional>
#include <string>

namespace common {

// Physical dimension as exponents of mass, length, time and plane angle. Angle is kept
// as its own dimension so that "45" where an angle is expected is caught as unit-less.
struct Dim {
  int mass = 0, length = 0, time = 0, angle = 0;
  bool operator==(const Dim& o) const {
    return mass == o.mass && length == o.length && time == o.time && angle == o.angle;
  }
  bool operator!=(const Dim& o) const { return !(*this == o); }
};

namespace dim {
inline constexpr Dim kNone{0, 0, 0, 0};
inline constexpr Dim kLength{0, 1, 0, 0};
inline constexpr Dim kArea{0, 2, 0, 0};  // also permeability
inline constexpr Dim kPermeability{0, 2, 0, 0};
inline constexpr Dim kVolume{0, 3, 0, 0};
inline constexpr Dim kTime{0, 0, 1, 0};
inline constexpr Dim kPressure{1, -1, -2, 0};  // also stress, modulus
inline constexpr Dim kCompressibility{-1, 1, 2, 0};
inline constexpr Dim kViscosity{1, -1, -1, 0};
inline constexpr Dim kRate{0, 3, -1, 0};         // volume rate
inline constexpr Dim kDiffusivity{0, 2, -1, 0};  // also rate per unit height
inline constexpr Dim kDensity{1, -3, 0, 0};
inline constexpr Dim kAngle{0, 0, 0, 1};
}  // namespace dim

// Human name of a dimension for messages: "a pressure", "a length", or the exponents.
std::string describe(const Dim& d);

// Result of parsing "48 MPa": value in SI (radians for angles) and its dimension.
struct Quantity {
  double si = 0.0;
  Dim dim;
};

// Parses "<number> [unit expression]". Unit expressions combine known units with
// '*', '.', ' ', '/' and integer powers '^n' ("m^2/s", "bbl/min", "1/psi", "Pa s").
// Returns std::nullopt and sets *error to a one-line reason on failure.
std::optional<Quantity> parse_quantity(const std::string& text, std::string* error);

// Parses a quantity and checks its dimension. A bare number is accepted only when
// `expected` is dimensionless. Returns nullopt and sets *error ("expected a pressure,
// e.g. '48 MPa'") on failure.
std::optional<double> parse_quantity_as(const std::string& text, const Dim& expected,
                                        std::string* error);

// SI unit of a dimension as an expression parse_quantity accepts ("Pa", "m^2/s",
// "kg*m^-1*s^-3"); "" for dimensionless.
std::string si_unit(const Dim& d);
// A typical value for messages ("48 MPa" for a pressure).
std::string dimension_example(const Dim& d);

// SI value of one unit symbol ("psi", "ft", "mD", ...), nullopt when unknown. For tests.
std::optional<Quantity> unit_value(const std::string& symbol);

}  // namespace common
