// Parsing of "value unit" strings from configuration files into SI values.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace vtd {

/// Physical dimension of a parameter; decides which unit strings are accepted.
enum class Dimension {
  kCount,          ///< pure integer count, written without unit
  kDimensionless,  ///< ratio, written with unit "1"
  kLength,         ///< m
  kMass,           ///< kg
  kMassPerLength,  ///< kg/m
  kDensity,        ///< kg/m^3
  kInertia,        ///< kg m^2
  kStiffness,      ///< N/m
  kDamping,        ///< N s/m
  kPressure,       ///< Pa = N/m^2
  kAreaMoment,     ///< m^4
  kVelocity,       ///< m/s
  kAcceleration,   ///< m/s^2
  kTime,           ///< s
  kAngle,          ///< rad
};

/// SI unit symbol of a dimension, as used in error messages and docs ("N/m").
std::string siUnit(Dimension dimension);

/// Unit strings accepted for a dimension, for error messages.
std::vector<std::string> acceptedUnits(Dimension dimension);

/// Factor from `symbol` to the SI unit of `dimension` ("mm" of a length: 1e-3); nothing when
/// `symbol` is not one of acceptedUnits(dimension).
std::optional<double> unitFactor(const std::string& symbol, Dimension dimension);

/// Result of parsing a "value unit" string.
struct ParsedQuantity {
  bool ok = false;
  double value_in_si = 0.0;  ///< value converted to SI
  std::string error;         ///< reason when !ok
};

/// Parses text such as "13700 kN/m" or "2.059e11 N/m^2" into SI. A count is a bare integer.
ParsedQuantity parseQuantity(const std::string& text, Dimension dimension);

/// Parses a bare finite number with nothing after it ("200", "1.0e-5"); text that strtod
/// reports out of range (ERANGE: overflow, or an inexact underflow) is rejected.
ParsedQuantity parseNumber(const std::string& text);

}  // namespace vtd
