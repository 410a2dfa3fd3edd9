// Unit parsing: every value a device file may carry converts to the right SI
// number and dimension; a wrong dimension is an error that names both.
#include <gtest/gtest.h>

#include <numbers>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/units.hpp"

namespace mp = microcomp::pipeline;
using mp::Dimension;

namespace {
// Conversions multiply at most a few decimal factors: a few ulps.
constexpr double kRel = 1e-14;

void expect_si(const char* text, const Dimension& d, double si) {
  SCOPED_TRACE(text);
  EXPECT_NEAR(mp::parse_quantity_as(text, d), si, kRel * std::abs(si));
}
}  // namespace

TEST(UnitsConvertToSi, IssueExamples) {
  expect_si("0.21 mm", Dimension::length(), 0.21e-3);
  expect_si("60 V", Dimension::voltage(), 60.0);
  expect_si("5.8 kHz", Dimension::frequency(), 5800.0);
  expect_si("101.325 kPa", Dimension::pressure(), 101325.0);
  expect_si("473 N/m", Dimension::stiffness(), 473.0);
  // sccm at 0 degC, 101.325 kPa: 1.2929 kg/m^3 * 1e-6 m^3 / 60 s.
  expect_si("2.45 sccm/kPa", Dimension::leak_coefficient(), 2.45 * 1.2929e-6 / 60.0 / 1e3);
  expect_si("32 sccm", Dimension::mass_flow(), 32 * 1.2929e-6 / 60.0);
}

TEST(UnitsConvertToSi, CompoundAndPrefixed) {
  expect_si("1.983e-5 Pa s", Dimension::viscosity(), 1.983e-5);
  expect_si("1.983e-5 Pa*s", Dimension::viscosity(), 1.983e-5);
  expect_si("1.225 kg/m^3", Dimension::density(), 1.225);
  expect_si("6.23 cm^3", Dimension::volume(), 6.23e-6);
  expect_si("7.86e-9 m^3", Dimension::volume(), 7.86e-9);
  expect_si("100 um", Dimension::length(), 100e-6);
  expect_si("100 \xC2\xB5m", Dimension::length(), 100e-6);
  expect_si("63 GPa", Dimension::pressure(), 63e9);
  expect_si("175e-12 C/N", Dimension::piezo_coefficient(), 175e-12);
  expect_si("175 pm/V", Dimension::piezo_coefficient(), 175e-12);
  expect_si("2 ms", Dimension::time(), 2e-3);
  expect_si("1.5 min", Dimension::time(), 90.0);
  expect_si("7.49e-7 kg", Dimension::mass(), 7.49e-7);
  expect_si("749 ug", Dimension::mass(), 749e-9);
  expect_si("2.01e-6 m^2", Dimension::area(), 2.01e-6);
  expect_si("1 bar", Dimension::pressure(), 1e5);
  expect_si("1 J/(kg K)", mp::parse_unit("m^2 s^-2 K^-1").dimension, 1.0);
  expect_si("180 deg", Dimension::angle(), std::numbers::pi);
  expect_si("1.401", Dimension::none(), 1.401);
}

TEST(UnitsRejectBadInput, WrongDimensionNamesBoth) {
  try {
    mp::parse_quantity_as("0.2 kg", Dimension::length());
    FAIL() << "expected InputError";
  } catch (const microcomp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("length"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  }
}

TEST(UnitsRejectBadInput, MissingUnknownOrMalformed) {
  EXPECT_THROW(mp::parse_quantity_as("0.21", Dimension::length()), microcomp::InputError);
  EXPECT_THROW(mp::parse_quantity_as("5 furlong", Dimension::length()), microcomp::InputError);
  EXPECT_THROW(mp::parse_quantity_as("mm", Dimension::length()), microcomp::InputError);
  EXPECT_THROW(mp::parse_quantity_as("1 m^x", Dimension::area()), microcomp::InputError);
  EXPECT_THROW(mp::parse_quantity_as("1 J/(kg K", Dimension::none()), microcomp::InputError);
  EXPECT_THROW(mp::parse_quantity_as("1 Hz", Dimension::angle()), microcomp::InputError);
  EXPECT_THROW(mp::parse_quantity_as("", Dimension::length()), microcomp::InputError);
}

TEST(UnitsDescribe, SiSpelling) {
  EXPECT_EQ(Dimension::pressure().si_unit(), "m^-1 kg s^-2");
  EXPECT_EQ(Dimension::none().si_unit(), "-");
}

// The parser's bounds: nesting (no stack overflow from 14000 parentheses), powers
// and base exponents (no int overflow wrapping a unit back to metres), and the SI
// value after the unit is applied (overflow, underflow).
TEST(UnitsRejectBadInput, NestingPowersAndSiRangeAreBounded) {
  const std::string deep = "1 " + std::string(14000, '(') + "m" + std::string(14000, ')');
  EXPECT_THROW(mp::parse_quantity(deep), microcomp::InputError);
  const std::string ok = "1 " + std::string(16, '(') + "m" + std::string(16, ')');
  EXPECT_EQ(mp::parse_quantity_as(ok, Dimension::length()), 1.0);
  EXPECT_THROW(mp::parse_quantity("0.21 (m^65536)^65536 m"), microcomp::InputError);
  EXPECT_THROW(mp::parse_quantity("1 m^2147483647 m"), microcomp::InputError);
  EXPECT_THROW(mp::parse_quantity("1 ((((m^12)^12)^12)^12)"), microcomp::InputError);
  EXPECT_NEAR(mp::parse_quantity_as("1 m^12 m^-11", Dimension::length()), 1.0, 0.0);
  EXPECT_NEAR(mp::parse_quantity("1e300 km^2").value / 1e306, 1.0, 1e-12);  // finite: kept
  EXPECT_THROW(mp::parse_quantity("1e300 Gm^3"), microcomp::InputError);    // 1e327: overflows
  EXPECT_THROW(mp::parse_quantity("1e-300 nm^2"), microcomp::InputError);   // 1e-318: subnormal
  try {
    mp::parse_quantity(deep);
  } catch (const microcomp::InputError& e) {
    EXPECT_LT(std::string(e.what()).size(), 200u) << "the message quotes the unit shortened";
  }
}
