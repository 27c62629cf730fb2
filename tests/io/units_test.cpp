// Units of scene quantities: every unit of every dimension, and every way to get one wrong.
#include "sim/io/units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace magbeads::sim {
namespace {

struct Case {
  const char* text;
  Dim dim;
  double si;
};

// Every accepted unit, with the SI value it must give.  Decimal prefixes are exact:
// "300 G" is the double nearest 0.03, the same as the literal 0.03.
const Case kCases[] = {
    {"1.5", Dim::length, 1.5},
    {"2 m", Dim::length, 2.0},
    {"1.8 mm", Dim::length, 1.8e-3},
    {"1.8mm", Dim::length, 1.8e-3},
    {"85 um", Dim::length, 85e-6},
    {"85 \u00b5m", Dim::length, 85e-6},
    {"85 \u03bcm", Dim::length, 85e-6},
    {"500 nm", Dim::length, 500e-9},
    {"6 cm", Dim::length, 6e-2},
    {"60 mm", Dim::length, 60.0e-3},
    {"1e3 um", Dim::length, 1e-3},
    {"  +2.5e1 mm  ", Dim::length, 25e-3},
    {"-3 mm", Dim::length, -3e-3},
    {"20", Dim::time, 20.0},
    {"20 s", Dim::time, 20.0},
    {"10 ms", Dim::time, 10e-3},
    {"10 us", Dim::time, 10e-6},
    {"10 \u00b5s", Dim::time, 10e-6},
    {"2 min", Dim::time, 120.0},
    {"300 Hz", Dim::frequency, 300.0},
    {"0.3 kHz", Dim::frequency, 300.0},
    {"0.03 T", Dim::field, 0.03},
    {"30 mT", Dim::field, 0.03},
    {"300 G", Dim::field, 0.03},
    {"0.3 kG", Dim::field, 0.03},
    {"1 G", Dim::field, 1e-4},
    {"0.003 T/s", Dim::field_rate, 0.003},
    {"3 mT/s", Dim::field_rate, 0.003},
    {"30 G/s", Dim::field_rate, 0.003},
    {"200 N/m", Dim::stiffness, 200.0},
    {"1e6 N s/m", Dim::viscous, 1e6},
    {"1e6 N  s/m", Dim::viscous, 1e6},
    {"1e6 N*s/m", Dim::viscous, 1e6},
    {"1e6 Ns/m", Dim::viscous, 1e6},
    {"1e6 kg/s", Dim::viscous, 1e6},
    {"7800 kg/m^3", Dim::density, 7800.0},
    {"7.8 g/cm^3", Dim::density, 7800.0},
    {"0.1 m/s", Dim::speed, 0.1},
    {"100 mm/s", Dim::speed, 0.1},
    {"9.81 m/s^2", Dim::accel, 9.81},
    {"0.044 rad", Dim::angle, 0.044},
    {"44 mrad", Dim::angle, 0.044},
    {"180 deg", Dim::angle, 3.14159265358979323846},
    {"0.044", Dim::angle, 0.044},
    {"4 mg", Dim::mass, 4e-6},
    {"4 g", Dim::mass, 4e-3},
    {"1 kg", Dim::mass, 1.0},
    {"0.5", Dim::none, 0.5},
    {"2291", Dim::none, 2291.0},
};

TEST(Units, EveryUnitGivesItsSiValue) {
  for (const auto& c : kCases) {
    SCOPED_TRACE(c.text);
    const double v = parse_quantity(c.text, c.dim);
    if (std::string(c.text).find("deg") != std::string::npos || std::string(c.text).find("min") != std::string::npos)
      EXPECT_DOUBLE_EQ(v, c.si);
    else
      EXPECT_EQ(v, c.si);  // decimal units are exact
  }
}

TEST(Units, DecimalPrefixesAreExact) {
  EXPECT_EQ(parse_quantity("300 G", Dim::field), 0.03);
  EXPECT_EQ(parse_quantity("1.8 mm", Dim::length), 1.8e-3);
  EXPECT_EQ(parse_quantity("85 um", Dim::length), 85e-6);
  EXPECT_EQ(parse_quantity("1.5e-2 mm", Dim::length), 1.5e-5);
  EXPECT_EQ(parse_quantity("-300 G", Dim::field), -0.03);
  // A zero with an extreme exponent: shifting the exponent by the prefix must not overflow.
  EXPECT_EQ(parse_quantity("0e-2147483647 mm", Dim::length), 0.0);
  EXPECT_EQ(parse_quantity("0e2147483647 mm", Dim::length), 0.0);
}

TEST(Units, WrongDimensionIsRejectedWithBothDimensions) {
  try {
    parse_quantity("30 G/s", Dim::length);
    FAIL() << "no UnitError";
  } catch (const UnitError& e) {
    EXPECT_STREQ(e.what(), "\"30 G/s\" has dimension field rate, expected length");
  }
  EXPECT_THROW(parse_quantity("1.8 G", Dim::length), UnitError);
  EXPECT_THROW(parse_quantity("1.8 mm", Dim::field), UnitError);
  EXPECT_THROW(parse_quantity("300 Hz", Dim::time), UnitError);
  EXPECT_THROW(parse_quantity("10 s", Dim::frequency), UnitError);
  EXPECT_THROW(parse_quantity("200 N/m", Dim::viscous), UnitError);
  EXPECT_THROW(parse_quantity("1 kg/s", Dim::stiffness), UnitError);
  EXPECT_THROW(parse_quantity("1 m/s", Dim::accel), UnitError);
  EXPECT_THROW(parse_quantity("1 deg", Dim::none), UnitError);
  EXPECT_THROW(parse_quantity("0.5 mm", Dim::none), UnitError);
  EXPECT_THROW(parse_quantity("4 g", Dim::density), UnitError);
}

TEST(Units, UnknownUnitIsNamed) {
  try {
    parse_quantity("3 furlong", Dim::length);
    FAIL() << "no UnitError";
  } catch (const UnitError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown unit \"furlong\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_quantity("3 MM", Dim::length), UnitError);  // units are case-sensitive
  EXPECT_THROW(parse_quantity("3 gauss", Dim::field), UnitError);
}

TEST(Units, NanAndInfAreRejected) {
  for (const char* t : {"nan", "NaN", ".nan", ".NaN", ".NAN", "inf", "-inf", ".inf", "-.inf", "+.Inf", "Infinity",
                        "nan mm", "1e400", "1e400 mm", "-1e999 G"}) {
    SCOPED_TRACE(t);
    EXPECT_THROW(parse_quantity(t, Dim::length), UnitError);
  }
  try {
    parse_quantity(".nan", Dim::length);
  } catch (const UnitError& e) {
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
  }
}

TEST(Units, NotANumberIsRejected) {
  for (const char* t : {"", "   ", "mm", "tall", "1.2.3 mm", "--1", "+-1", "0x10", "1,5 mm"}) {
    SCOPED_TRACE(t);
    EXPECT_THROW(parse_quantity(t, Dim::length), UnitError);
  }
}

TEST(Units, DimensionNames) {
  EXPECT_EQ(dim_name(Dim::none), "dimensionless");
  EXPECT_EQ(dim_name(Dim::length), "length");
  EXPECT_EQ(dim_name(Dim::time), "time");
  EXPECT_EQ(dim_name(Dim::frequency), "frequency");
  EXPECT_EQ(dim_name(Dim::field), "field");
  EXPECT_EQ(dim_name(Dim::field_rate), "field rate");
  EXPECT_EQ(dim_name(Dim::stiffness), "stiffness");
  EXPECT_EQ(dim_name(Dim::viscous), "viscous damping");
  EXPECT_EQ(dim_name(Dim::density), "density");
  EXPECT_EQ(dim_name(Dim::speed), "speed");
  EXPECT_EQ(dim_name(Dim::accel), "acceleration");
  EXPECT_EQ(dim_name(Dim::angle), "angle");
  EXPECT_EQ(dim_name(Dim::mass), "mass");
  EXPECT_EQ(si_unit(Dim::field_rate), "T/s");
}

TEST(Units, EveryExampleParsesInItsOwnDimension) {
  for (Dim d : {Dim::none, Dim::length, Dim::time, Dim::frequency, Dim::field, Dim::field_rate, Dim::stiffness,
                Dim::viscous, Dim::density, Dim::speed, Dim::accel, Dim::angle, Dim::mass}) {
    SCOPED_TRACE(dim_name(d));
    EXPECT_NO_THROW(parse_quantity(dim_example(d), d));
    EXPECT_NO_THROW(parse_quantity("1 " + si_unit(d), d));
  }
}

TEST(Units, AnyDimension) {
  const Quantity q = parse_quantity_any("2 mm");
  EXPECT_TRUE(q.has_unit);
  EXPECT_EQ(q.dim, Dim::length);
  EXPECT_EQ(q.value, 2e-3);
  const Quantity plain = parse_quantity_any("7");
  EXPECT_FALSE(plain.has_unit);
  EXPECT_EQ(plain.value, 7.0);
  EXPECT_THROW(parse_quantity_any("7 parsec"), UnitError);
  EXPECT_THROW(parse_quantity_any(".inf"), UnitError);
}

}  // namespace
}  // namespace magbeads::sim
