#include "vehicle_track_dynamics/tools/command_line.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "vehicle_track_dynamics/core/common/exit_code.hpp"

namespace vtd::tools {
namespace {

std::string shortest(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

// "wheel_rail_contact geometry": the app and the subcommand that was being parsed.
std::string commandPath(const CLI::App& app) {
  std::string path = app.get_name();
  for (const CLI::App* sub = &app; !sub->get_subcommands().empty();) {
    sub = sub->get_subcommands().front();
    path += " " + sub->get_name();
  }
  return path;
}

}  // namespace

CLI::Validator interval(double lower, double upper, LowerBound bound) {
  const bool open = bound == LowerBound::kOpen;
  const std::string range =
      std::string(open ? "(" : "[") + shortest(lower) + ", " + shortest(upper) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        errno = 0;
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE ||
            !std::isfinite(value)) {
          return "invalid value '" + text + "': not a finite number";
        }
        if ((open ? value <= lower : value < lower) || value > upper) {
          return "invalid value '" + text + "': must be in " + range;
        }
        return "";
      },
      range);
}

const CLI::Validator kNonEmpty(
    [](std::string& text) { return text.empty() ? std::string("invalid value '': empty") : ""; },
    "");

void useToolConventions(CLI::App& app) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.set_help_flag("-h,--help", "print this help and exit");
  app.get_formatter()->column_width(36);
}

CLI::Option* addFlag(CLI::App& app, const std::string& name, bool& target,
                     const std::string& help) {
  // A flag given bare has the result "true"; anything else was typed after '='.
  return app.add_flag(name, target, help)
      ->check(CLI::Validator(
          [](std::string& text) {
            return text == "true" ? std::string() : "invalid value '" + text + "': takes no value";
          },
          ""));
}

std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv,
                                    std::ostream& out, std::ostream& err) {
  app.failure_message([](const CLI::App* failed, const CLI::Error& error) {
    const std::string path = commandPath(*failed);
    return path + ": " + error.what() + "\nsee '" + path + " --help'\n";
  });
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& error) {
    // CLI11 prints the help (code 0) or the failure message; its error codes (100 and up) are
    // all a bad command line here.
    const int code = app.exit(error, out, err);
    return code == static_cast<int>(CLI::ExitCodes::Success) ? kExitOk : kExitBadInput;
  }
}

}  // namespace vtd::tools
