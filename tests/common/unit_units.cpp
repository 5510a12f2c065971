#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/units.hpp"

using common::Dim;
using common::parse_quantity;
using common::parse_quantity_as;
namespace dim = common::dim;

namespace {

// Conversion factors are exact decimal constants combined by at most a few multiplications
// or divisions, so the parsed SI value can differ from the expected one only by a few ulps
// of rounding (~1e-16 relative). 1e-12 leaves ample room for that while still catching any
// wrong constant or digit (the smallest plausible typo changes a value by >= 1e-10).
constexpr double kRelTol = 1e-12;

void expect_si(const std::string& text, double expected, const Dim& d) {
  std::string err;
  auto q = parse_quantity(text, &err);
  ASSERT_TRUE(q.has_value()) << text << ": " << err;
  EXPECT_NEAR(q->si, expected, kRelTol * std::abs(expected)) << text;
  EXPECT_TRUE(q->dim == d) << text << " has dimension " << common::describe(q->dim);
}

std::string error_of(const std::string& text) {
  std::string err;
  EXPECT_FALSE(parse_quantity(text, &err).has_value()) << text;
  return err;
}

std::string error_as(const std::string& text, const Dim& d) {
  std::string err;
  EXPECT_FALSE(parse_quantity_as(text, d, &err).has_value()) << text;
  return err;
}

constexpr double kPsi = 6894.757293168361;
constexpr double kFt = 0.3048;
constexpr double kDarcy = 9.869233e-13;
constexpr double kBbl = 0.158987294928;
const double kPi = std::acos(-1.0);

}  // namespace

TEST(Units, Pressure) {
  expect_si("1 Pa", 1, dim::kPressure);
  expect_si("2.5 kPa", 2.5e3, dim::kPressure);
  expect_si("48 MPa", 48e6, dim::kPressure);
  expect_si("30 GPa", 30e9, dim::kPressure);
  expect_si("1 psi", kPsi, dim::kPressure);
  expect_si("1000 psi", 1000 * kPsi, dim::kPressure);
  expect_si("2 bar", 2e5, dim::kPressure);
  expect_si("1 atm", 101325, dim::kPressure);
}

TEST(Units, Length) {
  expect_si("3 m", 3, dim::kLength);
  expect_si("3 cm", 0.03, dim::kLength);
  expect_si("3 mm", 0.003, dim::kLength);
  expect_si("3 km", 3000, dim::kLength);
  expect_si("1 ft", kFt, dim::kLength);
  expect_si("10000 ft", 10000 * kFt, dim::kLength);
  expect_si("1 in", 0.0254, dim::kLength);
}

TEST(Units, Time) {
  expect_si("5 s", 5, dim::kTime);
  expect_si("5 min", 300, dim::kTime);
  expect_si("2 h", 7200, dim::kTime);
  expect_si("2 hr", 7200, dim::kTime);
  expect_si("3 d", 3 * 86400, dim::kTime);
  expect_si("3 day", 3 * 86400, dim::kTime);
}

TEST(Units, AreaAndPermeability) {
  expect_si("2 m^2", 2, dim::kArea);
  expect_si("1 ft^2", kFt * kFt, dim::kArea);
  expect_si("1 D", kDarcy, dim::kPermeability);
  expect_si("1 mD", kDarcy * 1e-3, dim::kPermeability);
  expect_si("1 uD", kDarcy * 1e-6, dim::kPermeability);
  expect_si("100 nD", 100 * kDarcy * 1e-9, dim::kPermeability);
}

TEST(Units, Viscosity) {
  expect_si("1 P", 0.1, dim::kViscosity);
  expect_si("1 cP", 1e-3, dim::kViscosity);
  expect_si("2 Pa s", 2, dim::kViscosity);
  expect_si("2 Pa.s", 2, dim::kViscosity);
  expect_si("2 Pa*s", 2, dim::kViscosity);
  // Millipascal is refused: "48 mPa" is far more likely a typo of MPa than a stress.
  EXPECT_NE(error_of("1 mPa s").find("write 'MPa', or 'cP'"), std::string::npos);
}

TEST(Units, VolumeAndRate) {
  expect_si("1 bbl", kBbl, dim::kVolume);
  expect_si("1 gal", 3.785411784e-3, dim::kVolume);
  expect_si("2 m^3", 2, dim::kVolume);
  expect_si("80 bbl/min", 80 * kBbl / 60, dim::kRate);
  expect_si("1000 bbl/d", 1000 * kBbl / 86400, dim::kRate);
  expect_si("1000 bbl/day", 1000 * kBbl / 86400, dim::kRate);
  expect_si("0.1 m^3/s", 0.1, dim::kRate);
}

TEST(Units, DiffusivityAngleCompressibilityDensityGradient) {
  expect_si("1e-6 m^2/s", 1e-6, dim::kDiffusivity);
  expect_si("30 deg", 30 * kPi / 180, dim::kAngle);
  expect_si("0.5 rad", 0.5, dim::kAngle);
  expect_si("1e-9 1/Pa", 1e-9, dim::kCompressibility);
  expect_si("3e-6 1/psi", 3e-6 / kPsi, dim::kCompressibility);
  expect_si("1e-9/Pa", 1e-9, dim::kCompressibility);
  expect_si("1000 kg/m^3", 1000, dim::kDensity);
  expect_si("2.65 g/cm^3", 2650, dim::kDensity);
  expect_si("0.7 psi/ft", 0.7 * kPsi / kFt, Dim{1, -2, -2, 0});
  expect_si("20 %", 0.2, dim::kNone);
}

TEST(Units, ExpressionSyntax) {
  expect_si("2 ft^-1", 2 / kFt, Dim{0, -1, 0, 0});
  expect_si("1 m/s/s", 1, Dim{0, 1, -2, 0});
  expect_si("1 kg m^-3", 1, dim::kDensity);
  expect_si("48MPa", 48e6, dim::kPressure);
  expect_si("  -3.5e2 psi  ", -350 * kPsi, dim::kPressure);
  expect_si("1 Pa*s^-1*s", 1, dim::kPressure);
  expect_si("7", 7, dim::kNone);
  EXPECT_NE(error_of("1 m^").find("integer powers"), std::string::npos);
  EXPECT_NE(error_of("1 m^2.5").find("integer powers"), std::string::npos);
  EXPECT_NE(error_of("1 Pa//s").find("unexpected '/'"), std::string::npos);
  EXPECT_NE(error_of("1 m/").find("ends with '/'"), std::string::npos);
  EXPECT_NE(error_of("1 m2").find("'m^2'"), std::string::npos);
  EXPECT_NE(error_of("MPa").find("cannot read"), std::string::npos);
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
}

TEST(Units, UnitValueTable) {
  auto psi = common::unit_value("psi");
  ASSERT_TRUE(psi.has_value());
  EXPECT_EQ(psi->si, kPsi);
  EXPECT_TRUE(psi->dim == dim::kPressure);
  EXPECT_FALSE(common::unit_value("furlong").has_value());
}

TEST(Units, RejectsNanAndInf) {
  for (const char* text : {"nan", ".nan", "NaN", "inf", ".inf", "-.inf", "-inf MPa", "Infinity"}) {
    const std::string err = error_of(text);
    EXPECT_NE(err.find("not a finite number"), std::string::npos) << text << ": " << err;
  }
  EXPECT_NE(error_of("1e999 Pa").find("out of range"), std::string::npos);
}

TEST(Units, UnknownUnitSuggestsClosest) {
  EXPECT_EQ(error_of("48 Mpa"), "unknown unit 'Mpa' in \"48 Mpa\"; did you mean 'MPa'?");
  EXPECT_NE(error_of("3 md").find("did you mean 'mD'?"), std::string::npos);
  EXPECT_NE(error_of("3 fet").find("did you mean 'ft'?"), std::string::npos);
  const std::string none = error_of("3 wxyz");
  EXPECT_NE(none.find("unknown unit 'wxyz'"), std::string::npos);
  EXPECT_NE(none.find("known units:"), std::string::npos);
}

TEST(Units, DimensionMismatchMessage) {
  EXPECT_EQ(error_as("40 GPa/s", dim::kPressure),
            "expected a pressure (e.g. '48 MPa'), got \"40 GPa/s\" which is pressure/time");
  EXPECT_EQ(error_as("3 m", dim::kPressure),
            "expected a pressure (e.g. '48 MPa'), got \"3 m\" which is a length");
  EXPECT_NE(error_as("3 m", dim::kNone).find("which is a length"), std::string::npos);
}

TEST(Units, BareNumberNeedsUnitUnlessDimensionless) {
  const std::string err = error_as("48", dim::kPressure);
  EXPECT_NE(err.find("needs a unit"), std::string::npos) << err;
  EXPECT_NE(err.find("expected a pressure"), std::string::npos) << err;
  EXPECT_NE(error_as("45", dim::kAngle).find("needs a unit"), std::string::npos);
  std::string e2;
  auto v = parse_quantity_as("0.25", dim::kNone, &e2);
  ASSERT_TRUE(v.has_value()) << e2;
  EXPECT_EQ(*v, 0.25);
}

TEST(Units, DescribeNamesDimensions) {
  EXPECT_EQ(common::describe(dim::kLength), "a length");
  EXPECT_EQ(common::describe(dim::kArea), "an area/permeability");
  EXPECT_EQ(common::describe(dim::kVolume), "a volume");
  EXPECT_EQ(common::describe(dim::kTime), "a time");
  EXPECT_EQ(common::describe(dim::kPressure), "a pressure");
  EXPECT_EQ(common::describe(dim::kCompressibility), "a compressibility");
  EXPECT_EQ(common::describe(dim::kViscosity), "a viscosity");
  EXPECT_EQ(common::describe(dim::kRate), "a volume rate");
  EXPECT_EQ(common::describe(dim::kDiffusivity), "a diffusivity");
  EXPECT_EQ(common::describe(dim::kDensity), "a density");
  EXPECT_EQ(common::describe(dim::kAngle), "an angle");
  EXPECT_EQ(common::describe(dim::kNone), "a dimensionless number");
  EXPECT_EQ(common::describe(Dim{1, -1, -3, 0}), "pressure/time");
  EXPECT_EQ(common::describe(Dim{2, 7, -1, 3}), "a quantity in kg^2*m^7*s^-1*rad^3");
}

TEST(Units, SiUnitStringsParseBack) {
  for (const Dim& d : {dim::kLength, dim::kArea, dim::kVolume, dim::kTime, dim::kPressure,
                       dim::kCompressibility, dim::kViscosity, dim::kRate, dim::kDiffusivity,
                       dim::kDensity, dim::kAngle, Dim{2, 7, -1, 3}}) {
    std::string err;
    auto q = parse_quantity("1 " + common::si_unit(d), &err);
    ASSERT_TRUE(q.has_value()) << common::si_unit(d) << ": " << err;
    EXPECT_EQ(q->si, 1.0);
    EXPECT_TRUE(q->dim == d) << common::si_unit(d);
    auto ex = parse_quantity_as(common::dimension_example(d), d, &err);
    EXPECT_TRUE(ex.has_value()) << err;
  }
}
