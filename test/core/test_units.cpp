// Unit parsing: every accepted spelling converts to SI; malformed values are rejected with a
// reason. Tolerance: exact up to one rounding (1e-15 relative).
#include <gtest/gtest.h>

#include "vehicle_track_dynamics/core/common/units.hpp"

namespace vtd {
namespace {

double parsed(const std::string& text, Dimension dimension) {
  const ParsedQuantity quantity = parseQuantity(text, dimension);
  EXPECT_TRUE(quantity.ok) << text << ": " << quantity.error;
  return quantity.value_in_si;
}

TEST(Units, ConvertsToSi) {
  EXPECT_DOUBLE_EQ(parsed("13700 kN/m", Dimension::kStiffness), 13.7e6);
  EXPECT_DOUBLE_EQ(parsed("13.7 kN s/m", Dimension::kDamping), 13.7e3);
  EXPECT_DOUBLE_EQ(parsed("13.7  kN   s/m", Dimension::kDamping), 13.7e3);
  EXPECT_DOUBLE_EQ(parsed("2.059e11 N/m^2", Dimension::kPressure), 2.059e11);
  EXPECT_DOUBLE_EQ(parsed("200 km/h", Dimension::kVelocity), 200.0 / 3.6);
  EXPECT_DOUBLE_EQ(parsed("0.01 ms", Dimension::kTime), 1e-5);
  EXPECT_DOUBLE_EQ(parsed("860 mm", Dimension::kLength), 0.86);
  EXPECT_DOUBLE_EQ(parsed("93312 kg m^2", Dimension::kInertia), 93312.0);
  EXPECT_DOUBLE_EQ(parsed("0.025 1", Dimension::kDimensionless), 0.025);
  EXPECT_DOUBLE_EQ(parsed("100", Dimension::kCount), 100.0);
}

TEST(Units, RejectsMalformedValues) {
  EXPECT_EQ(parseQuantity("28800", Dimension::kMass).error,
            "'28800' has no unit; write it as '<number> kg'");
  EXPECT_EQ(parseQuantity("28800 kN/m", Dimension::kMass).error,
            "unit 'kN/m' is not a unit of this quantity; accepted: 'kg' 't'");
  EXPECT_EQ(parseQuantity("heavy kg", Dimension::kMass).error,
            "'heavy kg' does not start with a number");
  EXPECT_EQ(parseQuantity("12.5", Dimension::kCount).error, "'12.5' is not an integer count");
  EXPECT_EQ(parseQuantity("", Dimension::kLength).error, "empty value");
  EXPECT_FALSE(parseQuantity("nan m", Dimension::kLength).ok);
  EXPECT_FALSE(parseQuantity("inf m", Dimension::kLength).ok);
}

TEST(Units, FactorsOfUnitSymbolsAndBareNumbers) {
  EXPECT_EQ(unitFactor("mm", Dimension::kLength), 1e-3);
  EXPECT_EQ(unitFactor("km", Dimension::kLength), 1e3);
  EXPECT_EQ(unitFactor("m", Dimension::kLength), 1.0);
  EXPECT_FALSE(unitFactor("cm", Dimension::kLength).has_value());
  EXPECT_FALSE(unitFactor("kg", Dimension::kLength).has_value());
  EXPECT_TRUE(parseNumber(" -0.5e-3 ").ok);
  EXPECT_FALSE(parseNumber("1e309").ok);
  EXPECT_FALSE(parseNumber("1e-400").ok);  // underflows: ERANGE
  EXPECT_FALSE(parseNumber("1 2").ok);
  // A NUL byte does not end the text: "1\0x" is not the number 1.
  EXPECT_FALSE(parseNumber(std::string("1\0x", 3)).ok);
  EXPECT_FALSE(parseNumber(std::string("1\0", 2)).ok);
}

}  // namespace
}  // namespace vtd
