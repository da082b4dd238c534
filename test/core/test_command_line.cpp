// The tools' shared command-line conventions (tools/command_line.hpp): the exit codes CLI11's
// outcomes map to, the messages on stderr, the interval validator's bounds and the flags that
// take no value.
#include "vehicle_track_dynamics/tools/command_line.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "vehicle_track_dynamics/core/common/exit_code.hpp"

namespace vtd::tools {
namespace {

struct Parsed {
  std::optional<int> code;
  std::string out, err;
  double length_m = 1.0;
  std::vector<std::string> items;
  bool flag = false;
};

Parsed parse(std::vector<std::string> arguments) {
  Parsed parsed;
  CLI::App app("a test tool", "tool");
  useToolConventions(app);
  app.add_option("--length", parsed.length_m, "a length (m)")
      ->check(interval(0.0, 2.0, LowerBound::kOpen))
      ->capture_default_str();
  app.add_option("--item", parsed.items, "repeatable")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  addFlag(app, "--flag", parsed.flag, "a flag");
  arguments.insert(arguments.begin(), "tool");
  std::vector<const char*> argv;
  for (const std::string& argument : arguments) argv.push_back(argument.c_str());
  std::ostringstream out, err;
  parsed.code = parseCommandLine(app, static_cast<int>(argv.size()), argv.data(), out, err);
  parsed.out = out.str();
  parsed.err = err.str();
  return parsed;
}

TEST(CommandLine, AValidCommandLineRunsTheTool) {
  const Parsed parsed = parse({"--length", "2", "--item", "a", "--item=b", "--flag"});
  EXPECT_FALSE(parsed.code.has_value()) << parsed.err;
  EXPECT_EQ(parsed.length_m, 2.0);
  EXPECT_EQ(parsed.items, (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(parsed.flag);
  EXPECT_TRUE(parsed.out.empty());
  EXPECT_TRUE(parsed.err.empty());
}

TEST(CommandLine, TheLastOfARepeatedOptionWins) {
  const Parsed parsed = parse({"--length", "0.5", "--length", "1.5"});
  EXPECT_FALSE(parsed.code.has_value()) << parsed.err;
  EXPECT_EQ(parsed.length_m, 1.5);
}

TEST(CommandLine, HelpExitsZeroWithTheOptionsOnStdout) {
  for (const char* flag : {"--help", "-h"}) {
    const Parsed parsed = parse({flag});
    EXPECT_EQ(parsed.code, kExitOk);
    EXPECT_TRUE(parsed.err.empty()) << parsed.err;
    EXPECT_NE(parsed.out.find("--length FLOAT:(0, 2]=1"), std::string::npos) << parsed.out;
    EXPECT_NE(parsed.out.find("a length (m)"), std::string::npos) << parsed.out;
  }
}

TEST(CommandLine, BadCommandLinesExitTwoNamingTheOptionAndValue) {
  const std::string see = "see 'tool --help'\n";
  struct Case {
    std::vector<std::string> arguments;
    std::string err;
  };
  const std::vector<Case> cases = {
      {{"--width", "3"}, "tool: The following arguments were not expected: 3 --width\n"},
      {{"--length"}, "tool: --length: 1 required FLOAT:(0, 2] missing\n"},
      {{"--length", "0"}, "tool: --length: invalid value '0': must be in (0, 2]\n"},
      {{"--length", "2.01"}, "tool: --length: invalid value '2.01': must be in (0, 2]\n"},
      {{"--length", "-1"}, "tool: --length: invalid value '-1': must be in (0, 2]\n"},
      {{"--length", "nan"}, "tool: --length: invalid value 'nan': not a finite number\n"},
      {{"--length", "1e999"}, "tool: --length: invalid value '1e999': not a finite number\n"},
      {{"--length=1m"}, "tool: --length: invalid value '1m': not a finite number\n"},
      {{"--flag=yes"}, "tool: --flag: invalid value 'yes': takes no value\n"},
      {{"--item", "a", "b"}, "tool: The following argument was not expected: b\n"},
  };
  for (const Case& c : cases) {
    const Parsed parsed = parse(c.arguments);
    EXPECT_EQ(parsed.code, kExitBadInput) << c.err;
    EXPECT_EQ(parsed.err, c.err + see);
    EXPECT_TRUE(parsed.out.empty()) << parsed.out;
  }
}

TEST(CommandLine, IntervalDescribesItsBounds) {
  EXPECT_EQ(interval(-0.1, 0.1).get_description(), "[-0.1, 0.1]");
  EXPECT_EQ(interval(0.0, 1e6, LowerBound::kOpen).get_description(), "(0, 1e+06]");
  std::string lower = "-0.1", below = "-0.10001";
  EXPECT_EQ(interval(-0.1, 0.1)(lower), "");
  EXPECT_NE(interval(-0.1, 0.1)(below), "");
}

}  // namespace
}  // namespace vtd::tools
