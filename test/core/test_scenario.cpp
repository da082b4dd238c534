// Scenario files: the shipped ones load; every bad key or value is reported with the file, the
// line (or --set), the key, the value and the valid range or choices; the time step is checked
// against the stability limit of the models it names.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/coupling/scenario.hpp"

namespace vtd {
namespace {

const std::string kConfig = std::string(VTD_SOURCE_DIR) + "/config";

std::string writeScenario(const std::string& name, const std::string& extra) {
  const std::string path = ::testing::TempDir() + name + ".yaml";
  std::ofstream(path) << "vehicle: " << kConfig << "/vehicles/crh2.yaml\ntrack: " << kConfig
                      << "/tracks/ballasted_two_layer.yaml\nwheel_profile: " << kConfig
                      << "/profiles/s1002_wheel.csv\nrail_profile: " << kConfig
                      << "/profiles/uic60_rail.csv\n"
                      << extra;
  return path;
}

/// The ConfigError text of loading `path` with `overrides`, or "" if it loads.
std::string problemsOf(const std::string& path, const std::vector<std::string>& overrides = {}) {
  try {
    loadScenario(path, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, ShippedScenariosLoad) {
  // The paper's scenarios keep its step; the others take the automatic one.
  for (const char* name :
       {"paper_periodic_alignment", "paper_periodic_profile", "paper_random_200kmh",
        "paper_periodic_alignment_short", "paper_periodic_profile_short",
        "paper_random_200kmh_short", "smooth_track", "periodic_alignment"}) {
    SCOPED_TRACE(name);
    const Scenario s = loadScenario(kConfig + "/scenarios/" + name + ".yaml");
    const bool paper = std::string(name).rfind("paper_", 0) == 0;
    EXPECT_EQ(s.automatic_time_step, !paper);
    if (paper) {
      EXPECT_DOUBLE_EQ(s.dt_s, 1e-5);
    } else {
      EXPECT_GT(s.dt_s, 2e-5);
    }
    EXPECT_LT(s.dt_s, s.step_limit_s);
    EXPECT_EQ(s.vehicle_file, kConfig + "/scenarios/../vehicles/crh2.yaml");
  }
  const Scenario alignment = loadScenario(kConfig + "/scenarios/paper_periodic_alignment.yaml");
  EXPECT_DOUBLE_EQ(alignment.speed_mps, 100.0 / 3.6);
  EXPECT_EQ(alignment.irregularity.type, IrregularityType::kPeriodic);
  EXPECT_DOUBLE_EQ(alignment.irregularity.lateral_amplitude_m, 0.010);
  EXPECT_EQ(alignment.solver.method, CouplingMethod::kWlse);
  EXPECT_EQ(alignment.solver.coupling.criterion, ConvergenceCriterion::kPaperRelative);
  EXPECT_EQ(alignment.steps(), 2720000);
  const Scenario profile = loadScenario(kConfig + "/scenarios/paper_periodic_profile.yaml");
  EXPECT_DOUBLE_EQ(profile.irregularity.vertical_amplitude_m, -0.010);
}

TEST(Scenario, OverridesReplaceKeysAndAreNamedInErrors) {
  const std::string path = writeScenario("overrides", "speed_kmh: 100\n");
  const Scenario s =
      loadScenario(path, {"speed_kmh=200", "solver.method=wlse", "solver.predictor.order=4"});
  EXPECT_DOUBLE_EQ(s.speed_mps, 200 / 3.6);
  EXPECT_EQ(s.solver.method, CouplingMethod::kWlse);
  EXPECT_EQ(s.solver.predictor.order, 4);
  const std::string message = problemsOf(path, {"speed_kmh=fast"});
  EXPECT_NE(message.find(path + " (--set): key 'speed_kmh': 'fast' is not a finite number (a "
                                "bare number in km/h)"),
            std::string::npos)
      << message;
  EXPECT_NE(problemsOf(path, {"no_equals_sign"}).find("--set 'no_equals_sign': expected key=value"),
            std::string::npos);
}

TEST(Scenario, EveryProblemIsReportedWithKeyValueAndRange) {
  const std::string path = writeScenario(
      "bad",
      "speed_kmh: 900\nduration_s: 1\nsolver:\n  method: fastest\n  relaxation: 1.5\n"
      "  criterion: strict\nirregularity:\n  type: periodic\n  spectrum: china_high_speed\n"
      "colour: red\n");
  const std::string message = problemsOf(path);
  for (const std::string& expected : std::vector<std::string>{
           path + ":5: key 'speed_kmh': value 900 km/h is out of range; valid range (0, 600] km/h",
           path +
               ":8: key 'solver.method': value 'fastest' is not one of: direct, conventional, wlse",
           "key 'solver.relaxation': value 1.5 1 is out of range; valid range (0, 1]",
           "key 'solver.criterion': value 'strict' is not one of: paper, mixed",
           "key 'irregularity.spectrum': applies to irregularity.type psd only, but the type is "
           "periodic",
           path + ":14: key 'colour': unknown key (value 'red')"}) {
    EXPECT_NE(message.find(expected), std::string::npos) << "missing: " << expected << "\nin:\n"
                                                         << message;
  }
}

TEST(Scenario, DirectCouplingNeedsTheExplicitIntegrator) {
  const std::string path = writeScenario("direct_newmark",
                                         "solver:\n  method: direct\n  "
                                         "integrator: newmark\n");
  EXPECT_NE(problemsOf(path).find("key 'solver.method': value 'direct' needs solver.integrator "
                                  "zhai"),
            std::string::npos);
  EXPECT_EQ(problemsOf(path, {"solver.method=wlse"}), "");
}

TEST(Scenario, TimeStepAboveTheStabilityLimitIsRejectedWithTheLimit) {
  const std::string path = writeScenario("time_step", "dt_s: 5e-4\n");
  const std::string message = problemsOf(path);
  EXPECT_NE(message.find("key 'dt_s': value 0.0005 s is out of range; valid range (0, 3.0"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("s at 100 km/h: Zhai's explicit scheme integrates the creep forces as a "
                         "dashpot on the rail under the wheel"),
            std::string::npos)
      << message;
  // Newmark is unconditionally stable: only the range of the key applies.
  EXPECT_EQ(problemsOf(path, {"solver.integrator=newmark", "solver.method=wlse"}), "");
  EXPECT_NE(problemsOf(path, {"dt_s=0"})
                .find("key 'dt_s': value 0 s is out of range; valid "
                      "range (0, 0.001] s"),
            std::string::npos);
}

TEST(Scenario, OutputRateIsAtMostOneSamplePerStep) {
  const std::string path = writeScenario("rate", "output:\n  rate_hz: 200000\n");
  EXPECT_NE(problemsOf(path).find("key 'output.rate_hz': value 200000 Hz is out of range; valid "
                                  "range (0, 100000] Hz"),
            std::string::npos);
}

TEST(Scenario, MissingFilesAndModelErrorsAreReported) {
  const std::string path = ::testing::TempDir() + "no_models.yaml";
  std::ofstream(path) << "speed_kmh: 100\n";
  const std::string message = problemsOf(path);
  for (const char* key : {"vehicle", "track", "wheel_profile", "rail_profile"}) {
    EXPECT_NE(message.find("key '" + std::string(key) + "': missing"), std::string::npos) << key;
  }
  const std::string bad_vehicle = writeScenario("bad_vehicle", "");
  EXPECT_NE(problemsOf(bad_vehicle, {"vehicle=/nonexistent/crh2.yaml"})
                .find("/nonexistent/crh2.yaml: cannot open file"),
            std::string::npos);
}

TEST(Scenario, FileIrregularityNeedsAFile) {
  const std::string path = writeScenario("file_irregularity", "irregularity:\n  type: file\n");
  EXPECT_NE(problemsOf(path).find("key 'irregularity.file': missing (irregularity.type is file)"),
            std::string::npos);
}

TEST(Scenario, ParameterTableDocumentsEveryKey) {
  const std::string table = scenarioParametersMarkdown();
  EXPECT_NE(table.find("| `speed_kmh` | km/h | (0, 600] | forward speed |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("| `solver.predictor.robust_weights` | true/false |"), std::string::npos)
      << table;
}

}  // namespace
}  // namespace vtd
