// The one classification of errors into exit codes that every front end uses: each class of
// the core's exceptions, in each phase of a run.
#include <gtest/gtest.h>

#include <stdexcept>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/common/exit_code.hpp"
#include "vehicle_track_dynamics/core/coupling/coupling_iteration.hpp"

namespace vtd {
namespace {

void expectCodes(const std::exception& error, ExitCode set_up, ExitCode running) {
  EXPECT_EQ(exitCodeOf(error, RunPhase::kSetUp), set_up) << error.what();
  EXPECT_EQ(exitCodeOf(error, RunPhase::kRunning), running) << error.what();
}

TEST(ExitCode, TheCodesAreTheDocumentedOnes) {
  EXPECT_EQ(kExitOk, 0);
  EXPECT_EQ(kExitBadInput, 2);
  EXPECT_EQ(kExitFailed, 3);
  EXPECT_EQ(kExitOutputFailed, 4);
  EXPECT_EQ(kExitInterrupted, 130);
}

TEST(ExitCode, BadInputIsTwoWheneverItComes) {
  expectCodes(ConfigError({"scenario.yaml:3: speed_kmh: -1 is outside (0, 500]"}), kExitBadInput,
              kExitBadInput);
}

TEST(ExitCode, ARunFailureIsThreeWheneverItComes) {
  expectCodes(DivergenceError(0.5, 50000, "track accelerations"), kExitFailed, kExitFailed);
  Residual residual;
  residual.value = 1e-3;
  residual.channel = 2;
  expectCodes(
      ConvergenceError(0.5, 50000, 100, residual, 1e-5, ConvergenceCriterion::kMixed, "Q_2L_N"),
      kExitFailed, kExitFailed);
}

TEST(ExitCode, AnOutputThatFailsWhileRunningIsFour) {
  expectCodes(OutputError("cannot write bag 'run.bag': No space left on device"), kExitBadInput,
              kExitOutputFailed);
}

TEST(ExitCode, OtherErrorsDependOnThePhase) {
  expectCodes(ModelError("the vehicle's mass matrix is singular"), kExitBadInput, kExitFailed);
  expectCodes(Error("cannot write CSV 'out.csv'"), kExitBadInput, kExitFailed);
  expectCodes(std::runtime_error("anything else"), kExitBadInput, kExitFailed);
}

}  // namespace
}  // namespace vtd
