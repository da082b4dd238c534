// The wheel_rail_contact front end: CSV layout of both subcommands, the physics it reports on
// the shipped S1002 / UIC60 pair (symmetry, conicity, load carried, yaw creepage), --output,
// --pretty, --help and the exit code 2 for bad input.
#include "vehicle_track_dynamics/tools/wheel_rail_contact_tool.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace vtd::tools {
namespace {

const std::string kProfiles = std::string(VTD_SOURCE_DIR) + "/config/profiles";

struct ToolRun {
  int exit_code = -1;
  std::string out, err;
};

/// Runs the tool with the shipped profiles given explicitly, so that the test does not depend
/// on the package path compiled into the tool.
ToolRun runTool(std::vector<std::string> arguments, bool with_profiles = true) {
  if (with_profiles && !arguments.empty() && arguments[0].rfind("--", 0) != 0) {
    arguments.insert(arguments.begin() + 1, {"--wheel", kProfiles + "/s1002_wheel.csv", "--rail",
                                             kProfiles + "/uic60_rail.csv"});
  }
  arguments.insert(arguments.begin(), "wheel_rail_contact");
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  std::ostringstream out, err;
  ToolRun run;
  run.exit_code =
      runWheelRailContactTool(static_cast<int>(arguments.size()), argv.data(), out, err);
  run.out = out.str();
  run.err = err.str();
  return run;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, separator)) parts.push_back(part);
  return parts;
}

/// A parsed CSV: the header line as printed and the cells by column name.
struct Csv {
  std::string header;
  std::vector<std::map<std::string, std::string>> rows;
  double number(std::size_t row, const std::string& column) const {
    return std::stod(rows.at(row).at(column));
  }
};

Csv parseCsv(const std::string& text) {
  Csv csv;
  const std::vector<std::string> lines = split(text, '\n');
  if (lines.empty()) return csv;
  csv.header = lines[0];
  const std::vector<std::string> names = split(lines[0], ',');
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> cells = split(lines[i], ',');
    EXPECT_EQ(cells.size(), names.size()) << "line " << i << ": " << lines[i];
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < names.size() && c < cells.size(); ++c) row[names[c]] = cells[c];
    csv.rows.push_back(row);
  }
  return csv;
}

constexpr double kLoad = 50168.0;

TEST(WheelRailContactTool, GeometryPrintsTheHeaderAndOneRowPerLateralDisplacement) {
  const ToolRun run = runTool({"geometry", "--y-max", "0.002", "--y-step", "0.001"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;
  const Csv csv = parseCsv(run.out);
  EXPECT_EQ(csv.header,
            "y_ws_m,roll_ws_rad,left_rolling_radius_m,right_rolling_radius_m,delta_r_m,"
            "left_contact_angle_rad,right_contact_angle_rad,left_contact_y_rail_m,"
            "right_contact_y_rail_m,left_contact_y_wheel_m,right_contact_y_wheel_m");
  ASSERT_EQ(csv.rows.size(), 5u);
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    EXPECT_NEAR(csv.number(i, "y_ws_m"), -0.002 + 0.001 * static_cast<double>(i), 1e-12);
    EXPECT_NEAR(csv.number(i, "left_rolling_radius_m"), 0.43, 0.005);
    EXPECT_NEAR(csv.number(i, "right_rolling_radius_m"), 0.43, 0.005);
    EXPECT_NEAR(csv.number(i, "delta_r_m"),
                csv.number(i, "left_rolling_radius_m") - csv.number(i, "right_rolling_radius_m"),
                1e-9);
  }
}

TEST(WheelRailContactTool, GeometryIsSymmetricAboutTheCentredWheelset) {
  const ToolRun run = runTool({"geometry", "--y-max", "0.004", "--y-step", "0.001"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Csv csv = parseCsv(run.out);
  ASSERT_EQ(csv.rows.size(), 9u);
  const std::size_t centre = 4;
  EXPECT_EQ(csv.number(centre, "y_ws_m"), 0.0);
  EXPECT_NEAR(csv.number(centre, "delta_r_m"), 0.0, 1e-12);
  for (std::size_t i = 1; i <= centre; ++i) {
    const std::size_t plus = centre + i, minus = centre - i;
    EXPECT_GT(csv.number(plus, "delta_r_m"), 0.0) << "a shift to the left enlarges r_left";
    EXPECT_NEAR(csv.number(minus, "delta_r_m"), -csv.number(plus, "delta_r_m"), 1e-8);
    EXPECT_NEAR(csv.number(minus, "roll_ws_rad"), -csv.number(plus, "roll_ws_rad"), 1e-9);
    // Mirror image: the left wheel at -y behaves as the right wheel at +y.
    EXPECT_NEAR(csv.number(minus, "left_contact_angle_rad"),
                csv.number(plus, "right_contact_angle_rad"), 1e-6);
    EXPECT_NEAR(csv.number(minus, "left_contact_y_wheel_m"),
                csv.number(plus, "right_contact_y_wheel_m"), 1e-7);
    EXPECT_NEAR(csv.number(minus, "left_contact_y_rail_m"),
                csv.number(plus, "right_contact_y_rail_m"), 1e-7);
  }
}

TEST(WheelRailContactTool, EquivalentConicityAtThreeMillimetresIsThatOfANewS1002OnUic60) {
  const ToolRun run = runTool({"geometry", "--conicity"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Csv csv = parseCsv(run.out);
  EXPECT_EQ(csv.header, "amplitude_m,equivalent_conicity");
  ASSERT_EQ(csv.rows.size(), 10u);
  EXPECT_NEAR(csv.number(0, "amplitude_m"), 0.001, 1e-12);
  EXPECT_NEAR(csv.number(9, "amplitude_m"), 0.010, 1e-12);
  const double conicity_3mm = csv.number(2, "equivalent_conicity");
  EXPECT_GT(conicity_3mm, 0.10);
  EXPECT_LT(conicity_3mm, 0.30);
}

TEST(WheelRailContactTool, CentredWheelsetCarriesTheLoadWithOpposedLateralForces) {
  const ToolRun run = runTool({"quasistatic", "--y", "0"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Csv csv = parseCsv(run.out);
  EXPECT_EQ(csv.header,
            "side,contact_y_rail_m,contact_angle_rad,rolling_radius_m,normal_force_N,creep_long,"
            "creep_lat,creep_spin_per_m,Fx_N,Fy_N,Mz_Nm,semi_axis_a_m,semi_axis_b_m,Q_N,P_N");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.rows[0].at("side"), "left");
  EXPECT_EQ(csv.rows[1].at("side"), "right");
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(csv.number(i, "P_N"), kLoad, 0.01 * kLoad);
    EXPECT_GT(csv.number(i, "normal_force_N"), 0.0);
    EXPECT_GT(csv.number(i, "semi_axis_a_m"), 0.0);
    EXPECT_GT(csv.number(i, "semi_axis_b_m"), 0.0);
    EXPECT_NEAR(csv.number(i, "creep_lat"), 0.0, 1e-9);
  }
  EXPECT_NEAR(csv.number(0, "Q_N"), -csv.number(1, "Q_N"), 1e-3 * kLoad);
  EXPECT_NEAR(csv.number(0, "creep_spin_per_m"), -csv.number(1, "creep_spin_per_m"), 1e-9);
}

TEST(WheelRailContactTool, PrescribedLoadIsCarried) {
  const ToolRun run = runTool({"quasistatic", "--y", "0.003", "--load", "80000"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Csv csv = parseCsv(run.out);
  ASSERT_EQ(csv.rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(csv.number(i, "P_N"), 80000.0, 800.0);
}

TEST(WheelRailContactTool, YawGivesItsLateralCreepageAndLateralForcesOfOneSign) {
  const double yaw = 0.002;
  const ToolRun run = runTool({"quasistatic", "--yaw", "0.002"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Csv csv = parseCsv(run.out);
  ASSERT_EQ(csv.rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(std::abs(csv.number(i, "creep_lat")), yaw, 0.05 * yaw);
    EXPECT_NEAR(csv.number(i, "P_N"), kLoad, 0.01 * kLoad);
  }
  EXPECT_GT(csv.number(0, "Q_N") * csv.number(1, "Q_N"), 0.0);
  EXPECT_GT(csv.number(0, "Fy_N") * csv.number(1, "Fy_N"), 0.0);
  // The force opposes the creepage.
  EXPECT_LT(csv.number(0, "Fy_N") * csv.number(0, "creep_lat"), 0.0);
}

TEST(WheelRailContactTool, OutputFileReceivesTheTable) {
  const std::string path = testing::TempDir() + "wheel_rail_contact_tool_output.csv";
  std::remove(path.c_str());
  const ToolRun to_file =
      runTool({"geometry", "--y-max", "0.001", "--y-step", "0.001", "--output", path});
  ASSERT_EQ(to_file.exit_code, 0) << to_file.err;
  EXPECT_TRUE(to_file.out.empty());
  std::ifstream file(path);
  ASSERT_TRUE(file.good()) << path;
  std::stringstream content;
  content << file.rdbuf();
  const ToolRun to_stdout = runTool({"geometry", "--y-max", "0.001", "--y-step", "0.001"});
  EXPECT_EQ(content.str(), to_stdout.out);
  EXPECT_EQ(parseCsv(content.str()).rows.size(), 3u);
  std::remove(path.c_str());
}

TEST(WheelRailContactTool, PrettyPrintsAnAlignedTable) {
  const ToolRun run = runTool({"quasistatic", "--pretty"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = split(run.out, '\n');
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(run.out.find(','), std::string::npos);
  EXPECT_NE(lines[0].find("normal_force_N"), std::string::npos);
  EXPECT_EQ(lines[0].size(), lines[1].size());
  EXPECT_EQ(lines[1].size(), lines[2].size());
}

TEST(WheelRailContactTool, DefaultProfilesAreThoseOfThePackage) {
  const ToolRun run = runTool({"geometry", "--y-max", "0", "--y-step", "0.001"}, false);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(parseCsv(run.out).rows.size(), 1u);
}

TEST(WheelRailContactTool, BadOptionsExitWithTwoAndNameTheOptionAndValue) {
  struct Case {
    std::vector<std::string> arguments;
    std::vector<std::string> named;  // must all appear in err
  };
  const std::vector<Case> cases = {
      {{"geometry", "--gauge", "abc"}, {"--gauge", "abc"}},
      {{"geometry", "--y-step", "0"}, {"--y-step", "'0'"}},
      {{"geometry", "--y-step", "-0.001"}, {"--y-step", "-0.001"}},
      {{"geometry", "--bogus", "1"}, {"--bogus"}},
      {{"geometry", "--y-max"}, {"--y-max"}},
      {{"geometry", "--back-to-back", "1.5"}, {"--back-to-back", "1.5", "--gauge"}},
      {{"quasistatic", "--load", "-5"}, {"--load", "-5"}},
      {{"quasistatic", "--mu", "inf"}, {"--mu", "inf"}},
      {{"quasistatic", "--y-max", "0.01"}, {"--y-max"}},
      {{"quasistatic", "--speed=fast"}, {"--speed", "fast"}},
      {{"geometry", "--pretty=yes"}, {"--pretty", "yes"}},
      {{"sideways"}, {"sideways"}},
      {{}, {"subcommand"}},
  };
  for (const Case& c : cases) {
    const ToolRun run = runTool(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments.size();
    EXPECT_TRUE(run.out.empty()) << run.out;
    for (const std::string& word : c.named) {
      EXPECT_NE(run.err.find(word), std::string::npos) << "'" << word << "' not in: " << run.err;
    }
  }
}

TEST(WheelRailContactTool, CommandLineErrorsAreReportedWithTheOptionAndValue) {
  struct Case {
    std::vector<std::string> arguments;
    std::string err;
  };
  const std::vector<Case> cases = {
      {{"geometry", "--bogus"},
       "wheel_rail_contact geometry: The following argument was not expected: --bogus\n"
       "see 'wheel_rail_contact geometry --help'\n"},
      {{"quasistatic", "--load"},
       "wheel_rail_contact quasistatic: --load: 1 required FLOAT:(0, 1e+06] missing\n"
       "see 'wheel_rail_contact quasistatic --help'\n"},
      {{"quasistatic", "--mu", "1.5"},
       "wheel_rail_contact quasistatic: --mu: invalid value '1.5': must be in [0, 1]\n"
       "see 'wheel_rail_contact quasistatic --help'\n"},
      {{"geometry", "--gauge", "0.5"},
       "wheel_rail_contact geometry: --gauge: invalid value '0.5': must be in (0.5, 2.5]\n"
       "see 'wheel_rail_contact geometry --help'\n"},
      {{"quasistatic", "--yaw", "nan"},
       "wheel_rail_contact quasistatic: --yaw: invalid value 'nan': not a finite number\n"
       "see 'wheel_rail_contact quasistatic --help'\n"},
  };
  for (const Case& c : cases) {
    const ToolRun run = runTool(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments[0] << " " << c.arguments[1];
    EXPECT_EQ(run.err, c.err);
    EXPECT_TRUE(run.out.empty()) << run.out;
  }
  const ToolRun unknown = runTool({"sideways"}, false);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err,
            "wheel_rail_contact: The following argument was not expected: sideways\n"
            "see 'wheel_rail_contact --help'\n");
  // The closed bounds belong to the ranges.
  EXPECT_EQ(runTool({"geometry", "--y-max", "0.03", "--y-step", "0.03"}).exit_code, 0);
  EXPECT_EQ(runTool({"quasistatic", "--mu", "0"}).exit_code, 0);
  EXPECT_EQ(runTool({"quasistatic", "--mu", "1"}).exit_code, 0);
}

TEST(WheelRailContactTool, CoreErrorsExitWithTwo) {
  const std::string missing = kProfiles + "/no_such_wheel.csv";
  const ToolRun run = runTool({"geometry", "--wheel", missing}, false);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(missing), std::string::npos) << run.err;
  // A rail file given as the wheel: the profile kind is checked.
  const ToolRun swapped = runTool({"geometry", "--wheel", kProfiles + "/uic60_rail.csv", "--rail",
                                   kProfiles + "/uic60_rail.csv"},
                                  false);
  EXPECT_EQ(swapped.exit_code, 2);
  EXPECT_NE(swapped.err.find("uic60_rail.csv"), std::string::npos) << swapped.err;
}

TEST(WheelRailContactTool, HelpListsEveryOption) {
  const std::vector<std::string> common = {
      "--wheel",  "--rail",   "--gauge", "--back-to-back", "--r0", "--cant", "--twist-centre-depth",
      "--output", "--pretty", "--help"};
  const std::vector<std::string> geometry = {"--y-max", "--y-step", "--conicity"};
  const std::vector<std::string> quasistatic = {"--y ", "--yaw", "--load", "--speed", "--mu"};

  const ToolRun run = runTool({"--help"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_TRUE(run.err.empty());
  for (const auto* list : {&common, &geometry, &quasistatic}) {
    for (const std::string& option : *list) {
      EXPECT_NE(run.out.find(option), std::string::npos) << option;
    }
  }
  EXPECT_NE(run.out.find("config/profiles/s1002_wheel.csv"), std::string::npos);
  EXPECT_NE(run.out.find("--load FLOAT:(0, 1e+06]=50168"), std::string::npos) << run.out;

  const ToolRun geometry_help = runTool({"geometry", "--help"});
  EXPECT_EQ(geometry_help.exit_code, 0);
  for (const auto* list : {&common, &geometry}) {
    for (const std::string& option : *list) {
      EXPECT_NE(geometry_help.out.find(option), std::string::npos) << option;
    }
  }
  EXPECT_EQ(geometry_help.out.find("--yaw"), std::string::npos);

  const ToolRun quasistatic_help = runTool({"quasistatic", "--help"});
  EXPECT_EQ(quasistatic_help.exit_code, 0);
  for (const std::string& option : quasistatic) {
    EXPECT_NE(quasistatic_help.out.find(option), std::string::npos) << option;
  }
}

}  // namespace
}  // namespace vtd::tools
