// Profile files and splines: the shipped files load, the spline reproduces the data, a sampled
// circle gives its curvature, and every kind of bad file is rejected with file, line and reason.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/contact/profile.hpp"

namespace vtd {
namespace {

const std::string kProfiles = std::string(VTD_SOURCE_DIR) + "/config/profiles";

TEST(Profile, ShippedProfilesLoadAndTheSplinePassesThroughTheData) {
  for (const auto& [file, kind] : {std::pair{"/s1002_wheel.csv", ProfileKind::kWheel},
                                   std::pair{"/uic60_rail.csv", ProfileKind::kRail}}) {
    const Profile profile = Profile::load(kProfiles + file, kind);
    double worst = 0.0;
    for (size_t i = 0; i < profile.pointsY().size(); ++i) {
      const double y = profile.pointsY()[i];
      if (y < profile.minY() || y > profile.maxY()) continue;
      worst = std::max(worst, std::abs(profile.height(y) - profile.pointsZ()[i]));
    }
    EXPECT_LT(worst, 1e-6) << file;  // 1 um
  }
  const Profile rail = Profile::load(kProfiles + "/uic60_rail.csv", ProfileKind::kRail);
  EXPECT_NEAR(rail.height(0.0), 0.0, 1e-6);  // origin on the top of the head
  // 60E1 crown radius 300 mm on the axis (the converted profile is symmetric there).
  EXPECT_NEAR(1.0 / rail.sample(0.0).crownCurvature(), 0.300, 0.015);
  EXPECT_NEAR(rail.height(0.010), rail.height(-0.010), 2e-6);
}

TEST(Profile, SampledCircleGivesItsCurvature) {
  std::vector<double> y, z;
  const double radius = 0.3;
  for (int i = -40; i <= 40; ++i) {
    y.push_back(i * 1e-3);
    z.push_back(std::sqrt(radius * radius - y.back() * y.back()) - radius);
  }
  const Profile profile(y, z, ProfileKind::kRail, "circle");
  for (const double at : {-0.0205, 0.0, 0.013}) {
    const ProfileSample s = profile.sample(at);
    EXPECT_NEAR(s.height_m, std::sqrt(radius * radius - at * at) - radius, 1e-9);
    EXPECT_NEAR(s.slope, -at / std::sqrt(radius * radius - at * at), 1e-6);
    EXPECT_NEAR(s.crownCurvature(), 1.0 / radius, 0.01 / radius);  // 1 %
  }
}

std::string writeProfile(const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << body;
  return path;
}

std::string rows(int count, double from_mm, double step_mm) {
  std::string text;
  for (int i = 0; i < count; ++i) {
    const double y = from_mm + i * step_mm;
    text += std::to_string(y) + "," + std::to_string(-y * y / 600.0) + "\n";
  }
  return text;
}

std::string errorOf(const std::string& path, ProfileKind kind) {
  try {
    Profile::load(path, kind);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "no error";
}

TEST(Profile, BadFilesAreRejectedWithFileLineAndReason) {
  const std::string header = "# profile: rail\n# units: mm\ny_mm,z_mm\n";
  const std::string good = writeProfile("good.csv", header + rows(60, -30, 1));
  EXPECT_EQ(errorOf(good, ProfileKind::kRail), "no error");

  const std::string no_units = writeProfile("no_units.csv", "# profile: rail\n" + rows(60, -30, 1));
  EXPECT_NE(errorOf(no_units, ProfileKind::kRail).find(no_units + ": missing unit header"),
            std::string::npos);

  const std::string wrong_kind = writeProfile("kind.csv", header + rows(60, -30, 1));
  EXPECT_NE(errorOf(wrong_kind, ProfileKind::kWheel)
                .find(wrong_kind + ":1: profile header says 'rail', expected '# profile: wheel'"),
            std::string::npos);

  const std::string nan =
      writeProfile("nan.csv", header + rows(10, -30, 1) + "-19.5,nan\n" + rows(40, -19, 1));
  EXPECT_NE(errorOf(nan, ProfileKind::kRail)
                .find(nan + ":14: value 'nan' in column 'z' is not a finite number"),
            std::string::npos)
      << errorOf(nan, ProfileKind::kRail);

  const std::string few = writeProfile("few.csv", header + rows(15, -30, 4));
  EXPECT_NE(
      errorOf(few, ProfileKind::kRail).find(few + ": 15 data rows; a profile needs at least 20"),
      std::string::npos);

  const std::string unsorted =
      writeProfile("unsorted.csv", header + rows(20, -30, 1) + "-12.000000,0\n" + rows(30, -5, 1));
  EXPECT_NE(
      errorOf(unsorted, ProfileKind::kRail)
          .find(unsorted + ":24: value -12 mm in column 'y' does not increase (previous row -11 "
                           "mm); the column must increase strictly, as its first two rows do"),
      std::string::npos)
      << errorOf(unsorted, ProfileKind::kRail);

  const std::string narrow = writeProfile("narrow.csv", header + rows(30, -10, 1));
  EXPECT_NE(
      errorOf(narrow, ProfileKind::kRail)
          .find(narrow + ": the profile covers y = [-10, 19] mm (where its slope is below 10); "
                         "the tread needs [-25, 25] mm"),
      std::string::npos)
      << errorOf(narrow, ProfileKind::kRail);
}

std::vector<std::string> problemsOf(const std::string& path, ProfileKind kind) {
  try {
    Profile::load(path, kind);
  } catch (const ConfigError& error) {
    return error.problems();
  }
  return {};
}

TEST(Profile, EveryProblemOfAFileIsReportedWithItsLineColumnAndValue) {
  // Rows: bad number (line 14), short row (15), out of range (16), out of order (17); a second
  // kind header (48). Problems of single lines come in file order, then the order and the range
  // checks of the whole columns.
  const std::string rows_and_header = "# profile: rail\n# units: mm\ny_mm,z_mm\n" +
                                      rows(10, -30, 1) + "-20,abc\x01\n-19\n-18,1500\n-18.5,0\n" +
                                      rows(30, -17, 1) + "# profile: wheel\n";
  const std::string rows_file = writeProfile("rows.csv", rows_and_header);
  const std::vector<std::string> expected{
      rows_file + ":14: value 'abc\\x01' in column 'z' is not a finite number",
      rows_file + ":15: 1 value; a row needs the 2 columns y,z",
      rows_file + ":48: a second '# profile:' line (the first is line 1)",
      rows_file +
          ":17: value -18.5 mm in column 'y' does not increase (previous row -18 mm); "
          "the column must increase strictly, as its first two rows do",
      rows_file +
          ":16: value 1500 mm (1.5 m) in column 'z' is out of range; valid range [-1, 1] m"};
  EXPECT_EQ(problemsOf(rows_file, ProfileKind::kRail), expected);

  const std::string header =
      writeProfile("header.csv", "# units: cm, mm\n# units: m\nx_mm,z_mm\n" + rows(25, -30, 3));
  const std::vector<std::string> header_expected{
      header + ":1: unit 'cm' is not supported; use <mm|m>",
      header + ":2: a second '# units:' line (the first is line 1); give the units once",
      header +
          ":3: column names 'x_mm,z_mm' do not name the columns y,z in this order (each may "
          "carry a unit suffix, as 'y_mm')",
      header + ": no profile header; add a line '# profile: wheel'"};
  EXPECT_EQ(problemsOf(header, ProfileKind::kWheel), header_expected);

  const std::string empty = writeProfile("empty.csv", "");
  const std::vector<std::string> empty_expected{
      empty + ": missing unit header; add a line '# units: mm'",
      empty + ": 0 data rows; a profile needs at least 20",
      empty + ": no profile header; add a line '# profile: rail'"};
  EXPECT_EQ(problemsOf(empty, ProfileKind::kRail), empty_expected);

  // A file wrong on every row lists the first 25 problems and counts the rest.
  std::string bad_rows = "# profile: rail\n# units: mm\ny_mm,z_mm\n";
  for (int i = 0; i < 40; ++i) bad_rows += std::to_string(i) + ",inf\n";
  const std::string many = writeProfile("many.csv", bad_rows);
  const std::vector<std::string> listed = problemsOf(many, ProfileKind::kRail);
  ASSERT_EQ(listed.size(), 26u);
  EXPECT_EQ(listed[24], many + ":28: value 'inf' in column 'z' is not a finite number");
  EXPECT_EQ(listed[25], many + ": 15 further problems not listed");
}

TEST(Profile, ProfilesInMetresOrDecreasingLoadAsTheSameSpline) {
  std::ostringstream metres, decreasing;
  metres << std::setprecision(17) << "# profile: rail\n# units: m\ny,z\n";
  decreasing << std::setprecision(17) << "# profile: rail\n# units: mm\n";
  for (int i = 0; i < 60; ++i) {
    const double y = -30 + i, yd = 29 - i;
    metres << y * 1e-3 << "," << -y * y / 600.0 * 1e-3 << "\n";
    decreasing << yd << "," << -yd * yd / 600.0 << "\n";
  }
  const Profile a = Profile::load(writeProfile("metres.csv", metres.str()), ProfileKind::kRail);
  const Profile b =
      Profile::load(writeProfile("decreasing.csv", decreasing.str()), ProfileKind::kRail);
  ASSERT_EQ(a.pointsY().size(), 60u);
  ASSERT_EQ(b.pointsY().size(), 60u);
  EXPECT_DOUBLE_EQ(a.pointsY().front(), -0.030);
  EXPECT_DOUBLE_EQ(b.pointsY().front(), -0.030);  // stored increasing
  // The same points to a rounding or two (1e-18 m); the splines agree to 1e-15 m.
  for (const double y : {-0.02, 0.0, 0.011}) EXPECT_NEAR(a.height(y), b.height(y), 1e-15) << y;
}

}  // namespace
}  // namespace vtd
