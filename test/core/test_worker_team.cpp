// solver.threads: the team that shares the wheelsets' contact runs every member once per job,
// and a simulation with two threads gives the same bits as with one (each wheelset's contact is
// computed by the same code from the same inputs, whichever thread runs it).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstring>

#include "scenario_fixture.hpp"
#include "vehicle_track_dynamics/core/common/worker_team.hpp"

namespace vtd {
namespace {

TEST(WorkerTeam, RunsEveryMemberOncePerJobAndSeesTheCallersWrites) {
  WorkerTeam team(2);
  ASSERT_GE(team.size(), 1);
  struct Context {
    long round = 0;
    std::array<long, 4> seen_round{};
    std::array<long, 4> runs{};
  } context;
  for (long round = 1; round <= 20000; ++round) {
    context.round = round;  // written before run(): every member must see it
    team.run(
        [](void* opaque, int member) {
          Context& c = *static_cast<Context*>(opaque);
          c.seen_round[member] = c.round;
          ++c.runs[member];
        },
        &context);
    for (int m = 0; m < team.size(); ++m) ASSERT_EQ(context.seen_round[m], round) << m;
  }
  for (int m = 0; m < team.size(); ++m) EXPECT_EQ(context.runs[m], 20000) << m;
}

TEST(WorkerTeam, SleepingMembersWakeForTheNextJob) {
  WorkerTeam team(2);
  std::atomic<int> runs{0};
  for (int round = 0; round < 5; ++round) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // beyond the spin time
    team.run([](void* opaque, int) { ++*static_cast<std::atomic<int>*>(opaque); }, &runs);
  }
  EXPECT_EQ(runs.load(), 5 * team.size());
}

TEST(WorkerTeam, NeverMoreMembersThanCpus) {
  EXPECT_EQ(WorkerTeam(1).size(), 1);
  EXPECT_EQ(WorkerTeam(64).size(), std::min(64, availableCpus()));
  EXPECT_EQ(WorkerTeam(0).size(), 1);
}

template <class Matrix>
bool sameBits(const Matrix& a, const Matrix& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

void expectThreadsGiveTheSameBits(const std::string& method) {
  const std::string name = "paper_random_200kmh_short";
  const Scenario one = testing::scenario(name, {"solver.method=" + method});
  const Scenario two = testing::scenario(name, {"solver.method=" + method, "solver.threads=2"});
  EXPECT_EQ(two.solver.threads, 2);
  const Simulation a(testing::modelsOf(name), one);
  const Simulation b(testing::modelsOf(name), two);
  if (b.threads() < 2) GTEST_SKIP() << "one CPU available: nothing to compare";
  SimulationState sa = a.initialState(), sb = b.initialState();
  for (int n = 0; n < 3000; ++n) {
    a.step(sa);
    b.step(sb);
  }
  EXPECT_TRUE(sameBits(sa.vehicle.x, sb.vehicle.x)) << method;
  EXPECT_TRUE(sameBits(sa.vehicle.a, sb.vehicle.a)) << method;
  EXPECT_TRUE(sameBits(sa.track.x, sb.track.x)) << method;
  EXPECT_EQ(sa.total_evaluations, sb.total_evaluations) << method;
  for (int i = 0; i < kWheels; ++i) {
    EXPECT_TRUE(sameBits(sa.contacts[i].force_on_wheel_n, sb.contacts[i].force_on_wheel_n))
        << method << " wheel " << i;
  }
}

TEST(WorkerTeam, TwoThreadsGiveTheBitsOfOneDirect) { expectThreadsGiveTheSameBits("direct"); }

TEST(WorkerTeam, TwoThreadsGiveTheBitsOfOneWlse) { expectThreadsGiveTheSameBits("wlse"); }

}  // namespace
}  // namespace vtd
