// The tools' command lines are CLI11 apps. This is the one place that gives them the package's
// conventions and maps CLI11's parse errors to the package's exit codes
// (core/common/exit_code.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <ostream>
#include <string>

namespace vtd::tools {

/// Whether the lower end of an interval belongs to it.
enum class LowerBound { kClosed, kOpen };

/// A finite number in [lower, upper], or in (lower, upper] with LowerBound::kOpen; its
/// description, shown by --help, is the interval. CLI::Range is closed at both ends and lets
/// NaN through, and several options here must be strictly positive.
CLI::Validator interval(double lower, double upper, LowerBound bound = LowerBound::kClosed);

/// A non-empty text: an empty file name would silently mean "no output" or "no file".
extern const CLI::Validator kNonEmpty;

/// Sets the conventions every tool shares; call before adding options. -h and --help print the
/// help; an option given twice takes the last value, as the scripts expect (a repeatable
/// option sets MultiOptionPolicy::TakeAll itself).
void useToolConventions(CLI::App& app);

/// A flag that takes no value: CLI11 would read --pretty=yes as true and --pretty=no as false.
CLI::Option* addFlag(CLI::App& app, const std::string& name, bool& target, const std::string& help);

/// Parses argv into `app`. Returns nothing when the tool should run; otherwise the exit code:
/// kExitOk after printing the help to `out`, kExitBadInput after printing the error (which
/// names the option and the value) and a pointer to --help to `err`.
std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv,
                                    std::ostream& out, std::ostream& err);

}  // namespace vtd::tools
