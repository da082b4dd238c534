// Regression of the paper scenarios' force histories against a stored reference run (issue 6:
// optimisations must not change the answers). Each case reruns a short paper scenario and
// compares Q and P of all 8 wheels, every 2 ms, with test/data/regression/<case>.csv, which
// holds per row the instantaneous forces and their means over the 2 ms ending at that row.
//
// Tolerance: 0.1 % of the static wheel load (about 50 N), on every instantaneous sample and on
// the 2 ms means. (Before the contact blended two nearly equal gap minima, docs/MODEL.md, the
// single contact point could chatter between them on the alignment and random scenarios, and
// only the means could be compared there.)
//
// VTD_REGRESSION_WRITE=1 rewrites the reference files instead of comparing (make them from a
// commit whose answers are trusted, never from the change under test).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_fixture.hpp"

namespace vtd {
namespace {

constexpr double kSampleInterval = 2e-3;  // s: output interval and averaging window

struct Row {
  double time_s = 0.0;
  ForceChannels now{};
  ForceChannels mean{};
};

std::string referencePath(const std::string& name) {
  return std::string(VTD_SOURCE_DIR) + "/test/data/regression/" + name + ".csv";
}

std::vector<Row> run(const std::string& scenario_name, const std::string& method) {
  const Scenario scenario = testing::scenario(scenario_name, {"solver.method=" + method});
  const Simulation simulation(testing::modelsOf(scenario_name), scenario);
  SimulationState state = simulation.initialState();
  const long steps = std::lround(scenario.duration_s / scenario.dt_s);
  const long per_sample = std::lround(kSampleInterval / scenario.dt_s);
  std::vector<Row> rows;
  ForceChannels sum{};
  for (long n = 1; n <= steps; ++n) {
    simulation.step(state);
    for (int i = 0; i < kWheels; ++i) {
      sum[lateralChannel(i)] += state.contacts[i].lateral_force_n();
      sum[verticalChannel(i)] += state.contacts[i].vertical_force_n();
    }
    if (n % per_sample != 0) continue;
    Row row;
    row.time_s = state.vehicle.time_s;
    for (int i = 0; i < kWheels; ++i) {
      row.now[lateralChannel(i)] = state.contacts[i].lateral_force_n();
      row.now[verticalChannel(i)] = state.contacts[i].vertical_force_n();
    }
    for (int c = 0; c < kForceChannels; ++c) row.mean[c] = sum[c] / per_sample;
    sum.fill(0.0);
    rows.push_back(row);
  }
  return rows;
}

void write(const std::string& path, const std::vector<Row>& rows) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  ASSERT_NE(file, nullptr) << path;
  std::fprintf(file, "time_s");
  for (int c = 0; c < kForceChannels; ++c) std::fprintf(file, ",%s", channelName(c).c_str());
  for (int c = 0; c < kForceChannels; ++c) std::fprintf(file, ",mean_%s", channelName(c).c_str());
  std::fprintf(file, "\n");
  for (const Row& row : rows) {
    std::fprintf(file, "%.5f", row.time_s);
    for (double value : row.now) std::fprintf(file, ",%.6g", value);
    for (double value : row.mean) std::fprintf(file, ",%.6g", value);
    std::fprintf(file, "\n");
  }
  std::fclose(file);
}

std::vector<Row> read(const std::string& path) {
  std::ifstream in(path);
  std::vector<Row> rows;
  std::string line;
  if (!std::getline(in, line)) return rows;  // header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string field;
    Row row;
    std::getline(fields, field, ',');
    row.time_s = std::stod(field);
    for (double& value : row.now) {
      std::getline(fields, field, ',');
      value = std::stod(field);
    }
    for (double& value : row.mean) {
      std::getline(fields, field, ',');
      value = std::stod(field);
    }
    rows.push_back(row);
  }
  return rows;
}

struct Case {
  const char* scenario;
  const char* method;
};

class Regression : public ::testing::TestWithParam<Case> {};

TEST_P(Regression, ForceHistoriesMatchTheReference) {
  const Case& c = GetParam();
  const std::string name = std::string(c.scenario) + "_" + c.method;
  const std::vector<Row> rows = run(c.scenario, c.method);
  if (const char* flag = std::getenv("VTD_REGRESSION_WRITE"); flag && std::string(flag) == "1") {
    write(referencePath(name), rows);
    GTEST_SKIP() << "wrote " << referencePath(name);
  }
  const std::vector<Row> reference = read(referencePath(name));
  ASSERT_EQ(rows.size(), reference.size()) << referencePath(name);
  // 0.1 % of the static wheel load (the mean of the 8 wheels).
  const VehicleModel& vehicle = testing::modelsOf(c.scenario).vehicle;
  double static_load = 0.0;
  for (const auto& load : vehicle.staticWheelLoads()) static_load += load.left_n + load.right_n;
  const double tolerance = 1e-3 * static_load / kWheels;
  double worst_now = 0.0, worst_mean = 0.0;
  int worst_now_channel = 0, worst_mean_channel = 0;
  double worst_now_time = 0.0, worst_mean_time = 0.0;
  int samples_beyond = 0;
  for (size_t r = 0; r < rows.size(); ++r) {
    ASSERT_NEAR(rows[r].time_s, reference[r].time_s, 1e-9);
    bool beyond = false;
    for (int ch = 0; ch < kForceChannels; ++ch) {
      const double now = std::abs(rows[r].now[ch] - reference[r].now[ch]);
      const double mean = std::abs(rows[r].mean[ch] - reference[r].mean[ch]);
      beyond = beyond || now > tolerance;
      if (now > worst_now) {
        worst_now = now;
        worst_now_channel = ch;
        worst_now_time = rows[r].time_s;
      }
      if (mean > worst_mean) {
        worst_mean = mean;
        worst_mean_channel = ch;
        worst_mean_time = rows[r].time_s;
      }
    }
    samples_beyond += beyond ? 1 : 0;
  }
  std::printf(
      "[ %s ] tolerance %.1f N; max |dQ|,|dP| %.3g N (%s at %.3f s), of the 2 ms means "
      "%.3g N (%s at %.3f s); %d of %zu samples beyond the tolerance\n",
      name.c_str(), tolerance, worst_now, channelName(worst_now_channel).c_str(), worst_now_time,
      worst_mean, channelName(worst_mean_channel).c_str(), worst_mean_time, samples_beyond,
      rows.size());
  EXPECT_LE(worst_mean, tolerance) << channelName(worst_mean_channel) << " at " << worst_mean_time;
  EXPECT_LE(worst_now, tolerance) << channelName(worst_now_channel) << " at " << worst_now_time;
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, Regression,
                         ::testing::Values(Case{"paper_periodic_profile_short", "wlse"},
                                           Case{"paper_periodic_profile_short", "direct"},
                                           Case{"paper_periodic_alignment_short", "wlse"},
                                           Case{"paper_random_200kmh_short", "wlse"},
                                           Case{"paper_random_200kmh_short", "direct"}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(info.param.scenario) + "_" + info.param.method;
                         });

}  // namespace
}  // namespace vtd
