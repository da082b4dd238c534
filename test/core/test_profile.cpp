// Profile files and splines: the shipped files load, the spline reproduces the data, a sampled
// circle gives its curvature, and every kind of bad file is rejected with file, line and reason.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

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
                .find(wrong_kind + ": profile header says 'rail', expected '# profile: wheel'"),
            std::string::npos);

  const std::string nan =
      writeProfile("nan.csv", header + rows(10, -30, 1) + "-19.5,nan\n" + rows(40, -19, 1));
  EXPECT_NE(errorOf(nan, ProfileKind::kRail)
                .find(nan + ":14: '-19.5,nan' is not a pair of finite numbers 'y,z'"),
            std::string::npos)
      << errorOf(nan, ProfileKind::kRail);

  const std::string few = writeProfile("few.csv", header + rows(15, -30, 4));
  EXPECT_NE(errorOf(few, ProfileKind::kRail).find(few + ": 15 points; a profile needs at least 20"),
            std::string::npos);

  const std::string unsorted =
      writeProfile("unsorted.csv", header + rows(20, -30, 1) + "-12.000000,0\n" + rows(30, -5, 1));
  EXPECT_NE(
      errorOf(unsorted, ProfileKind::kRail)
          .find(unsorted + ":24: lateral coordinate -12 is not strictly increasing (previous -11)"),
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

}  // namespace
}  // namespace vtd
