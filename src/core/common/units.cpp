#include "vehicle_track_dynamics/core/common/units.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "vehicle_track_dynamics/core/common/text.hpp"

namespace vtd {
namespace {

struct UnitFactor {
  const char* symbol;
  double to_si;
};

// Accepted spellings per dimension with their factor to SI. The first entry is the SI unit.
const std::map<Dimension, std::vector<UnitFactor>>& unitTable() {
  static const std::map<Dimension, std::vector<UnitFactor>> table = {
      {Dimension::kCount, {{"", 1.0}}},
      {Dimension::kDimensionless, {{"1", 1.0}}},
      {Dimension::kLength, {{"m", 1.0}, {"mm", 1e-3}, {"km", 1e3}}},
      {Dimension::kMass, {{"kg", 1.0}, {"t", 1e3}}},
      {Dimension::kMassPerLength, {{"kg/m", 1.0}}},
      {Dimension::kDensity, {{"kg/m^3", 1.0}}},
      {Dimension::kInertia, {{"kg m^2", 1.0}, {"kg*m^2", 1.0}}},
      {Dimension::kStiffness, {{"N/m", 1.0}, {"kN/m", 1e3}, {"MN/m", 1e6}}},
      {Dimension::kDamping, {{"N s/m", 1.0}, {"kN s/m", 1e3}, {"N*s/m", 1.0}, {"kN*s/m", 1e3}}},
      {Dimension::kPressure, {{"N/m^2", 1.0}, {"Pa", 1.0}, {"GPa", 1e9}}},
      {Dimension::kAreaMoment, {{"m^4", 1.0}}},
      {Dimension::kVelocity, {{"m/s", 1.0}, {"km/h", 1.0 / 3.6}}},
      {Dimension::kAcceleration, {{"m/s^2", 1.0}}},
      {Dimension::kTime, {{"s", 1.0}, {"ms", 1e-3}}},
      {Dimension::kAngle, {{"rad", 1.0}}},
  };
  return table;
}

// Collapses internal runs of blanks so that "kN  s/m" matches "kN s/m".
std::string normaliseBlanks(const std::string& text) {
  std::string out;
  bool previous_blank = false;
  for (char c : text) {
    const bool blank = (c == ' ' || c == '\t');
    if (blank && previous_blank) continue;
    out.push_back(blank ? ' ' : c);
    previous_blank = blank;
  }
  return out;
}

}  // namespace

std::string siUnit(Dimension dimension) { return unitTable().at(dimension).front().symbol; }

std::vector<std::string> acceptedUnits(Dimension dimension) {
  std::vector<std::string> units;
  for (const auto& unit : unitTable().at(dimension)) units.emplace_back(unit.symbol);
  return units;
}

std::optional<double> unitFactor(const std::string& symbol, Dimension dimension) {
  for (const auto& unit : unitTable().at(dimension)) {
    if (symbol == unit.symbol) return unit.to_si;
  }
  return std::nullopt;
}

ParsedQuantity parseQuantity(const std::string& raw_text, Dimension dimension) {
  ParsedQuantity result;
  const std::string text = trim(raw_text, " \t");
  if (text.empty()) {
    result.error = "empty value";
    return result;
  }
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double number = std::strtod(begin, &end);
  if (end == begin || errno == ERANGE) {
    result.error = "'" + text + "' does not start with a number";
    return result;
  }
  if (!std::isfinite(number)) {
    result.error = "'" + text + "' is not a finite number";
    return result;
  }
  const std::string unit = normaliseBlanks(trim(std::string(end), " \t"));

  if (dimension == Dimension::kCount) {
    if (!unit.empty() || number != std::floor(number)) {
      result.error = "'" + text + "' is not an integer count";
      return result;
    }
    result.ok = true;
    result.value_in_si = number;
    return result;
  }
  if (unit.empty()) {
    result.error = "'" + text + "' has no unit; write it as '<number> " + siUnit(dimension) + "'";
    return result;
  }
  for (const auto& candidate : unitTable().at(dimension)) {
    if (unit == candidate.symbol) {
      result.ok = true;
      result.value_in_si = number * candidate.to_si;
      return result;
    }
  }
  std::ostringstream message;
  message << "unit '" << unit << "' is not a unit of this quantity; accepted:";
  for (const auto& accepted : acceptedUnits(dimension)) message << " '" << accepted << "'";
  result.error = message.str();
  return result;
}

ParsedQuantity parseNumber(const std::string& raw_text) {
  ParsedQuantity result;
  const std::string text = trim(raw_text, " \t");
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double number = std::strtod(begin, &end);
  // The end is compared with the text's size: a NUL byte inside the text must not end it.
  if (text.empty() || end != begin + text.size() || errno == ERANGE || !std::isfinite(number)) {
    result.error = "'" + text + "' is not a finite number";
    return result;
  }
  result.ok = true;
  result.value_in_si = number;
  return result;
}

}  // namespace vtd
